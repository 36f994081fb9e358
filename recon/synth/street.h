#pragma once
// Internal model of the synthetic street, in the street frame S: X along the road (direction of the
// ego's travel), Y to the left, Z up, origin on the road's centre line. Objects are rigid sets of
// analytic parts in their own frame (x forward, y left, z up, origin on the ground), placed by a
// ground position and heading that may change linearly with time; walking legs and arms swing.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "recon/synth/world.h"

namespace lfg::synth {

using Vec3 = Eigen::Vector3f;
using Mat3 = Eigen::Matrix3f;

// Street cross-section (metres, |Y|): driving lanes, parking strip, curb, sidewalk, building line.
inline constexpr float kLaneWidth = 3.5f;
inline constexpr float kRoadHalfWidth = 9.0f;     // 2 lanes each way + a 2 m parking strip
inline constexpr float kCurbHeight = 0.15f;
inline constexpr float kSidewalkOuter = 13.0f;    // sidewalk from the curb to here
inline constexpr float kBuildingLine = 13.5f;
// Nothing farther than this camera depth is drawn (those pixels are sky). The world is generated far
// enough ahead for every frame, so what a frame shows never depends on the clip's length.
inline constexpr float kDrawDistance = 500.0f;

enum class Material : uint8_t {
  Asphalt, Sidewalk, Curb, Facade, Roof, Foliage, Bark, Paint, Glass, Tyre, HeadLight, TailLight,
  Skin, Cloth, Hair, Metal, Housing, LampRed, LampAmber, LampGreen, SignFace
};

enum class Shape : uint8_t { Box, Cylinder, Ellipsoid };

struct Part {
  Shape shape = Shape::Box;
  Material material = Material::Metal;
  SemanticClass semantic = SemanticClass::Background;
  Vec3 center{0, 0, 0};         // object frame
  Vec3 half{0.5f, 0.5f, 0.5f};  // box half extents; cylinder (radius, radius, half length); ellipsoid radii
  Mat3 axes = Mat3::Identity(); // part axes in the object frame (columns); a cylinder runs along the 3rd
  Vec3 color{0.5f, 0.5f, 0.5f}; // base albedo, linear RGB
  uint32_t pattern = 0;         // per-part texture variation (window layout, sign type, lit lamp)
  // Walking: rotation about the object's y axis through `pivot` by swing * sin(gait * t + phase).
  float swing = 0, swing_phase = 0;
  Vec3 pivot{0, 0, 0};
};

struct Object {
  SynthObject info;
  std::vector<Part> parts;
  Vec3 bounds_min{0, 0, 0}, bounds_max{0, 0, 0};  // object frame, all swing poses included
  Vec3 start{0, 0, 0};  // ground position at t = 0, street frame
  float heading = 0;    // radians about Z, 0 = +X
  float speed = 0;      // metres per second along the heading (0 for static objects)
  float gait = 0;       // radians per second of the swinging parts (pedestrians)
};

// The ego camera's path: speed changes and one lane change, all closed-form in t.
struct EgoPath {
  float start_x = 0, lane_from = 0, lane_to = 0;  // lane centre Y coordinates
  float base_speed = 9, speed_swing = 0.25f, speed_period = 7, speed_phase = 0;
  float change_start = 1.0f, change_duration = 3.0f;  // lane change (seconds)
  float camera_height = 1.55f, pitch = 0.02f;         // radians down

  float x(double t) const;
  float y(double t) const;
  float speed(double t) const;
  float heading(double t) const;
};

// The light of the street: sky gradient, sun colour and strength, and the ambient sky light. The
// defaults are the one light every clip had before lighting could vary (SynthOptions::vary_light).
struct Lighting {
  Vec3 horizon{0.72f, 0.80f, 0.90f}, zenith{0.22f, 0.42f, 0.78f};  // sky colour at the horizon and overhead
  Vec3 sun_color{1.0f, 0.95f, 0.85f};
  float sun_strength = 0.85f;  // direct light on a surface facing the sun
  Vec3 clouds{0.93f, 0.93f, 0.95f};
};

struct Street {
  uint64_t seed = 0;
  Lighting light;
  EgoPath ego;
  std::vector<Object> objects;  // objects[i].info.instance == i + 1
  Vec3 sun{0.4f, -0.3f, 0.85f}; // unit vector towards the sun
  std::vector<float> crosswalks; // X of the centre of each zebra crossing (4 m wide)
};

// Lays out the street for a clip of `duration` seconds: everything the camera can see from its
// path, deterministic in the seed (sections are generated in a fixed order from the street's start,
// so a shorter clip sees a subset of a longer clip's world).
Street build_street(uint64_t seed, double duration);

}  // namespace lfg::synth
