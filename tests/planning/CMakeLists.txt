# The run-time planning library (runtime/planning) on examples/arch.rscene, checked with the
# compiler's own World (the test links the pipeline to compile the table it loads).
add_executable(planning_test planning_test.cpp)
target_link_libraries(planning_test PRIVATE rsc_planning rsc_compiler GTest::gtest_main)
target_compile_definitions(planning_test PRIVATE RSC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rsc_warnings(planning_test)
gtest_discover_tests(planning_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
