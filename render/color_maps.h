#pragma once
// Colour maps shared by the 3D layers and the 2D figures: depth (turbo-like), confidence and motion
// (dark to bright), semantic classes (the fixed 7-colour palette of recon/semantics.h).
#include <array>
#include <cstdint>

namespace lfg::render {

using Rgb8 = std::array<uint8_t, 3>;

// t in [0,1] (clamped) to a perceptually ordered rainbow: blue (near) ... red (far).
Rgb8 turbo(float t);
// t in [0,1] (clamped) from near black through magenta to yellow (for probabilities).
Rgb8 magma(float t);
// Class id 0..6 to its palette colour; anything else to mid grey.
Rgb8 class_color(int class_id);

}  // namespace lfg::render
