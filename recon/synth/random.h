#pragma once
// Deterministic randomness for the synthetic world: a SplitMix64 stream for layout decisions and
// integer hashes for procedural textures. Our own arithmetic (not <random> distributions) so the
// world is identical on every platform and standard library.
#include <cstdint>

namespace lfg::synth {

inline uint64_t mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Combines a seed with up to three integers into a new, well-mixed seed.
inline uint64_t derive_seed(uint64_t seed, int64_t a, int64_t b = 0, int64_t c = 0) {
  uint64_t h = mix64(seed + 0x9e3779b97f4a7c15ULL);
  h = mix64(h ^ static_cast<uint64_t>(a));
  h = mix64(h ^ (static_cast<uint64_t>(b) * 0x632be59bd9b4e019ULL));
  return mix64(h ^ (static_cast<uint64_t>(c) * 0x85ebca77c2b2ae63ULL));
}

class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}
  uint64_t next() { return mix64(state_ += 0x9e3779b97f4a7c15ULL); }
  // Uniform in [0, 1) with 24 bits, exactly representable as float.
  float uniform() { return static_cast<float>(next() >> 40) * (1.0f / 16777216.0f); }
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
  int integer(int lo, int hi) { return lo + static_cast<int>(next() % static_cast<uint64_t>(hi - lo + 1)); }  // [lo, hi]
  bool chance(float p) { return uniform() < p; }

 private:
  uint64_t state_;
};

// Hash of a lattice point to [0, 1), for value noise.
inline float lattice_hash(int32_t x, int32_t y, int32_t z, uint32_t seed) {
  uint32_t h = seed ^ 0x27d4eb2dU;
  h ^= static_cast<uint32_t>(x) * 0x8da6b343U;
  h ^= static_cast<uint32_t>(y) * 0xd8163841U;
  h ^= static_cast<uint32_t>(z) * 0xcb1ab31fU;
  h ^= h >> 16;
  h *= 0x7feb352dU;
  h ^= h >> 15;
  h *= 0x846ca68bU;
  h ^= h >> 16;
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

}  // namespace lfg::synth
