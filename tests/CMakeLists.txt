include(GoogleTest)

# erd_test(<path without .cpp> LIBS ...): one test binary per test file, discovered by CTest.
# Tests run from the source root so that the default data path ../shared/... resolves the
# same way as for the CLI; tests that need the real data set are labelled "data".
function(erd_test file)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  string(REPLACE "/" "_" name ${file})
  add_executable(${name} ${file}.cpp)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    ERD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ERD_BINARY="$<TARGET_FILE:erd_cli>")
  # Tests on the real data set have "Real" in their name and get the CTest label "data"
  # (`ctest -L data`, `ctest -LE data`); they skip with a message when the data is absent.
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 30
                       TEST_FILTER "-*Real*" PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 30
                       TEST_FILTER "*Real*" TEST_SUFFIX "_data"
                       PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1" LABELS data)
endfunction()

erd_test(core/numpy_random_test LIBS erd_core)
erd_test(core/parallel_test LIBS erd_core)
erd_test(core/rng_test LIBS erd_core)
erd_test(nn/gemm_test LIBS erd_nn)
erd_test(nn/linear_test LIBS erd_nn)
erd_test(nn/lstm_test LIBS erd_nn)
erd_test(nn/loss_test LIBS erd_nn)
erd_test(nn/optim_test LIBS erd_nn)
erd_test(nn/cholesky_test LIBS erd_nn)
erd_test(nn/scg_test LIBS erd_nn)
erd_test(models/erd_test LIBS erd_models)
erd_test(models/erd_torch_test LIBS erd_models erd_io)
erd_test(train/trainer_test LIBS erd_train)
erd_test(kinematics/rotation_test LIBS erd_kinematics)
erd_test(kinematics/forward_kinematics_test LIBS erd_kinematics erd_data)
erd_test(data/expmap_reader_test LIBS erd_data)
erd_test(data/h36m_test LIBS erd_data)
erd_test(data/normalization_test LIBS erd_data)
erd_test(data/test_windows_test LIBS erd_data)
erd_test(io/table_test LIBS erd_io)
erd_test(io/video_test LIBS erd_io)
erd_test(io/json_test LIBS erd_io)
erd_test(io/safetensors_test LIBS erd_io)
erd_test(io/half_test LIBS erd_io)
erd_test(io/gif_test LIBS erd_io)
erd_test(io/bvh_test LIBS erd_io erd_data)
erd_test(render/skeleton_renderer_test LIBS erd_render)
erd_test(render/plot_test LIBS erd_render)
erd_test(eval/euler_error_test LIBS erd_eval)
erd_test(eval/protocol_test LIBS erd_eval erd_baselines)
erd_test(baselines/baselines_test LIBS erd_baselines erd_eval)
erd_test(baselines/crbm_test LIBS erd_baselines)
erd_test(baselines/gpdm_test LIBS erd_baselines)
erd_test(cli/cli_test LIBS erd_core erd_io)
add_dependencies(cli_cli_test erd_cli)
erd_test(cli/train_test LIBS erd_io)
add_dependencies(cli_train_test erd_cli)
