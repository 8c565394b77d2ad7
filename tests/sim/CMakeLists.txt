add_executable(sim_test sim_test.cpp)
target_link_libraries(sim_test PRIVATE rsc_compiler GTest::gtest_main)
target_compile_definitions(sim_test PRIVATE RSC_SIM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
rsc_warnings(sim_test)
gtest_discover_tests(sim_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(record_test record_test.cpp)
target_link_libraries(record_test PRIVATE rsc_compiler GTest::gtest_main)
target_compile_definitions(record_test PRIVATE RSC_SIM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                                               RSC_E2E_SCENES="${PROJECT_SOURCE_DIR}/tests/e2e/scenes")
rsc_warnings(record_test)
gtest_discover_tests(record_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(symmetry_sim_test symmetry_sim_test.cpp)
target_link_libraries(symmetry_sim_test PRIVATE rsc_compiler GTest::gtest_main)
target_compile_definitions(symmetry_sim_test PRIVATE RSC_SIM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
rsc_warnings(symmetry_sim_test)
gtest_discover_tests(symmetry_sim_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(tick_sim_test tick_sim_test.cpp)
target_link_libraries(tick_sim_test PRIVATE rsc_compiler GTest::gtest_main)
target_compile_definitions(tick_sim_test PRIVATE RSC_SIM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
if(RSC_SANITIZE)
  target_compile_definitions(tick_sim_test PRIVATE RSC_SANITIZED=1)  # fewer runs under ASan / UBSan
endif()
rsc_warnings(tick_sim_test)
gtest_discover_tests(tick_sim_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
