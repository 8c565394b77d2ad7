# libFuzzer targets for the scene loader and the LTLf parser (built with -DRSC_FUZZ=ON and
# clang). tests/fuzz/run.sh builds them in their own build directory and runs each for a
# bounded time; with tests enabled, `ctest -R fuzz.` does a short run of each too.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "RSC_FUZZ needs clang (configure with CC=clang CXX=clang++); fuzz targets skipped")
  return()
endif()

include_directories(${PROJECT_SOURCE_DIR})
set(RSC_FUZZ_SANITIZERS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
# Instrument the code under test for coverage (libFuzzer's main comes from the targets).
target_compile_options(rsc_lang PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
# ... so everything linking it needs the sanitizer runtimes.
target_link_options(rsc_lang INTERFACE -fsanitize=fuzzer-no-link,address,undefined)

foreach(t scene ltlf)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_compile_options(fuzz_${t} PRIVATE ${RSC_FUZZ_SANITIZERS})
  target_link_options(fuzz_${t} PRIVATE ${RSC_FUZZ_SANITIZERS})
  target_link_libraries(fuzz_${t} PRIVATE rsc_lang)
  rsc_warnings(fuzz_${t})
  if(RSC_BUILD_TESTS)
    # A short, bounded run on the seed corpus; new inputs go to the build tree only. A fixed
    # seed and run count make the CI run reproducible (about 20 s each on 2 cores);
    # tests/fuzz/run.sh does open-ended runs.
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus-${t})
    file(MAKE_DIRECTORY ${work})
    if(t STREQUAL "scene")
      set(runs 30000)
    else()
      set(runs 150000)
    endif()
    add_test(NAME fuzz.${t}
             COMMAND fuzz_${t} -seed=1 -runs=${runs} -max_total_time=120 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
                     -dict=${CMAKE_CURRENT_SOURCE_DIR}/${t}.dict ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  endif()
endforeach()
