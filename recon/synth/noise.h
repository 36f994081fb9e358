#pragma once
// Procedural texture noise: trilinear value noise with smooth interpolation and a fractal sum whose
// octaves fade out below the pixel footprint, so distant textures do not alias into flicker.
#include <Eigen/Core>
#include <cstdint>

namespace lfg::synth {

// Value noise in [0, 1] with unit lattice spacing.
float value_noise(const Eigen::Vector3f& p, uint32_t seed);

// Sum of `octaves` octaves starting at wavelength `wavelength` (metres), halving each octave, in
// [0, 1]. Octaves whose wavelength is below about two pixel footprints (metres per pixel at the hit)
// are faded out and replaced by their mean.
float fractal_noise(const Eigen::Vector3f& p, float wavelength, int octaves, float footprint, uint32_t seed);

}  // namespace lfg::synth
