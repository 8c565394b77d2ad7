# Output writers on the palletising family of issue 18 (docs/architecture.md "Outputs that
# scale"): see bench/outputs.cpp.
add_executable(outputs_bench ${CMAKE_CURRENT_SOURCE_DIR}/outputs.cpp)
target_link_libraries(outputs_bench PRIVATE rsc_compiler)
target_compile_definitions(outputs_bench PRIVATE RSC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rsc_warnings(outputs_bench)
