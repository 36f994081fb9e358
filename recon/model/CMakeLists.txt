# The LFG / pi3 network in LibTorch, safetensors weights and windowed inference.
# <torch/torch.h> is included only by .cpp files here: it costs ~18 s per translation unit.
lfg_library(lfg_model)
target_link_libraries(lfg_model PUBLIC lfg_core PRIVATE ${TORCH_LIBRARIES})
target_include_directories(lfg_model SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
