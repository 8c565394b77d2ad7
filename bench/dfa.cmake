# LTLf -> DFA benchmark: per-row time and states for tests/ltlf/cases.tsv.
# Run: bench_dfa [cases.tsv] [repeats]
add_executable(bench_dfa ${CMAKE_CURRENT_LIST_DIR}/dfa_cases.cpp)
target_link_libraries(bench_dfa PRIVATE rsc_dfa)
target_compile_definitions(bench_dfa PRIVATE RSC_LTLF_CASES="${PROJECT_SOURCE_DIR}/tests/ltlf/cases.tsv")
rsc_warnings(bench_dfa)

# LTLf -> DFA at scale: F p1 & ... & F pn (n = 8..16), F(p1 & ... & pn), a G/U-heavy
# formula; states, wall time, peak RSS (one child process per case). Run: bench_dfa_scale
add_executable(bench_dfa_scale ${CMAKE_CURRENT_LIST_DIR}/dfa_scale.cpp)
target_link_libraries(bench_dfa_scale PRIVATE rsc_dfa)
rsc_warnings(bench_dfa_scale)
