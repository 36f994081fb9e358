# Panels and the timeline. Timeline and playback state are plain C++ (no ImGui), tested without a window.
lfg_library(lfg_ui)
target_link_libraries(lfg_ui PUBLIC lfg_render)
