# The driver's typed failures and the table parameters it writes and reads back.
add_executable(driver_tests driver_test.cpp)
target_link_libraries(driver_tests PRIVATE rsc_compiler nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(driver_tests PRIVATE RSC_E2E_SCENES="${PROJECT_SOURCE_DIR}/tests/e2e/scenes")
rsc_warnings(driver_tests)
gtest_discover_tests(driver_tests TEST_PREFIX driver. DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 600)
