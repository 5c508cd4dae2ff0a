# One library, one target per module; each links only the modules it may depend on
# (docs/design.md has the table; tools/check_deps.py enforces it for #includes).
set(ERD_INCLUDE_ROOT ${PROJECT_SOURCE_DIR}/src)

function(erd_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  add_library(erd_${name} STATIC ${M_SOURCES})
  target_include_directories(erd_${name} PUBLIC ${ERD_INCLUDE_ROOT})
  target_link_libraries(erd_${name} PUBLIC ${M_DEPS})
endfunction()

erd_module(core
  SOURCES core/dist.cpp core/error.cpp core/memory.cpp core/comma_list.cpp core/numpy_random.cpp core/parallel.cpp
    core/rng.cpp
  DEPS Threads::Threads)
if(MPI_CXX_FOUND)
  target_link_libraries(erd_core PUBLIC MPI::MPI_CXX)
  target_compile_definitions(erd_core PRIVATE ERD_HAVE_MPI)
endif()
erd_module(nn
  SOURCES nn/cholesky.cpp nn/conv.cpp nn/conv_dnnl.cpp nn/dct.cpp nn/gemm.cpp nn/gemm_bf16.cpp nn/gemm_small.cpp nn/layer_norm.cpp nn/linear.cpp nn/lstm.cpp nn/loss.cpp nn/optim.cpp nn/param_store.cpp nn/precision.cpp nn/scg.cpp
  DEPS erd_core Eigen3::Eigen PkgConfig::OPENBLAS)
# oneDNN runs on libgomp; erd_nn sets its thread count with omp_set_num_threads.
target_link_libraries(erd_nn PRIVATE DNNL::dnnl gomp)
erd_module(kinematics
  SOURCES kinematics/rotation.cpp kinematics/skeleton.cpp kinematics/forward_kinematics.cpp
    kinematics/positions.cpp kinematics/inverse_kinematics.cpp
  DEPS erd_core Eigen3::Eigen)
erd_module(data
  SOURCES data/expmap_reader.cpp data/h36m.cpp data/normalization.cpp data/test_windows.cpp
    data/expmap_writer.cpp data/streams.cpp data/training_set.cpp data/validation_split.cpp
  DEPS erd_core erd_kinematics PkgConfig::ZSTD)
erd_module(io
  SOURCES io/atomic_file.cpp io/bvh.cpp io/bvh_h36m.cpp io/bvh_motion.cpp io/gif.cpp io/half.cpp io/image.cpp io/json.cpp io/motion_store.cpp io/video.cpp
    io/npy.cpp io/safetensors.cpp io/table.cpp
  DEPS erd_core erd_kinematics PkgConfig::PNG)
# numpy's .npy / .npz (io/npy.h): zlib inflates the members of np.savez_compressed archives and
# computes the zip CRC-32 (Debian: zlib1g-dev).
find_package(ZLIB REQUIRED)
target_link_libraries(erd_io PRIVATE ZLIB::ZLIB)
erd_module(render
  SOURCES render/draw.cpp render/font.cpp render/plot.cpp render/skeleton_renderer.cpp render/stick_panel.cpp
  DEPS erd_core erd_kinematics erd_io)
erd_module(eval
  SOURCES eval/euler_error.cpp eval/long_term.cpp eval/motion_stats.cpp eval/mpjpe.cpp eval/pck.cpp eval/protocol.cpp eval/published.cpp eval/report.cpp eval/synthesis.cpp eval/video_eval.cpp eval/video_scores.cpp
    eval/recorded_predictions.cpp eval/report_format.cpp
  DEPS erd_core erd_kinematics erd_data erd_io)
erd_module(video
  SOURCES video/camera.cpp video/person_renderer.cpp video/targets.cpp video/world.cpp
  DEPS erd_core erd_kinematics erd_io Eigen3::Eigen)
erd_module(models
  SOURCES models/erd.cpp models/motion_mlp.cpp models/pose_cnn.cpp models/video_erd.cpp
  DEPS erd_core erd_nn erd_kinematics)
erd_module(train
  SOURCES train/benchmark.cpp train/checkpoint.cpp train/model_file.cpp train/data_parallel.cpp train/crbm_training.cpp train/gpdm_training.cpp train/mlp_training.cpp train/corpus.cpp train/store_streams.cpp train/network_data.cpp train/pose_training.cpp train/provenance.cpp train/resume_check.cpp train/run_log.cpp train/run_loop.cpp train/run_validation.cpp train/video_data.cpp train/video_erd_training.cpp train/video_eval.cpp train/video_validation.cpp train/windows.cpp train/trainer.cpp
  DEPS erd_core erd_nn erd_models erd_baselines erd_data erd_io erd_video)
erd_module(baselines
  SOURCES baselines/zero_velocity.cpp baselines/constant_velocity.cpp baselines/crbm.cpp baselines/gpdm.cpp baselines/ngram.cpp baselines/optical_flow.cpp baselines/viterbi.cpp
  DEPS erd_core erd_nn erd_kinematics erd_data Eigen3::Eigen)
target_include_directories(erd_baselines SYSTEM PRIVATE ${OPENCV_INCLUDE_DIR})
target_link_libraries(erd_baselines PRIVATE ${OPENCV_LIBRARIES})

# The model zoo: a model file or baseline name as an eval::Predictor, for the CLI and the Python
# module alike (both read model files exactly the same way).
erd_module(zoo
  SOURCES zoo/predictors.cpp
  DEPS erd_eval erd_baselines erd_train erd_models erd_io erd_data)
add_executable(erd_cli
  cli/main.cpp cli/cmd_bench.cpp cli/cmd_dataset.cpp cli/cmd_video.cpp cli/cmd_video_eval.cpp cli/cmd_video_train.cpp cli/cmd_eval.cpp cli/cmd_export.cpp cli/cmd_generate.cpp cli/cmd_info.cpp
  cli/cmd_plot.cpp cli/cmd_predict.cpp cli/cmd_render.cpp cli/cmd_train.cpp cli/horizon_errors.cpp cli/prefix.cpp cli/progress.cpp
  cli/train_baselines.cpp cli/train_networks.cpp cli/train_runs.cpp
  cli/data_flags.cpp cli/cmd_score.cpp cli/cmd_windows.cpp)
set_target_properties(erd_cli PROPERTIES OUTPUT_NAME erd RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(erd_cli PRIVATE erd_zoo erd_eval erd_baselines erd_train erd_render erd_video CLI11::CLI11)
target_compile_definitions(erd_cli PRIVATE ERD_VERSION="${PROJECT_VERSION}")

# The commit goes into every results file's provenance header. It is read at every build, not
# only when CMake configures, so that a binary built by a plain `make` (and copied to run a
# training from) names the tree it was built from (cmake/git_commit.cmake).
set(ERD_COMMIT_HEADER ${PROJECT_BINARY_DIR}/generated/erd_git_commit.h)
add_custom_target(erd_git_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${ERD_COMMIT_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${ERD_COMMIT_HEADER}
  COMMENT "Reading the git commit")
add_dependencies(erd_cli erd_git_commit)
target_include_directories(erd_cli PRIVATE ${PROJECT_BINARY_DIR}/generated)
set_source_files_properties(cli/data_flags.cpp PROPERTIES
  COMPILE_DEFINITIONS "ERD_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\""
  OBJECT_DEPENDS ${ERD_COMMIT_HEADER})
