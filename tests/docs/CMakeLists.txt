# Every scene shown in docs/ is a file of the repository that compiles (doc_scenes_test.cpp).
add_executable(doc_scenes_test doc_scenes_test.cpp)
target_link_libraries(doc_scenes_test PRIVATE rsc_compiler GTest::gtest_main)
target_compile_definitions(doc_scenes_test PRIVATE RSC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rsc_warnings(doc_scenes_test)
gtest_discover_tests(doc_scenes_test TEST_PREFIX docs. DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 600)

# Every C++ / C code block of docs/runtime.md compiles (with -Wall -Wextra -Werror) against
# the runtime's and the planning library's headers; every Python block is valid Python.
add_test(NAME docs.runtime_examples
  COMMAND ${CMAKE_COMMAND} -DDOC=${PROJECT_SOURCE_DIR}/docs/runtime.md -DWORK=${CMAKE_CURRENT_BINARY_DIR}/runtime_examples
    -DCXX=${CMAKE_CXX_COMPILER} -DCC=${CMAKE_C_COMPILER} -DPY=${RSC_PYTHON_EXECUTABLE}
    "-DINCLUDES=${PROJECT_SOURCE_DIR}/runtime/include;${PROJECT_SOURCE_DIR}/runtime/planning/include"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/doc_examples_test.cmake)
set_tests_properties(docs.runtime_examples PROPERTIES TIMEOUT 300)
