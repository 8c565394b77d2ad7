# LTLf parser/printer/evaluator and LTLf -> DFA tests (issue 3). The cases file is read
# from the project's shared folder (RSC_SHARED_DIR).
set(RSC_LTLF_CASES_FILE "${RSC_SHARED_DIR}/ltlf/cases.tsv")

add_executable(test_ltlf test_ltlf_parse.cpp)
target_link_libraries(test_ltlf PRIVATE rsc_lang GTest::gtest_main)
target_compile_definitions(test_ltlf PRIVATE RSC_LTLF_CASES="${RSC_LTLF_CASES_FILE}")
rsc_warnings(test_ltlf)
gtest_discover_tests(test_ltlf)

add_executable(test_dfa test_dfa.cpp)
target_link_libraries(test_dfa PRIVATE rsc_dfa nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_dfa PRIVATE RSC_LTLF_CASES="${RSC_LTLF_CASES_FILE}")
rsc_warnings(test_dfa)
gtest_discover_tests(test_dfa)
