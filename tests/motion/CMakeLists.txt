# Tests of the motion stage (compiler/motion): algorithms on a toy planar robot, and the
# costmap of the example scenes through the world model.
add_executable(rsc_motion_toy_tests toy_test.cpp)
target_link_libraries(rsc_motion_toy_tests PRIVATE rsc_motion GTest::gtest_main)
rsc_warnings(rsc_motion_toy_tests)
gtest_discover_tests(rsc_motion_toy_tests)

add_executable(rsc_motion_costmap_tests costmap_test.cpp)
target_link_libraries(rsc_motion_costmap_tests PRIVATE rsc_motion rsc_world rsc_lang nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(rsc_motion_costmap_tests PRIVATE RSC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
rsc_warnings(rsc_motion_costmap_tests)
gtest_discover_tests(rsc_motion_costmap_tests DISCOVERY_TIMEOUT 60)

# Resource limits of the motion stage: bounded roadmap growth on toy spaces and on
# a UR5 scene whose free space is (almost) empty.
add_executable(rsc_motion_limits_tests limits_test.cpp)
target_link_libraries(rsc_motion_limits_tests PRIVATE rsc_motion rsc_world rsc_lang GTest::gtest_main)
target_compile_definitions(rsc_motion_limits_tests PRIVATE RSC_MOTION_SCENES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenes")
rsc_warnings(rsc_motion_limits_tests)
gtest_discover_tests(rsc_motion_limits_tests DISCOVERY_TIMEOUT 60)
