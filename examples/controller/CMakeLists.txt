# A sample robot controller built against the INSTALLED rsc runtime:
#   cmake -S examples/controller -B build-controller -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.20)
project(rsc_controller_example LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(rsc REQUIRED)

add_executable(controller controller.cpp)
target_link_libraries(controller PRIVATE rsc::rsc_runtime)

# The same loop in C, through rsc_runtime.h.
add_executable(controller_c controller_c.c)
target_link_libraries(controller_c PRIVATE rsc::rsc_runtime m)
