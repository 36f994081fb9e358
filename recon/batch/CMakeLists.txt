# Many clips into one folder, resumable and sharded (Slurm arrays, Kubernetes Indexed Jobs).
lfg_library(lfg_batch)
target_link_libraries(lfg_batch PUBLIC lfg_metrics lfg_fusion)
