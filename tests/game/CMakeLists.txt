file(GLOB game_test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(rsc_game_tests ${game_test_srcs})
target_link_libraries(rsc_game_tests PRIVATE rsc_game rsc_runtime GTest::gtest_main)  # rsc_runtime: the runtime's canonical form
target_include_directories(rsc_game_tests PRIVATE ${PROJECT_SOURCE_DIR})
rsc_warnings(rsc_game_tests)
gtest_discover_tests(rsc_game_tests DISCOVERY_TIMEOUT 60)
