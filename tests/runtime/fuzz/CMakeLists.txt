# libFuzzer target for the .rstrat loader + executive (tests/fuzz/fuzz_rstrat.cpp).
# Included from tests/runtime/CMakeLists.txt when RSC_FUZZ is ON; needs clang.
if(NOT RSC_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "RSC_FUZZ needs clang: fuzz_rstrat skipped")
  return()
endif()
set(_san -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
# A coverage-instrumented copy of the runtime, so the normal rsc_runtime stays uninstrumented.
file(GLOB _rt_src CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/runtime/src/*.cpp)
add_library(rsc_runtime_fuzzcov STATIC ${_rt_src})
target_include_directories(rsc_runtime_fuzzcov PUBLIC ${PROJECT_SOURCE_DIR}/runtime/include)
target_compile_options(rsc_runtime_fuzzcov PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
# describe.cpp's version string, as runtime/CMakeLists.txt sets it for rsc_runtime (there
# per source file, in that directory only).
target_compile_definitions(rsc_runtime_fuzzcov PRIVATE RSC_RUNTIME_VERSION_STRING="${PROJECT_VERSION}")
rsc_warnings(rsc_runtime_fuzzcov)

add_executable(fuzz_rstrat ${PROJECT_SOURCE_DIR}/tests/fuzz/fuzz_rstrat.cpp)
target_compile_options(fuzz_rstrat PRIVATE ${_san})
target_link_options(fuzz_rstrat PRIVATE ${_san})
target_link_libraries(fuzz_rstrat PRIVATE rsc_runtime_fuzzcov)
target_include_directories(fuzz_rstrat PRIVATE ${PROJECT_SOURCE_DIR})  # tests/runtime/rstrat_bytes.hpp
rsc_warnings(fuzz_rstrat)

# Seed corpus: the sample table, whole and as a bare payload (the harness adds the header).
set(_seed ${CMAKE_CURRENT_BINARY_DIR}/seed-rstrat)
add_custom_command(OUTPUT ${_seed}/sample.rstrat ${_seed}/sample.payload
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_seed}
  COMMAND rsc_runtime_sample ${_seed}/sample.rstrat
  COMMAND rsc_runtime_sample --payload ${_seed}/sample.payload
  DEPENDS rsc_runtime_sample)
add_custom_target(fuzz_rstrat_seed DEPENDS ${_seed}/sample.rstrat ${_seed}/sample.payload)
add_dependencies(fuzz_rstrat fuzz_rstrat_seed)
set(_work ${CMAKE_CURRENT_BINARY_DIR}/corpus-rstrat)
file(MAKE_DIRECTORY ${_work})
add_test(NAME fuzz.rstrat
  COMMAND fuzz_rstrat -seed=1 -runs=120000 -max_total_time=120 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
          ${_work} ${_seed})
