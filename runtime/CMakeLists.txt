# rsc_runtime: the strategy-table loader, γ, the executive and the C API.
# C++ standard library only (it is embedded in robot controllers). Works as part of the root
# build (add_subdirectory(runtime)) and standalone (cmake -S runtime -B build-runtime).
cmake_minimum_required(VERSION 3.20)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(rsc_runtime VERSION 0.2.0 LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(RSC_RUNTIME_VERSION ${PROJECT_VERSION})
else()
  set(RSC_RUNTIME_VERSION ${PROJECT_VERSION})
endif()
if(NOT RSC_RUNTIME_VERSION)
  set(RSC_RUNTIME_VERSION 0.2.0)
endif()
# One release number (semver, CHANGELOG.md): the package, rsc_version() and rsc_runtime.h.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/rsc_runtime.h _rsc_h_version REGEX "#define RSC_VERSION_STRING")
if(NOT _rsc_h_version MATCHES "\"${RSC_RUNTIME_VERSION}\"")
  message(FATAL_ERROR "rsc_runtime.h says ${_rsc_h_version}, the project version is ${RSC_RUNTIME_VERSION}: "
                      "bump both (and CHANGELOG.md)")
endif()

add_library(rsc_runtime STATIC
  src/table_io.cpp
  src/describe.cpp
  src/executive.cpp
  src/rules.cpp
  src/symmetry.cpp
  src/c_api.cpp)
add_library(rsc::rsc_runtime ALIAS rsc_runtime)
target_include_directories(rsc_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(rsc_runtime PUBLIC cxx_std_20)
set_source_files_properties(src/describe.cpp PROPERTIES
  COMPILE_DEFINITIONS RSC_RUNTIME_VERSION_STRING="${RSC_RUNTIME_VERSION}")
# A static C++ library linked by a C-only project (project(x LANGUAGES C)) needs the C++
# standard library the C linker does not add: name it for non-C++ links (GCC: stdc++, m).
set(_rsc_cxx_runtime "")
foreach(lib IN LISTS CMAKE_CXX_IMPLICIT_LINK_LIBRARIES)
  if(NOT lib MATCHES "^(c|gcc|gcc_s|gcc_eh|pthread)$" AND NOT lib IN_LIST _rsc_cxx_runtime)
    list(APPEND _rsc_cxx_runtime ${lib})
  endif()
endforeach()
foreach(lib IN LISTS _rsc_cxx_runtime)
  target_link_libraries(rsc_runtime INTERFACE "$<$<NOT:$<LINK_LANGUAGE:CXX>>:${lib}>")
endforeach()
set_target_properties(rsc_runtime PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(COMMAND rsc_warnings)
  rsc_warnings(rsc_runtime)
else()
  target_compile_options(rsc_runtime PRIVATE -Wall -Wextra -Wpedantic -Werror=switch)
endif()

# ---- install: headers, library, CMake package `rsc` with target rsc::rsc_runtime
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(RSC_RUNTIME_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rsc)
install(TARGETS rsc_runtime EXPORT rscTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT rsc_runtime
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT rsc_runtime
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES include/rsc_runtime.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT rsc_runtime)
install(FILES include/rsc/strategy_table.hpp include/rsc/executive.hpp include/rsc/rules.hpp include/rsc/symmetry.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rsc COMPONENT rsc_runtime)
install(EXPORT rscTargets NAMESPACE rsc:: DESTINATION ${RSC_RUNTIME_CMAKE_DIR} COMPONENT rsc_runtime)
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/rscConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/rscConfig.cmake INSTALL_DESTINATION ${RSC_RUNTIME_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rscConfigVersion.cmake
  VERSION ${RSC_RUNTIME_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rscConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/rscConfigVersion.cmake
  DESTINATION ${RSC_RUNTIME_CMAKE_DIR} COMPONENT rsc_runtime)

# ---- Python bindings (pybind11 from Debian): module `rsc_runtime`, installed with the
# package into ${RSC_PYTHON_INSTALL_DIR}. Not in sanitizer builds (an instrumented module
# cannot be loaded into an uninstrumented interpreter).
option(RSC_PYTHON "Build the Python bindings of the runtime" ON)
if(RSC_PYTHON AND NOT RSC_SANITIZE)
  find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
  find_package(pybind11 CONFIG QUIET)
  if(Python_FOUND AND pybind11_FOUND)
    pybind11_add_module(rsc_runtime_py python/rsc_runtime_py.cpp)
    set_target_properties(rsc_runtime_py PROPERTIES OUTPUT_NAME rsc_runtime
      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/python)
    target_link_libraries(rsc_runtime_py PRIVATE rsc_runtime)
    # The interpreter's own site directory relative to its prefix (docs/runtime.md "Python"):
    # Debian's python3 reads <prefix>/lib/python3.X/dist-packages for prefix /usr/local
    # (scheme posix_local), other interpreters <prefix>/lib/python3.X/site-packages.
    execute_process(COMMAND ${Python_EXECUTABLE} -c
      "import os, sysconfig\ns = getattr(sysconfig, 'get_default_scheme', getattr(sysconfig, '_get_default_scheme', lambda: 'posix_prefix'))()\nprint('lib/python%s/dist-packages' % sysconfig.get_python_version() if s == 'posix_local' else os.path.relpath(sysconfig.get_path('platlib', s), sysconfig.get_config_var('platbase')))"
      OUTPUT_VARIABLE _rsc_py_site OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rsc_py_rc)
    if(NOT _rsc_py_rc EQUAL 0 OR _rsc_py_site STREQUAL "" OR IS_ABSOLUTE "${_rsc_py_site}" OR _rsc_py_site MATCHES "^\\.\\.")
      set(_rsc_py_site ${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages)
    endif()
    set(RSC_PYTHON_INSTALL_DIR ${_rsc_py_site} CACHE STRING
      "Where the Python module is installed, relative to the prefix (the interpreter's site directory)")
    message(STATUS "rsc: the Python module installs into <prefix>/${RSC_PYTHON_INSTALL_DIR}")
    install(TARGETS rsc_runtime_py LIBRARY DESTINATION ${RSC_PYTHON_INSTALL_DIR} COMPONENT rsc_runtime)
    if(NOT CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
      set(RSC_PYTHON_MODULE_DIR ${CMAKE_CURRENT_BINARY_DIR}/python PARENT_SCOPE)
      set(RSC_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)
      set(RSC_PYTHON_SITE_DIR ${RSC_PYTHON_INSTALL_DIR} PARENT_SCOPE)
    endif()
  else()
    message(STATUS "rsc: Python bindings skipped (python3-dev / pybind11-dev not found)")
  endif()
endif()
