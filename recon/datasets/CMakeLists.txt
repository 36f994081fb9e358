# Real datasets read for training and validation (CamVid's frames and labels).
lfg_library(lfg_datasets)
target_link_libraries(lfg_datasets PUBLIC lfg_core)
