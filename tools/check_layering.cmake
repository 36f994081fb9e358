# Every #include "FOLDER/..." of the project's own headers points one way: down the layers below.
# Run as `cmake -DSOURCE_DIR=<checkout> -P tools/check_layering.cmake` (a CTest test does, on every run
# of the suite); exits non-zero listing each include that runs back up. The libraries repeat the same
# order in their target_link_libraries, so a wrong-way call also fails to link; this catches the
# includes of inline code that no linker sees.
#
cmake_policy(SET CMP0057 NEW)
# A folder may include itself and the folders listed after it.
set(allowed_recon "recon")
set(allowed_recon/synth "recon/synth;recon")
set(allowed_recon/fusion "recon/fusion;recon")
set(allowed_recon/pose "recon/pose;recon")
set(allowed_recon/datasets "recon/datasets;recon")
set(allowed_recon/metrics "recon/metrics;recon/fusion;recon")
set(allowed_recon/teach "recon/teach;recon/fusion;recon/pose;recon")
set(allowed_recon/batch "recon/batch;recon/metrics;recon/fusion;recon")
set(allowed_recon/model "recon/model;recon")
set(allowed_recon/train "recon/train;recon/model;recon/teach;recon/fusion;recon/synth;recon/datasets;recon")
set(allowed_splat "splat;recon")
# The pipeline sees the model only through recon/model's torch-free headers (window_predictor.h).
set(allowed_pipeline "pipeline;splat;recon/model;recon/metrics;recon/datasets;recon/synth;recon/pose;recon/fusion;recon")
set(allowed_render "render;splat;recon/metrics;recon")
# ui/panels is part of lfg_ui: the viewer registers its panels.
set(allowed_ui "ui;ui/panels;render;pipeline;splat;recon")
set(allowed_ui/panels "ui/panels;ui;render;pipeline;splat;recon")
set(folders recon recon/synth recon/fusion recon/pose recon/datasets recon/metrics recon/teach recon/batch recon/model
    recon/train splat pipeline render ui ui/panels)
set(project_roots recon splat pipeline render ui app)

if(NOT SOURCE_DIR)
  message(FATAL_ERROR "check_layering: pass -DSOURCE_DIR=<the checkout>")
endif()
set(violations "")
foreach(folder ${folders})
  file(GLOB files ${SOURCE_DIR}/${folder}/*.h ${SOURCE_DIR}/${folder}/*.cpp)
  foreach(file ${files})
    file(STRINGS ${file} lines REGEX "^#include \"[a-z_]+/")
    foreach(line ${lines})
      string(REGEX REPLACE "^#include \"([a-z_/]+)/[^/\"]+\".*" "\\1" target "${line}")
      string(REGEX REPLACE "/.*" "" root "${target}")
      if(NOT root IN_LIST project_roots)
        continue()  # tests/... from a test seam, third-party headers
      endif()
      if(NOT target IN_LIST allowed_${folder})
        file(RELATIVE_PATH where ${SOURCE_DIR} ${file})
        string(REPLACE ";" ", " may "${allowed_${folder}}")
        list(APPEND violations "${where}: ${line} (${folder} may include only ${may})")
      endif()
    endforeach()
  endforeach()
endforeach()
if(violations)
  list(LENGTH violations count)
  string(REPLACE ";" "\n  " text "${violations}")
  message(FATAL_ERROR "includes that run back up the layers: ${count}\n  ${text}")
endif()
message(STATUS "layering: every include points down")
