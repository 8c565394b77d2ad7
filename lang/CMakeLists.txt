rsc_stage_library(rsc_lang yaml-cpp urdfdom::urdfdom_model)
