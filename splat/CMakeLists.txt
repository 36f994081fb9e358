# Gaussian scenes, initialisation from a fused scene, file formats, CPU reference rasteriser. No GL.
lfg_library(lfg_splat)
target_link_libraries(lfg_splat PUBLIC lfg_recon PRIVATE assimp::assimp)
