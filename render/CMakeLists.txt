# Draws given points, splats, cameras and trajectories through OpenGL (GLFW window, OSMesa, EGL).
# Link order matters: OSMesa must come before libGL/libOpenGL or glGetString returns NULL under OSMesa.
lfg_library(lfg_render)
target_link_libraries(lfg_render PUBLIC lfg_splat PRIVATE PkgConfig::OSMESA PkgConfig::EGL glfw)
target_include_directories(lfg_render SYSTEM PRIVATE ${STB_INCLUDE_DIR})
