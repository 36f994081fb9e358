# Prediction -> 4D scene: windows chained by Sim(3), pixels filtered once, static voxels, moving objects.
lfg_library(lfg_fusion)
target_link_libraries(lfg_fusion PUBLIC lfg_core nanoflann::nanoflann)
