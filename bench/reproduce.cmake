# bench_reproduce: the paper's experiments (Sec. VI) — writes docs/reproduction.md and a Fig. 4 plot.
add_executable(bench_reproduce ${CMAKE_CURRENT_LIST_DIR}/reproduce.cpp)
target_link_libraries(bench_reproduce PRIVATE rsc_compiler)
target_compile_definitions(bench_reproduce PRIVATE RSC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rsc_warnings(bench_reproduce)
