# Benchmarks are built in CI (so they do not rot) and run by hand on a quiet machine.
function(erd_bench name)
  cmake_parse_arguments(B "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${B_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})  # bench/bench_util.h
  target_compile_definitions(${name} PRIVATE ERD_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                             ERD_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
endfunction()

erd_bench(bench_expmap_reader LIBS erd_data)
erd_bench(bench_bvh LIBS erd_io)
erd_bench(bench_erd LIBS erd_train)
target_compile_definitions(bench_erd PRIVATE ERD_BINARY="$<TARGET_FILE:erd_cli>")
add_dependencies(bench_erd erd_cli)
erd_bench(bench_render LIBS erd_render erd_data)
erd_bench(bench_mlp LIBS erd_models)
erd_bench(bench_pose_cnn LIBS erd_models)
erd_bench(bench_gemm LIBS erd_nn PkgConfig::OPENBLAS)
