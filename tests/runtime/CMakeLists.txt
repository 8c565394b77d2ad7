# Runtime tests: loader/writer, executive (against an independently solved sample game),
# C API, and the installed-package controller example.
add_executable(rsc_runtime_tests table_io_test.cpp executive_test.cpp c_api_test.cpp controller_test.cpp
  contract_test.cpp tick_test.cpp symmetry_test.cpp)
target_link_libraries(rsc_runtime_tests PRIVATE rsc_runtime GTest::gtest_main)
target_include_directories(rsc_runtime_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
rsc_warnings(rsc_runtime_tests)
gtest_discover_tests(rsc_runtime_tests DISCOVERY_TIMEOUT 60)

add_executable(rsc_runtime_sample write_sample.cpp)
target_link_libraries(rsc_runtime_sample PRIVATE rsc_runtime)
target_include_directories(rsc_runtime_sample PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
rsc_warnings(rsc_runtime_sample)

set(_rsc_rt_flags "")
if(RSC_SANITIZE)
  set(_rsc_rt_flags "-fsanitize=address,undefined")
endif()
# With the planning library: it is installed too and the planning controller runs on the
# arch table compiled by `rsc`.
set(_rsc_planning_args "")
if(TARGET rsc_planning AND TARGET rsc)
  set(_rsc_planning_args -DRSC=$<TARGET_FILE:rsc>)
endif()
add_test(NAME runtime.installed_controller
  COMMAND ${CMAKE_COMMAND} ${_rsc_planning_args}
    -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSRC_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
    -DSAMPLE=$<TARGET_FILE:rsc_runtime_sample> -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX=${CMAKE_CXX_COMPILER} -DCC=${CMAKE_C_COMPILER} -DCXX_FLAGS=${_rsc_rt_flags}
    -DPY=${RSC_PYTHON_EXECUTABLE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(runtime.installed_controller PROPERTIES TIMEOUT 300)

if(RSC_FUZZ)
  add_subdirectory(fuzz)
endif()

# Steady-state allocations (replaces the global operator new: its own binary).
add_executable(rsc_runtime_alloc_tests alloc_test.cpp)
target_link_libraries(rsc_runtime_alloc_tests PRIVATE rsc_runtime GTest::gtest_main)
target_include_directories(rsc_runtime_alloc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
rsc_warnings(rsc_runtime_alloc_tests)
gtest_discover_tests(rsc_runtime_alloc_tests DISCOVERY_TIMEOUT 60)

# Python bindings and the Python example controller (not in sanitizer builds).
if(RSC_PYTHON_MODULE_DIR)
  add_test(NAME runtime.python
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${RSC_PYTHON_MODULE_DIR}
      ${CMAKE_COMMAND} -DPY=${RSC_PYTHON_EXECUTABLE} -DSAMPLE=$<TARGET_FILE:rsc_runtime_sample>
        -DWORK=${CMAKE_CURRENT_BINARY_DIR}/python_test -DSRC=${PROJECT_SOURCE_DIR}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/python_test.cmake)
  set_tests_properties(runtime.python PROPERTIES TIMEOUT 120)
  # The documented install: the module lands in <prefix>/<RSC_PYTHON_INSTALL_DIR> and imports
  # from there (docs/runtime.md "Python").
  add_test(NAME runtime.python_install
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/python_install
      -DSITE=${RSC_PYTHON_SITE_DIR} -DPY=${RSC_PYTHON_EXECUTABLE}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/python_install_test.cmake)
  set_tests_properties(runtime.python_install PROPERTIES TIMEOUT 120)
endif()
