# The synthetic driving world: a seeded street rendered by ray casting, with exact ground truth.
lfg_library(lfg_synth)
target_link_libraries(lfg_synth PUBLIC lfg_core)
