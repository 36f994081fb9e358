# main and one short file per subcommand: parse options, call the libraries, report.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(lfg4d ${sources})
target_link_libraries(lfg4d PRIVATE lfg_ui lfg_pipeline lfg_batch lfg_teach lfg_model lfg_train CLI11::CLI11)
target_compile_definitions(lfg4d PRIVATE LFG_SHARED_DIR="${LFG_SHARED_DIR}")
set_target_properties(lfg4d PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
