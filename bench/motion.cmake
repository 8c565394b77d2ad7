# Motion stage benchmark: roadmap sizes, collision checks per second, costmap wall time and
# the density check (2x milestones) for the example scenes under both algorithms.
add_executable(rsc_bench_motion_costmap ${CMAKE_CURRENT_LIST_DIR}/motion_costmap.cpp)
target_link_libraries(rsc_bench_motion_costmap PRIVATE rsc_motion rsc_world rsc_lang)
target_compile_definitions(rsc_bench_motion_costmap PRIVATE RSC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
rsc_warnings(rsc_bench_motion_costmap)
