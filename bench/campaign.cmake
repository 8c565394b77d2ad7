# The soundness campaign (docs/campaign.md): a scene generator and an independent k = 0
# direct search (a small library the tests reuse), the bench_campaign driver, and its CI
# slice: one scene per family, fewer runs, a few minutes at most on 2 cores.
add_library(rsc_campaign STATIC ${CMAKE_CURRENT_LIST_DIR}/scenegen.cpp ${CMAKE_CURRENT_LIST_DIR}/direct_search.cpp)
target_include_directories(rsc_campaign PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rsc_campaign PUBLIC rsc_compiler)
rsc_warnings(rsc_campaign)

add_executable(bench_campaign ${CMAKE_CURRENT_LIST_DIR}/campaign.cpp)
target_link_libraries(bench_campaign PRIVATE rsc_campaign)
target_compile_definitions(bench_campaign PRIVATE RSC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rsc_warnings(bench_campaign)

if(RSC_BUILD_TESTS)
  add_executable(campaign_test ${CMAKE_CURRENT_LIST_DIR}/campaign_test.cpp)
  target_link_libraries(campaign_test PRIVATE rsc_campaign GTest::gtest_main)
  target_compile_definitions(campaign_test PRIVATE RSC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  rsc_warnings(campaign_test)
  gtest_discover_tests(campaign_test TEST_PREFIX campaign. DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()

# The CI slice: the first scene of every family, 20 random and 5 adversarial runs (about
# 15 s in Release on 2 busy cores). It fails on a refused generated scene, a crash, or any
# violating run or k = 0 false negative (the compiler before the geometry-game fix had 22
# violating runs here: rows_1 collided in 17 of its 25 runs, shelves_1 in 5; docs/campaign.md).
if(RSC_BUILD_TESTS)
  set(RSC_CAMPAIGN_SLICE_MAX_VIOLATIONS 0 CACHE STRING "campaign.slice: violating runs allowed")
  set(RSC_CAMPAIGN_SLICE_MAX_FALSE_NEGATIVES 0 CACHE STRING "campaign.slice: k = 0 false negatives allowed")
  add_test(NAME campaign.slice
           COMMAND bench_campaign --per-family 1 --random-runs 20 --adversarial-runs 5
                   --out ${CMAKE_CURRENT_BINARY_DIR}/campaign_slice
                   --max-violations ${RSC_CAMPAIGN_SLICE_MAX_VIOLATIONS}
                   --max-false-negatives ${RSC_CAMPAIGN_SLICE_MAX_FALSE_NEGATIVES})
  set_tests_properties(campaign.slice PROPERTIES TIMEOUT 900)
endif()
