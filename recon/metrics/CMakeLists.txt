# Scores against ground truth and without it: depth, pose, segmentation, motion, whole-clip trajectories.
lfg_library(lfg_metrics)
target_link_libraries(lfg_metrics PUBLIC lfg_fusion)
