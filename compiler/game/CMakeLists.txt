rsc_stage_library(rsc_game rsc_motion rsc_dfa)
target_link_libraries(rsc_game PUBLIC nlohmann_json::nlohmann_json)
