# Teacher files for `lfg4d train` and their motion pseudo-labels.
lfg_library(lfg_teach)
target_link_libraries(lfg_teach PUBLIC lfg_fusion lfg_pose)
