rsc_stage_library(rsc_lang yaml-cpp urdfdom::urdfdom_model nlohmann_json::nlohmann_json)
