# A pure C project against the INSTALLED runtime: no C++ compiler enabled, the C linker
# links the static C++ library (the package names the C++ standard library it needs).
cmake_minimum_required(VERSION 3.20)
project(rsc_c_consumer LANGUAGES C)
find_package(rsc REQUIRED)
add_executable(controller_c ${RSC_EXAMPLES_DIR}/controller/controller_c.c)
target_link_libraries(controller_c PRIVATE rsc::rsc_runtime m)
