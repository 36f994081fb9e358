# Video, data model, synthetic world, metrics, geometric pose refinement, fusion, batches of clips and the teacher files' motion labels. No GL, no LibTorch (that is recon/model).
lfg_library(lfg_recon)
file(GLOB subdir_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/synth/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/metrics/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/fusion/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/pose/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/datasets/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/batch/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/teach/*.cpp)
target_sources(lfg_recon PRIVATE ${subdir_sources})
target_link_libraries(lfg_recon PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json spdlog::spdlog
                      ${OpenCV_LIBS} nanoflann::nanoflann PRIVATE ZLIB::ZLIB Ceres::ceres PNG::PNG ${CMAKE_DL_LIBS})
target_include_directories(lfg_recon SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(lfg_recon PUBLIC LFG_VERSION="${PROJECT_VERSION}")
# The bundled model's source-tree location (recon/bundled_model.cpp), baked in at build time.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/bundled_model.cpp PROPERTIES
                            COMPILE_DEFINITIONS LFG_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets")
