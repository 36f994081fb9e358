# recon/ is one library per folder, each linking only the ones below it, so a call that reaches up the
# layers fails to link (shared libraries refuse undefined symbols) and tools/check_layering.cmake
# catches the includes no linker sees. None of them knows GL; only recon/model and recon/train know
# LibTorch.
#
# lfg_core (this folder): the data model and its files (clips, predictions, scenes, .npz, network view,
# camera calibration), errors and small utilities.
lfg_library(lfg_core)
# library_logs.cpp quiets glog (Ceres's and c10d's), OpenCV and libpng, and finds libpng's own
# function with dlsym.
target_link_libraries(lfg_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json spdlog::spdlog ${OpenCV_LIBS}
                      PRIVATE ZLIB::ZLIB PNG::PNG glog::glog ${CMAKE_DL_LIBS})
target_include_directories(lfg_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(lfg_core PUBLIC LFG_VERSION="${PROJECT_VERSION}")
# The bundled model's source-tree location (recon/bundled_model.cpp), baked in at build time.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/bundled_model.cpp PROPERTIES
                            COMPILE_DEFINITIONS LFG_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets")

add_subdirectory(synth)     # lfg_synth: the synthetic driving world with exact ground truth
add_subdirectory(datasets)  # lfg_datasets: CamVid's frames and labels
add_subdirectory(fusion)    # lfg_fusion: windows chained, filtered and fused into a 4D scene
add_subdirectory(pose)      # lfg_pose: geometric pose refinement from point tracks
add_subdirectory(metrics)   # lfg_metrics: depth, pose, segmentation, motion and whole-clip scores
add_subdirectory(teach)     # lfg_teach: teacher files for training, with motion pseudo-labels
add_subdirectory(batch)     # lfg_batch: many clips into one folder, resumably and sharded
