# libFuzzer targets (clang only; cmake -DERD_FUZZ=ON, see scripts/sanitize.sh). The library
# is instrumented with -fsanitize=fuzzer-no-link by the top-level CMakeLists; each target
# links libFuzzer's main. Seeds are in corpus/<target>/, dictionaries in dict/.
function(erd_fuzz name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  # Every committed seed (regressions included) runs once under the sanitizers in ctest.
  string(REPLACE "fuzz_" "" seeds ${name})
  add_test(NAME ${name}_seeds COMMAND ${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${seeds})
endfunction()

erd_fuzz(fuzz_expmap_text LIBS erd_data)
erd_fuzz(fuzz_expmap_zst LIBS erd_data)
erd_fuzz(fuzz_bvh LIBS erd_io)
erd_fuzz(fuzz_safetensors LIBS erd_io)
erd_fuzz(fuzz_json LIBS erd_io)
erd_fuzz(fuzz_store_index LIBS erd_io)
erd_fuzz(fuzz_model_file LIBS erd_train)
