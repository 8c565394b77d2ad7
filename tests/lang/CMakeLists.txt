# Tests of the scene language (lang/): unit tests and golden-file tests.
set(RSC_GOLDEN_LANG_DIR ${PROJECT_SOURCE_DIR}/tests/golden/lang)

add_executable(rsc_lang_tests scene_test.cpp yaml_depth_test.cpp)
target_link_libraries(rsc_lang_tests PRIVATE rsc_lang GTest::gtest_main)
target_compile_definitions(rsc_lang_tests PRIVATE RSC_GOLDEN_LANG_DIR="${RSC_GOLDEN_LANG_DIR}"
                                                  RSC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
                                                  RSC_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
rsc_warnings(rsc_lang_tests)
gtest_discover_tests(rsc_lang_tests)

add_executable(rsc_golden_lang_runner golden_runner.cpp)
target_link_libraries(rsc_golden_lang_runner PRIVATE rsc_lang)
rsc_warnings(rsc_golden_lang_runner)

# One golden test: tests/golden/lang/NAME.rscene against NAME.err or NAME.out.
# Regenerate expectations with `RSC_UPDATE_GOLDEN=1 ctest -R golden.lang` (then review them).
function(rsc_golden_lang name)
  add_test(NAME golden.lang.${name} COMMAND rsc_golden_lang_runner ${RSC_GOLDEN_LANG_DIR} ${name})
endfunction()

# Valid scenes (expected: describe_scene's summary).
rsc_golden_lang(valid_minimal)
rsc_golden_lang(valid_full)
rsc_golden_lang(valid_class_atoms)
# Invalid scenes (expected: diagnostics), one error class each.
rsc_golden_lang(yaml_syntax)
rsc_golden_lang(yaml_tab_indent)
rsc_golden_lang(not_yaml)
rsc_golden_lang(empty)
rsc_golden_lang(huge)
rsc_golden_lang(deep_nesting)
rsc_golden_lang(version)
rsc_golden_lang(unknown_key)
rsc_golden_lang(missing_key)
rsc_golden_lang(duplicate_key)
rsc_golden_lang(wrong_type)
rsc_golden_lang(duplicate_name)
rsc_golden_lang(class_is_object)
rsc_golden_lang(unknown_location)
rsc_golden_lang(unknown_grasp_class)
rsc_golden_lang(unknown_link)
rsc_golden_lang(unknown_joint)
rsc_golden_lang(home_limits)
rsc_golden_lang(home_count)
rsc_golden_lang(two_at_location)
rsc_golden_lang(negative_numbers)
rsc_golden_lang(non_finite)
rsc_golden_lang(quat_not_unit)
rsc_golden_lang(missing_files)
rsc_golden_lang(bad_urdf)
rsc_golden_lang(ltlf_syntax)
rsc_golden_lang(ltlf_syntax_block)
rsc_golden_lang(atom_unknown)
rsc_golden_lang(atom_plain)
rsc_golden_lang(negative_k)
rsc_golden_lang(budget_zero)
rsc_golden_lang(many_errors)
