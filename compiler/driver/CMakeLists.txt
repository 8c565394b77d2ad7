rsc_stage_library(rsc_compiler rsc_sim rsc_emit rsc_game rsc_motion rsc_world rsc_dfa rsc_lang rsc_runtime)
