# Every scene shown in docs/ is a file of the repository that compiles (doc_scenes_test.cpp).
add_executable(doc_scenes_test doc_scenes_test.cpp)
target_link_libraries(doc_scenes_test PRIVATE rsc_compiler GTest::gtest_main)
target_compile_definitions(doc_scenes_test PRIVATE RSC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rsc_warnings(doc_scenes_test)
gtest_discover_tests(doc_scenes_test TEST_PREFIX docs. DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 600)
