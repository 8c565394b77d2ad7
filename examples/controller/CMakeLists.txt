# A sample robot controller built against the INSTALLED rsc runtime:
#   cmake -S examples/controller -B build-controller -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.20)
project(rsc_controller_example LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(rsc REQUIRED OPTIONAL_COMPONENTS planning)

add_executable(controller controller.cpp)
target_link_libraries(controller PRIVATE rsc::rsc_runtime)

# The same loop in C, through rsc_runtime.h.
add_executable(controller_c controller_c.c)
target_link_libraries(controller_c PRIVATE rsc::rsc_runtime m)

# With the planning library (installed component rsc_planning): the planning requests are
# served by rsc::planning (a shared library; it brings its own FCL/OMPL/urdfdom/assimp).
if(TARGET rsc::planning)
  add_executable(controller_planning controller_planning.cpp)
  target_link_libraries(controller_planning PRIVATE rsc::planning rsc::rsc_runtime)
endif()
