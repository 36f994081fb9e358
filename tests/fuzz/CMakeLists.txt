# The readers built with ASan + UBSan on their own, for two uses: libFuzzer targets (LFG_FUZZ=ON, clang),
# one per input format, linked with -fsanitize=fuzzer; and test_parsers, the reader tests over the same
# instrumented code, which `./setup.sh test` runs in a gcc LFG_SANITIZE build
# (docs/sanitizers-and-fuzzing.md). tests/fuzz/run.sh TARGET SECONDS runs one fuzz target.
# Both compile just the reading code they exercise (listed here) rather than the whole recon libraries /
# lfg_splat / lfg_model libraries: the build then takes minutes, not an hour, and needs no LibTorch.
# make_fuzz_seeds, which uses the full writers, is built by the normal build.
set(src ${CMAKE_SOURCE_DIR})
add_library(lfg_fuzz_parsers STATIC
  ${src}/recon/atomic_file.cpp ${src}/recon/file_read.cpp ${src}/recon/half_float.cpp ${src}/recon/npy_header.cpp
  ${src}/recon/npz.cpp ${src}/recon/prediction.cpp ${src}/recon/prediction_io.cpp ${src}/recon/prediction_frames.cpp
  ${src}/recon/scene.cpp
  ${src}/recon/fusion/scene_io.cpp ${src}/recon/metrics/trajectory_io.cpp
  ${src}/splat/gaussian.cpp ${src}/splat/ply_header.cpp ${src}/splat/ply_3dgs.cpp ${src}/splat/splat_file.cpp
  ${src}/recon/model/safetensors.cpp ${src}/recon/model/model_config.cpp ${src}/recon/model/espnet_layout.cpp
  ${src}/recon/train/train_config.cpp
  ${src}/recon/batch/manifest.cpp ${src}/recon/batch/output_layout.cpp ${src}/recon/clip.cpp
  ${src}/recon/camera_calibration.cpp ${src}/recon/network_view.cpp ${src}/recon/thread_count.cpp
  ${src}/recon/zip_archive.cpp ${src}/recon/instance_track.cpp)
target_include_directories(lfg_fuzz_parsers PUBLIC ${src})
target_include_directories(lfg_fuzz_parsers SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(lfg_fuzz_parsers PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json spdlog::spdlog ${OpenCV_LIBS}
                      ZLIB::ZLIB)

if(LFG_FUZZ)
  set(targets npz npy prediction scene ply splat safetensors train_config trajectory manifest)
  foreach(name ${targets})
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE lfg_fuzz_parsers)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
    list(APPEND fuzz_executables fuzz_${name})
  endforeach()
  add_custom_target(fuzz_all DEPENDS ${fuzz_executables})
endif()

# The reader tests over the same instrumented code: the ASan + UBSan run of the npz, prediction,
# scene, PLY, .splat and training-config tests without building the whole project (docs/sanitizers-and-fuzzing.md).
add_executable(test_parsers ${src}/tests/common/test_support.cpp
  ${src}/tests/recon/npz_test.cpp ${src}/tests/recon/npz_hostile_test.cpp ${src}/tests/recon/prediction_io_test.cpp
  ${src}/tests/recon/prediction_hostile_test.cpp ${src}/tests/recon/scene_io_hostile_test.cpp
  ${src}/tests/recon/write_fault_test.cpp ${src}/tests/splat/splat_ply_3dgs_test.cpp ${src}/tests/splat/splat_file_test.cpp
  ${src}/tests/splat/splat_hostile_test.cpp ${src}/tests/train/train_config_test.cpp
  ${src}/tests/train/train_config_hostile_test.cpp ${src}/recon/train/augment.cpp ${src}/recon/train/schedule.cpp)
target_link_libraries(test_parsers PRIVATE lfg_fuzz_parsers GTest::gtest_main)
target_compile_definitions(test_parsers PRIVATE LFG_SHARED_DIR="${LFG_SHARED_DIR}" LFG_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           LFG_BINARY_DIR="${CMAKE_BINARY_DIR}")
set_target_properties(test_parsers PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)

# The fusion library's tests over the same instrumented build: fusion, the synthetic world its fixtures
# render, and the core files they use beyond the readers (the flow's grey images, the synthetic clip's
# video writer), compiled here (not all of recon, which takes three times longer under
# the sanitizers) on top of the readers above. `./setup.sh test` runs it after test_parsers.
file(GLOB fusion_sources CONFIGURE_DEPENDS ${src}/recon/fusion/*.cpp ${src}/recon/synth/*.cpp)
list(REMOVE_ITEM fusion_sources ${src}/recon/fusion/scene_io.cpp)  # already in lfg_fuzz_parsers
file(GLOB fusion_tests CONFIGURE_DEPENDS ${src}/tests/recon/fusion_*.cpp)
add_executable(test_fusion_sanitized ${src}/tests/common/test_support.cpp ${fusion_tests} ${fusion_sources}
  ${src}/recon/gray_image.cpp ${src}/recon/clip_camera.cpp ${src}/recon/video_writer.cpp)
target_link_libraries(test_fusion_sanitized PRIVATE lfg_fuzz_parsers nanoflann::nanoflann GTest::gtest_main)
target_compile_definitions(test_fusion_sanitized PRIVATE LFG_SHARED_DIR="${LFG_SHARED_DIR}"
                           LFG_SOURCE_DIR="${CMAKE_SOURCE_DIR}" LFG_BINARY_DIR="${CMAKE_BINARY_DIR}")
set_target_properties(test_fusion_sanitized PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
