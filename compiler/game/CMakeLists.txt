rsc_stage_library(rsc_game rsc_motion rsc_dfa)
