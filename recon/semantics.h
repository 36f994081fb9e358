#pragma once
// The 7 semantic classes LFG predicts, in the order of the paper's loss code and supplement.
#include <array>
#include <cstdint>

namespace lfg {

enum class SemanticClass : uint8_t { Road = 0, Vehicle, Person, TrafficLight, TrafficSign, Sky, Background };
inline constexpr int kNumClasses = 7;

inline constexpr std::array<const char*, kNumClasses> kClassNames = {
    "road", "vehicle", "person", "traffic light", "traffic sign", "sky", "background"};

// Only vehicles and people move; a road, a sign, the sky or a building never does. This is what lets
// semantic labels stand in for motion labels where a dataset has none (CamVid).
inline constexpr bool can_move(SemanticClass c) { return c == SemanticClass::Vehicle || c == SemanticClass::Person; }

// Fixed display palette (RGB), Cityscapes-like so figures read like the paper's.
inline constexpr std::array<std::array<uint8_t, 3>, kNumClasses> kClassColors = {{
    {128, 64, 128},   // road
    {0, 0, 142},      // vehicle
    {220, 20, 60},    // person
    {250, 170, 30},   // traffic light
    {220, 220, 0},    // traffic sign
    {70, 130, 180},   // sky
    {107, 142, 35},   // background (buildings, vegetation, everything else)
}};

}  // namespace lfg
