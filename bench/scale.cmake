# The scaling benchmark of issue 18 (docs/scale.md): palletising and kitting scenes
# (bench/palletgen.hpp), bench_palletgen to write one, and bench_scale, which compiles a
# matrix of them with `rsc compile` in child processes and prints the curve (states, game
# nodes, time per stage, peak RSS) as a table, TSV and an SVG plot.
add_library(rsc_palletgen STATIC ${CMAKE_CURRENT_LIST_DIR}/palletgen.cpp)
target_include_directories(rsc_palletgen PUBLIC ${PROJECT_SOURCE_DIR})
rsc_warnings(rsc_palletgen)

add_executable(bench_palletgen ${CMAKE_CURRENT_LIST_DIR}/palletgen_main.cpp)
target_link_libraries(bench_palletgen PRIVATE rsc_palletgen CLI11::CLI11)
target_compile_definitions(bench_palletgen PRIVATE RSC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rsc_warnings(bench_palletgen)

add_executable(bench_scale ${CMAKE_CURRENT_LIST_DIR}/scale.cpp)
target_link_libraries(bench_scale PRIVATE rsc_palletgen CLI11::CLI11)
target_compile_definitions(bench_scale PRIVATE RSC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RSC_BINARY="$<TARGET_FILE:rsc>")
add_dependencies(bench_scale rsc)
rsc_warnings(bench_scale)

# The generator's fast test (a few seconds): scenes load as `rsc check` loads them, the
# tasks name what they should, the layout stays apart and in reach, examples/palletise_*
# are regenerable.
if(RSC_BUILD_TESTS)
  add_executable(palletgen_test ${CMAKE_CURRENT_LIST_DIR}/palletgen_test.cpp)
  target_link_libraries(palletgen_test PRIVATE rsc_palletgen rsc_world GTest::gtest_main)
  target_compile_definitions(palletgen_test PRIVATE RSC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  rsc_warnings(palletgen_test)
  gtest_discover_tests(palletgen_test TEST_PREFIX palletgen. DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
endif()

# The solvers against each other on generated cells (E_p to the last bit, reduced rows).
if(RSC_BUILD_TESTS)
  add_executable(solvers_test ${CMAKE_CURRENT_LIST_DIR}/solvers_test.cpp)
  target_link_libraries(solvers_test PRIVATE rsc_palletgen rsc_compiler GTest::gtest_main)
  target_compile_definitions(solvers_test PRIVATE RSC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  rsc_warnings(solvers_test)
  gtest_discover_tests(solvers_test TEST_PREFIX solvers. DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()
