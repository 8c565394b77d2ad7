# End-to-end tests: the `rsc` binary run as a user runs it.
add_executable(test_e2e e2e_test.cpp)
target_link_libraries(test_e2e PRIVATE rsc_runtime nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_e2e PRIVATE
  RSC_BIN="$<TARGET_FILE:rsc>"
  RSC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RSC_E2E_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes")
add_dependencies(test_e2e rsc)
rsc_warnings(test_e2e)
gtest_discover_tests(test_e2e DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 900)
