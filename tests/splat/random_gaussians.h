#pragma once
// Seeded random splats for the file-format tests: centres in a 100-unit cube, log-uniform scales
// over [e^-7, e], random rotations, opacities in [0.01, 0.99], colours in [0, 1].
#include <cmath>
#include <random>
#include <vector>

#include "splat/gaussian.h"

namespace lfg::test {

inline std::vector<splat::Gaussian> random_gaussians(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(-50, 50), unit(0, 1), log_scale(-7, 1);
  std::normal_distribution<float> normal;
  std::vector<splat::Gaussian> out(n);
  for (splat::Gaussian& g : out) {
    g.position = {pos(rng), pos(rng), pos(rng)};
    g.scale = {std::exp(log_scale(rng)), std::exp(log_scale(rng)), std::exp(log_scale(rng))};
    g.rotation = Eigen::Quaternionf(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
    g.opacity = 0.01f + 0.98f * unit(rng);
    g.color = {unit(rng), unit(rng), unit(rng)};
  }
  return out;
}

}  // namespace lfg::test
