rsc_stage_library(rsc_sim rsc_game rsc_motion rsc_world rsc_dfa rsc_lang rsc_runtime rsc_emit)
