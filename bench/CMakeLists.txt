# Benchmarks print figures; they are not timed tests. Each area adds its own file here.
find_package(benchmark QUIET)
include_directories(${PROJECT_SOURCE_DIR})
file(GLOB bench_parts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(part ${bench_parts})
  include(${part})
endforeach()
