# World model figures: build time, collision checks per second (compiler/world).
add_executable(bench_world ${CMAKE_CURRENT_LIST_DIR}/world_checks.cpp)
target_link_libraries(bench_world PRIVATE rsc_world)
rsc_warnings(bench_world)
