#pragma once
// IEEE half and bfloat16 <-> float32 conversions (round to nearest even), shared by the safetensors
// reader/writer and the .npy reader (numpy's '<f2').
#include <cstdint>

namespace lfg {

float half_to_float(uint16_t bits);
float bfloat16_to_float(uint16_t bits);
uint16_t float_to_half(float value);
uint16_t float_to_bfloat16(float value);

}  // namespace lfg
