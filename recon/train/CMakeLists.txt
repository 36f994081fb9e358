# The LFG distillation trainer: losses, data from the synthetic world or teacher files, the training
# loop with checkpoints. Torch headers only in .cpp files and in the internal headers they share
# (losses.h); the public headers (trainer.h, train_config.h) are torch-free.
lfg_library(lfg_train)
target_link_libraries(lfg_train PUBLIC lfg_model lfg_synth lfg_datasets lfg_teach lfg_fusion PRIVATE ${TORCH_LIBRARIES})
target_include_directories(lfg_train SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
# The c10d backends the build found (top-level CMakeLists.txt); their headers test these macros.
if(GLOO_INCLUDE_DIR)
  target_compile_definitions(lfg_train PRIVATE USE_C10D_GLOO)
  target_include_directories(lfg_train SYSTEM PRIVATE ${GLOO_INCLUDE_DIR})
endif()
if(NCCL_INCLUDE_DIR)
  target_compile_definitions(lfg_train PRIVATE USE_C10D_NCCL)
  target_include_directories(lfg_train SYSTEM PRIVATE ${NCCL_INCLUDE_DIR})
endif()
