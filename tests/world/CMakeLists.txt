# Tests of compiler/world (the world model): kinematics, collision, grasps, Else sampling.
add_executable(world_tests kinematics_test.cpp collision_test.cpp scenes_test.cpp limits_test.cpp)
target_link_libraries(world_tests PRIVATE rsc_world rsc_motion GTest::gtest_main)  # rsc_motion: compute_grasps
target_compile_definitions(world_tests PRIVATE RSC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
rsc_warnings(world_tests)
gtest_discover_tests(world_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
