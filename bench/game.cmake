# Game solver scaling on synthetic costmaps (no motion planning): see bench/game_scale.cpp.
add_executable(game_scale ${CMAKE_CURRENT_SOURCE_DIR}/game_scale.cpp)
target_link_libraries(game_scale PRIVATE rsc_game)
rsc_warnings(game_scale)
