rsc_stage_library(rsc_emit rsc_game rsc_dfa rsc_runtime nlohmann_json::nlohmann_json PkgConfig::GVC)
