rsc_stage_library(rsc_dfa rsc_lang)
