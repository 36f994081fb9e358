# Geometric pose refinement: point tracks (OpenCV) and a window's cameras solved with Ceres.
lfg_library(lfg_pose)
target_link_libraries(lfg_pose PUBLIC lfg_core PRIVATE Ceres::ceres)
