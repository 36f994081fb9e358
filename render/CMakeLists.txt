# Draws given points, splats, cameras and trajectories through OpenGL (GLFW window, OSMesa, EGL).
# Link order matters: OSMesa must come before libGL/libOpenGL or glGetString returns NULL under OSMesa.
file(GLOB shader_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/shaders/*.glsl)
list(SORT shader_files)
string(REPLACE ";" "|" shader_list "${shader_files}")
set(embedded_shaders ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
add_custom_command(OUTPUT ${embedded_shaders}
  COMMAND ${CMAKE_COMMAND} -DSOURCES=${shader_list} -DOUTPUT=${embedded_shaders}
          -P ${CMAKE_SOURCE_DIR}/shaders/embed_shaders.cmake
  DEPENDS ${shader_files} ${CMAKE_SOURCE_DIR}/shaders/embed_shaders.cmake
  COMMENT "Embedding shaders/*.glsl" VERBATIM)

lfg_library(lfg_render)
target_sources(lfg_render PRIVATE ${embedded_shaders})
target_link_libraries(lfg_render PUBLIC lfg_splat lfg_metrics PRIVATE PkgConfig::OSMESA PkgConfig::EGL glfw)
target_include_directories(lfg_render SYSTEM PRIVATE ${STB_INCLUDE_DIR})
