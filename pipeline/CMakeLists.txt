# The one composition of the stages (decode -> predict -> refine -> fuse -> splats -> export) that every
# command and the viewer run, and the validation protocol built on it. Above recon and splat, below ui
# and app: no GL, and no LibTorch (the model comes in as a recon/model/window_predictor.h).
lfg_library(lfg_pipeline)
target_link_libraries(lfg_pipeline PUBLIC lfg_splat lfg_fusion lfg_pose lfg_metrics lfg_synth lfg_datasets)
