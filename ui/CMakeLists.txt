# The viewer, its panels (panels/) and the timeline. Timeline and playback state are plain C++ (no ImGui),
# tested without a window.
#
# Debian's prebuilt ImGui OpenGL3 backend (in libimgui.a) loads GL through its own gl3w, which fails under
# OSMesa. The backend sources Debian ships are compiled here instead (referenced in place, not copied),
# with IMGUI_IMPL_OPENGL_LOADER_CUSTOM and render/gl_api.h force-included, so ImGui's GL calls go through
# lfg4d's one loader like the renderer's. Our objects come first, so the archive's copies are never pulled.
find_path(IMGUI_BACKEND_SOURCES imgui_impl_opengl3.cpp PATHS /usr/share/doc/libimgui-dev/examples/backends
          NO_DEFAULT_PATH)
lfg_require(IMGUI_BACKEND_SOURCES libimgui-dev "the Dear ImGui backend sources (imgui_impl_opengl3.cpp)")
set(imgui_gl3 ${IMGUI_BACKEND_SOURCES}/imgui_impl_opengl3.cpp)
set(imgui_glfw ${IMGUI_BACKEND_SOURCES}/imgui_impl_glfw.cpp)
set_source_files_properties(${imgui_gl3} PROPERTIES COMPILE_DEFINITIONS IMGUI_IMPL_OPENGL_LOADER_CUSTOM
                            COMPILE_OPTIONS "-include;render/gl_api.h;-w")
set_source_files_properties(${imgui_glfw} PROPERTIES COMPILE_OPTIONS "-w")

lfg_library(lfg_ui)
file(GLOB panel_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/panels/*.cpp)  # one file per panel
target_sources(lfg_ui PRIVATE ${panel_sources} ${imgui_gl3} ${imgui_glfw})
list(TRANSFORM IMGUI_INCLUDE_DIRS APPEND /backends OUTPUT_VARIABLE imgui_backend_headers)
target_include_directories(lfg_ui SYSTEM PRIVATE ${imgui_backend_headers})
target_link_libraries(lfg_ui PUBLIC lfg_render lfg_pipeline PkgConfig::IMGUI PRIVATE glfw)
