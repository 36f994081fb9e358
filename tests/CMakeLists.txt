# One test executable per area (tests/<area>/*.cpp); GL tests carry the label "gl" (ctest -LE gl skips them).
include(GoogleTest)
add_library(lfg_test_common STATIC common/test_support.cpp)
target_link_libraries(lfg_test_common PUBLIC lfg_core GTest::gtest)
target_include_directories(lfg_test_common PUBLIC ${CMAKE_SOURCE_DIR})
# Absolute source and build paths (golden images, the bundled model, the lfg4d binary): never derived
# from __FILE__, which a compiler cache may make relative.
target_compile_definitions(lfg_test_common PUBLIC LFG_SHARED_DIR="${LFG_SHARED_DIR}"
                           LFG_SOURCE_DIR="${CMAKE_SOURCE_DIR}" LFG_BINARY_DIR="${CMAKE_BINARY_DIR}")

function(lfg_test_area area)
  cmake_parse_arguments(ARG "" "LABEL" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${area} ${sources})
  target_link_libraries(test_${area} PRIVATE lfg_test_common ${ARG_LIBS} GTest::gtest_main)
  set(props "")
  if(ARG_LABEL)
    set(props PROPERTIES LABELS ${ARG_LABEL})
  endif()
  gtest_discover_tests(test_${area} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60 ${props})
endfunction()

lfg_test_area(recon LIBS lfg_batch lfg_teach lfg_metrics lfg_fusion lfg_pose lfg_synth lfg_datasets ZLIB::ZLIB)  # the hostile .npz tests deflate members themselves
lfg_test_area(model LIBS lfg_model lfg_fusion lfg_synth)
lfg_test_area(train LIBS lfg_train ${TORCH_LIBRARIES})
if(TARGET test_train)
  target_include_directories(test_train SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})  # tests reach the internal losses.h
  # One rank of the distributed test, which launches two of them on 127.0.0.1.
  add_executable(train_worker train/worker/train_worker.cpp)
  target_link_libraries(train_worker PRIVATE lfg_train)
  target_compile_definitions(test_train PRIVATE LFG_TRAIN_WORKER="$<TARGET_FILE:train_worker>")
  add_dependencies(test_train train_worker lfg4d)  # the teach test runs `lfg4d teach` and `lfg4d train`
endif()
lfg_test_area(splat LIBS lfg_splat lfg_metrics lfg_synth)
lfg_test_area(pipeline LIBS lfg_pipeline lfg_model)
lfg_test_area(render LIBS lfg_render lfg_fusion LABEL gl)
lfg_test_area(render_nogl LIBS lfg_render)
lfg_test_area(ui LIBS lfg_ui)
lfg_test_area(ui_gl LIBS lfg_ui lfg_model lfg_synth LABEL gl)
if(TARGET test_ui_gl)
  target_link_libraries(test_ui_gl PRIVATE glfw)
  target_sources(test_ui_gl PRIVATE ${CMAKE_SOURCE_DIR}/tests/render/render_test_support.cpp)  # the golden images' comparison
  add_dependencies(test_ui_gl lfg4d)  # the window tests run `lfg4d view`
endif()
lfg_test_area(app LIBS lfg_fusion lfg_synth)
if(TARGET test_app)
  add_dependencies(test_app lfg4d)  # these tests run the command line itself
  if(TARGET test_train)
    add_dependencies(test_app test_model test_train)  # tools/gpu-check.sh --cpu runs their parity and distributed tests
  endif()
endif()

# Seed corpora for the fuzz targets of tests/fuzz, written by the project's own writers.
add_executable(make_fuzz_seeds fuzz/make_fuzz_seeds.cpp ${CMAKE_SOURCE_DIR}/recon/train/train_config.cpp
               ${CMAKE_SOURCE_DIR}/recon/model/random_weights.cpp ${CMAKE_SOURCE_DIR}/recon/model/safetensors.cpp
               ${CMAKE_SOURCE_DIR}/recon/model/model_config.cpp ${CMAKE_SOURCE_DIR}/recon/model/espnet_layout.cpp)
target_include_directories(make_fuzz_seeds PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(make_fuzz_seeds PRIVATE lfg_splat lfg_synth lfg_fusion ZLIB::ZLIB)
set_target_properties(make_fuzz_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)

# Includes point down the layers (tools/check_layering.cmake), and the check does fail on one that
# reaches up (a fixture tree where fusion includes splat/).
add_test(NAME Layering.IncludesPointDown
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/tools/check_layering.cmake)
add_test(NAME Layering.AnIncludeThatReachesUpFails
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/layering/wrong_way
                 -P ${CMAKE_SOURCE_DIR}/tools/check_layering.cmake)
set_tests_properties(Layering.AnIncludeThatReachesUpFails PROPERTIES
                     PASS_REGULAR_EXPRESSION "includes that run back up the layers: 1.*recon/fusion/reaches_up.h: #include \"splat/gaussian.h\"")
