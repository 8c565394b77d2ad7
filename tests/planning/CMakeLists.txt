# The run-time planning library (runtime/planning) on examples/arch.rscene, checked with the
# compiler's own World. The table is compiled once by `rsc compile` (the fixture
# planning.compile_arch, as a controller gets it); run alone, the test compiles it itself.
add_executable(planning_test planning_test.cpp)
target_link_libraries(planning_test PRIVATE rsc_planning rsc_compiler GTest::gtest_main)
target_compile_definitions(planning_test PRIVATE RSC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RSC_PLANNING_TABLE_DIR="${CMAKE_CURRENT_BINARY_DIR}/arch")
rsc_warnings(planning_test)
add_test(NAME planning.compile_arch
  COMMAND rsc compile ${PROJECT_SOURCE_DIR}/examples/arch.rscene -o ${CMAKE_CURRENT_BINARY_DIR}/arch -q -j 1
    --no-svg --no-abstraction-json)
set_tests_properties(planning.compile_arch PROPERTIES FIXTURES_SETUP planning_arch TIMEOUT 600)
gtest_discover_tests(planning_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED planning_arch)
