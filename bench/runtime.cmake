# Runtime figures: allocations per call and p50/p99 latency of observe + next (runtime/).
add_executable(bench_runtime ${CMAKE_CURRENT_LIST_DIR}/runtime_loop.cpp)
target_link_libraries(bench_runtime PRIVATE rsc_runtime)
rsc_warnings(bench_runtime)
