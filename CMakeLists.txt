cmake_minimum_required(VERSION 3.25)
project(rsc VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Reuse identical compilations across build directories when ccache is installed.
find_program(RSC_CCACHE ccache)
if(RSC_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${RSC_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${RSC_CCACHE})
endif()

option(RSC_WERROR "Treat warnings as errors" OFF)
option(RSC_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(RSC_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(RSC_BUILD_TESTS "Build tests" ON)
option(RSC_BUILD_BENCH "Build benchmarks" ON)
option(RSC_RUNTIME_ONLY "Build only the standard-library runtime" OFF)

# -Wno-restrict: GCC 12 reports false positives inside std::string concatenation (GCC bug 105329).
set(RSC_WARNINGS -Wall -Wextra -Wpedantic -Werror=switch -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND RSC_WARNINGS -Wno-restrict)
endif()
if(RSC_WERROR)
  list(APPEND RSC_WARNINGS -Werror)
endif()
if(RSC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # GCC's flow analysis gives false -Wmaybe-uninitialized under the sanitizers (seen in
  # libstdc++'s <regex> and <functional>); the Release build keeps the warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    list(APPEND RSC_WARNINGS -Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

# Adds warnings to a target of this project (not to third-party headers).
function(rsc_warnings target)
  target_compile_options(${target} PRIVATE ${RSC_WARNINGS})
endfunction()

# Defines a stage library from the *.cpp files of the calling directory. `deps` are linked
# publicly. Its include path exposes its own directory only, under its path in the source
# tree (build/stage_include/NAME/compiler/world -> compiler/world), so a stage can include
# the headers of the stages it links and no others: the link graph says what each stage
# may use (scripts/check_includes.sh checks the same on the sources).
function(rsc_stage_library name)
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  set(inc ${PROJECT_BINARY_DIR}/stage_include/${name})
  get_filename_component(parent ${inc}/${rel} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  if(NOT EXISTS ${inc}/${rel})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${inc}/${rel} SYMBOLIC)
  endif()
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(srcs)
    add_library(${name} STATIC ${srcs})
    target_include_directories(${name} PUBLIC ${inc})
    target_link_libraries(${name} PUBLIC ${ARGN})
    rsc_warnings(${name})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${inc})
    target_link_libraries(${name} INTERFACE ${ARGN})
  endif()
endfunction()

add_subdirectory(runtime)
if(RSC_RUNTIME_ONLY)
  return()
endif()

find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
find_package(Boost REQUIRED COMPONENTS serialization filesystem system)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GVC REQUIRED IMPORTED_TARGET libgvc)

# OMPL 1.5 on Debian ships no imported target: make one.
add_library(rsc_ompl INTERFACE)
target_include_directories(rsc_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(rsc_ompl INTERFACE ${OMPL_LIBRARIES} Boost::serialization Boost::filesystem Boost::system)

add_subdirectory(lang)
add_subdirectory(compiler)
add_subdirectory(viewer)
add_subdirectory(tool)

if(RSC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(RSC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(RSC_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
