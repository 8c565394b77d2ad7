# LTLf -> DFA benchmark: per-row time and states for tests/ltlf/cases.tsv.
# Run: bench_dfa [cases.tsv] [repeats]
add_executable(bench_dfa ${CMAKE_CURRENT_LIST_DIR}/dfa_cases.cpp)
target_link_libraries(bench_dfa PRIVATE rsc_dfa)
target_compile_definitions(bench_dfa PRIVATE RSC_LTLF_CASES="${PROJECT_SOURCE_DIR}/tests/ltlf/cases.tsv")
rsc_warnings(bench_dfa)
