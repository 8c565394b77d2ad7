# Tests of the motion stage (compiler/motion): algorithms on a toy planar robot, and the
# costmap of the example scenes through the world model.
add_executable(rsc_motion_toy_tests toy_test.cpp)
target_link_libraries(rsc_motion_toy_tests PRIVATE rsc_motion GTest::gtest_main)
rsc_warnings(rsc_motion_toy_tests)
gtest_discover_tests(rsc_motion_toy_tests)
