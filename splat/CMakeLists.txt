# Gaussian scenes, initialisation from a fused scene, file formats, CPU reference rasteriser. No GL.
lfg_library(lfg_splat)
# zlib: SPZ's gzip stream; libwebp: SOG's lossless images. assimp is public so test_splat can load the GLB export back.
target_link_libraries(lfg_splat PUBLIC lfg_core assimp::assimp PRIVATE nanoflann::nanoflann ZLIB::ZLIB PkgConfig::WEBP)
