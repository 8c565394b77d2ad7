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
