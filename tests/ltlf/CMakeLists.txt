# LTLf parser/printer/evaluator and LTLf -> DFA tests. cases.tsv: one formula a row,
# `states<TAB>accepting<TAB>formula`, the size of the complete minimal DFA (sink counted) and
# its accepting states, computed by an independent translator (a first-order encoding run
# through MONA), not by this project.
set(RSC_LTLF_CASES_FILE "${CMAKE_CURRENT_SOURCE_DIR}/cases.tsv")

add_executable(test_ltlf ltlf_parse_test.cpp)
target_link_libraries(test_ltlf PRIVATE rsc_lang GTest::gtest_main)
target_compile_definitions(test_ltlf PRIVATE RSC_LTLF_CASES="${RSC_LTLF_CASES_FILE}")
rsc_warnings(test_ltlf)
gtest_discover_tests(test_ltlf)

add_executable(test_dfa dfa_test.cpp dfa_scale_test.cpp)
target_link_libraries(test_dfa PRIVATE rsc_dfa nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_dfa PRIVATE RSC_LTLF_CASES="${RSC_LTLF_CASES_FILE}")
rsc_warnings(test_dfa)
gtest_discover_tests(test_dfa)
