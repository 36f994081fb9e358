// Procedural layout of the street: which objects stand where and how they move.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <tuple>

#include "recon/synth/random.h"
#include "recon/synth/street.h"

namespace lfg::synth {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kStreetStart = -60.0f;  // sections are generated from here, in order

// Seed streams: one per category so adding draws to one category never shifts another.
enum Stream : int64_t { kEgo = 1, kBuildings, kTrees, kParked, kTraffic, kWalkers, kFurniture, kSun };

Vec3 rgb(float r, float g, float b) { return {r, g, b}; }

Vec3 pick(Random& rng, std::initializer_list<Vec3> palette) {
  const int i = rng.integer(0, static_cast<int>(palette.size()) - 1);
  return *(palette.begin() + i);
}

Vec3 jitter(Random& rng, Vec3 c, float amount) {
  return (c * (1.0f + rng.uniform(-amount, amount))).cwiseMax(0.0f).cwiseMin(1.0f);
}

Part box(Material m, SemanticClass s, Vec3 center, Vec3 half, Vec3 color) {
  Part p;
  p.shape = Shape::Box;
  p.material = m;
  p.semantic = s;
  p.center = center;
  p.half = half;
  p.color = color;
  return p;
}

Part cylinder(Material m, SemanticClass s, Vec3 center, float radius, float half_length, Vec3 color) {
  Part p = box(m, s, center, {radius, radius, half_length}, color);
  p.shape = Shape::Cylinder;
  return p;
}

Part ellipsoid(Material m, SemanticClass s, Vec3 center, Vec3 radii, Vec3 color) {
  Part p = box(m, s, center, radii, color);
  p.shape = Shape::Ellipsoid;
  return p;
}

// Conservative object-frame bounds: each part's box (cylinders and ellipsoids by their enclosing
// box) rotated by its axes; a swinging part by its reach around the pivot.
void compute_bounds(Object& o) {
  o.bounds_min = Vec3::Constant(1e9f);
  o.bounds_max = Vec3::Constant(-1e9f);
  for (const Part& p : o.parts) {
    Vec3 lo, hi;
    if (p.swing != 0) {
      const float reach = (p.center - p.pivot).norm() + p.half.norm();
      lo = p.pivot - Vec3::Constant(reach);
      hi = p.pivot + Vec3::Constant(reach);
    } else {
      const Vec3 extent = p.axes.cwiseAbs() * p.half;
      lo = p.center - extent;
      hi = p.center + extent;
    }
    o.bounds_min = o.bounds_min.cwiseMin(lo);
    o.bounds_max = o.bounds_max.cwiseMax(hi);
  }
}

Object make_object(const char* kind, SemanticClass semantic, Vec3 start, float heading) {
  Object o;
  o.info.kind = kind;
  o.info.semantic = semantic;
  o.start = start;
  o.heading = heading;
  return o;
}

Object make_building(Random& rng, float x_center, float length, float side) {
  const float depth = rng.uniform(10, 18);
  const int floors = rng.integer(2, 9);
  const float floor_height = rng.uniform(2.9f, 3.4f);
  const float height = floors * floor_height + rng.uniform(0.3f, 1.2f);
  Object o = make_object("building", SemanticClass::Background,
                         {x_center, side * (kBuildingLine + depth / 2), 0}, 0);
  const Vec3 facade = jitter(rng, pick(rng, {rgb(0.62f, 0.56f, 0.47f), rgb(0.55f, 0.27f, 0.20f), rgb(0.72f, 0.72f, 0.70f),
                                             rgb(0.45f, 0.47f, 0.50f), rgb(0.70f, 0.62f, 0.40f), rgb(0.48f, 0.56f, 0.62f)}),
                             0.12f);
  Part body = box(Material::Facade, SemanticClass::Background, {0, 0, height / 2}, {length / 2, depth / 2, height / 2}, facade);
  // Window layout: floor height (cm) in the low bits, column spacing and style above.
  body.pattern = static_cast<uint32_t>(floor_height * 100) | (static_cast<uint32_t>(rng.uniform(2.2f, 3.6f) * 100) << 10) |
                 (static_cast<uint32_t>(rng.integer(0, 3)) << 20);
  o.parts.push_back(body);
  const Vec3 roof = jitter(rng, rgb(0.30f, 0.29f, 0.28f), 0.2f);
  o.parts.push_back(box(Material::Roof, SemanticClass::Background, {0, 0, height + 0.15f},
                        {length / 2 - 0.3f, depth / 2 - 0.3f, 0.15f}, roof));
  if (rng.chance(0.5f)) {  // shop awning over the ground floor, on the street side
    const Vec3 awning = pick(rng, {rgb(0.6f, 0.1f, 0.1f), rgb(0.1f, 0.35f, 0.2f), rgb(0.15f, 0.2f, 0.5f), rgb(0.8f, 0.6f, 0.1f)});
    o.parts.push_back(box(Material::Cloth, SemanticClass::Background, {0, -side * (depth / 2 + 0.6f), 2.8f},
                          {length / 2 - 0.8f, 0.6f, 0.06f}, awning));
  }
  return o;
}

Object make_tree(Random& rng, Vec3 at) {
  Object o = make_object("tree", SemanticClass::Background, at, rng.uniform(0, 2 * kPi));
  const float trunk = rng.uniform(1.8f, 3.2f), r = rng.uniform(1.4f, 2.4f);
  const Vec3 bark = jitter(rng, rgb(0.30f, 0.22f, 0.15f), 0.2f);
  const Vec3 leaves = jitter(rng, pick(rng, {rgb(0.18f, 0.36f, 0.12f), rgb(0.25f, 0.42f, 0.15f), rgb(0.14f, 0.30f, 0.14f)}), 0.15f);
  o.parts.push_back(cylinder(Material::Bark, SemanticClass::Background, {0, 0, trunk / 2 + 0.3f}, rng.uniform(0.13f, 0.22f),
                             trunk / 2 + 0.3f, bark));
  o.parts.push_back(ellipsoid(Material::Foliage, SemanticClass::Background, {0, 0, trunk + r * 0.8f}, {r, r, r * 1.15f}, leaves));
  for (int i = 0; i < 2; ++i) {  // side clumps break the perfect ellipsoid silhouette
    const float a = rng.uniform(0, 2 * kPi), rr = r * rng.uniform(0.5f, 0.7f);
    o.parts.push_back(ellipsoid(Material::Foliage, SemanticClass::Background,
                                {std::cos(a) * r * 0.7f, std::sin(a) * r * 0.7f, trunk + r * rng.uniform(0.5f, 1.3f)},
                                {rr, rr, rr}, jitter(rng, leaves, 0.1f)));
  }
  return o;
}

// A car in its own frame: x forward, origin on the ground under its centre.
Object make_car(Random& rng, Vec3 at, float heading) {
  Object o = make_object("car", SemanticClass::Vehicle, at, heading);
  const int type = rng.integer(0, 2);  // 0 sedan, 1 hatchback, 2 van
  const float length = type == 2 ? rng.uniform(4.6f, 5.2f) : rng.uniform(3.9f, 4.8f);
  const float width = rng.uniform(1.7f, 1.95f), body_top = type == 2 ? 1.1f : 0.95f;
  const float height = type == 2 ? rng.uniform(1.9f, 2.2f) : rng.uniform(1.4f, 1.55f);
  const Vec3 paint = jitter(rng, pick(rng, {rgb(0.8f, 0.8f, 0.82f), rgb(0.05f, 0.05f, 0.06f), rgb(0.5f, 0.05f, 0.05f),
                                            rgb(0.1f, 0.15f, 0.45f), rgb(0.35f, 0.36f, 0.38f), rgb(0.6f, 0.6f, 0.55f),
                                            rgb(0.1f, 0.3f, 0.15f), rgb(0.85f, 0.55f, 0.1f)}),
                            0.1f);
  const auto V = SemanticClass::Vehicle;
  const float wheel_r = 0.32f, clearance = 0.28f;
  o.parts.push_back(box(Material::Paint, V, {0, 0, (clearance + body_top) / 2}, {length / 2, width / 2, (body_top - clearance) / 2}, paint));
  const float cabin_len = type == 2 ? length * 0.42f : type == 1 ? length * 0.34f : length * 0.28f;
  const float cabin_x = type == 2 ? -length * 0.06f : type == 1 ? -length * 0.12f : -length * 0.05f;
  const float cabin_h = (height - body_top) / 2;
  o.parts.push_back(box(Material::Glass, V, {cabin_x, 0, body_top + cabin_h}, {cabin_len, width / 2 - 0.07f, cabin_h - 0.03f},
                        rgb(0.05f, 0.07f, 0.09f)));
  o.parts.push_back(box(Material::Paint, V, {cabin_x, 0, height - 0.03f}, {cabin_len - 0.05f, width / 2 - 0.1f, 0.03f}, paint));
  Mat3 wheel_axes;  // cylinder axis along the car's y
  wheel_axes << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  for (float fx : {-1.0f, 1.0f})
    for (float fy : {-1.0f, 1.0f}) {
      Part w = cylinder(Material::Tyre, V, {fx * (length / 2 - 0.8f), fy * (width / 2 - 0.12f), wheel_r}, wheel_r, 0.11f,
                        rgb(0.04f, 0.04f, 0.04f));
      w.axes = wheel_axes;
      o.parts.push_back(w);
    }
  for (float fy : {-1.0f, 1.0f}) {
    o.parts.push_back(box(Material::HeadLight, V, {length / 2, fy * (width / 2 - 0.28f), body_top - 0.15f}, {0.02f, 0.16f, 0.06f},
                          rgb(0.95f, 0.95f, 0.85f)));
    o.parts.push_back(box(Material::TailLight, V, {-length / 2, fy * (width / 2 - 0.25f), body_top - 0.12f}, {0.02f, 0.15f, 0.07f},
                          rgb(0.7f, 0.05f, 0.03f)));
  }
  return o;
}

// A pedestrian facing +x; when walking, legs and arms swing about the hips and shoulders.
Object make_pedestrian(Random& rng, Vec3 at, float heading, float speed) {
  Object o = make_object("pedestrian", SemanticClass::Person, at, heading);
  o.speed = speed;
  o.gait = speed > 0 ? 2 * kPi * speed / 1.3f : 0;
  o.info.moving = speed > 0;
  const float h = rng.uniform(1.55f, 1.9f), leg = h * 0.47f, torso = h * 0.32f;
  const auto P = SemanticClass::Person;
  const Vec3 skin = pick(rng, {rgb(0.85f, 0.65f, 0.5f), rgb(0.6f, 0.42f, 0.3f), rgb(0.35f, 0.22f, 0.15f), rgb(0.9f, 0.75f, 0.62f)});
  const Vec3 top = jitter(rng, pick(rng, {rgb(0.7f, 0.1f, 0.1f), rgb(0.1f, 0.2f, 0.5f), rgb(0.85f, 0.85f, 0.8f), rgb(0.1f, 0.1f, 0.1f),
                                          rgb(0.2f, 0.45f, 0.2f), rgb(0.8f, 0.6f, 0.1f)}),
                          0.15f);
  const Vec3 trousers = jitter(rng, pick(rng, {rgb(0.1f, 0.12f, 0.25f), rgb(0.15f, 0.15f, 0.15f), rgb(0.4f, 0.35f, 0.25f)}), 0.15f);
  const float swing_legs = speed > 0 ? 0.45f : 0, swing_arms = speed > 0 ? 0.35f : 0;
  for (int side = 0; side < 2; ++side) {
    const float y = side == 0 ? 0.1f : -0.1f, phase = side == 0 ? 0 : kPi;
    Part l = box(Material::Cloth, P, {0, y, leg / 2}, {0.07f, 0.075f, leg / 2}, trousers);
    l.swing = swing_legs;
    l.swing_phase = phase;
    l.pivot = {0, y, leg};
    o.parts.push_back(l);
    const float shoulder = leg + torso - 0.04f, arm = h * 0.33f;
    Part a = box(Material::Cloth, P, {0, y * 2.6f, shoulder - arm / 2}, {0.05f, 0.05f, arm / 2}, top);
    a.swing = swing_arms;
    a.swing_phase = phase + kPi;
    a.pivot = {0, y * 2.6f, shoulder};
    o.parts.push_back(a);
  }
  o.parts.push_back(box(Material::Cloth, P, {0, 0, leg + torso / 2}, {0.11f, 0.19f, torso / 2}, top));
  const float head_r = h * 0.065f;
  o.parts.push_back(ellipsoid(Material::Skin, P, {0, 0, h - head_r * 1.2f}, {head_r, head_r * 0.9f, head_r * 1.2f}, skin));
  o.parts.push_back(ellipsoid(Material::Hair, P, {-0.02f, 0, h - head_r * 0.8f}, {head_r * 1.05f, head_r * 0.95f, head_r * 0.9f},
                              pick(rng, {rgb(0.1f, 0.07f, 0.05f), rgb(0.35f, 0.25f, 0.12f), rgb(0.6f, 0.5f, 0.3f)})));
  return o;
}

// A traffic light at the curb: pole, an arm over the road and a head hanging from it, lamps facing -x.
Object make_traffic_light(Random& rng, Vec3 at, float heading) {
  Object o = make_object("traffic light", SemanticClass::TrafficLight, at, heading);
  const Vec3 metal = rgb(0.25f, 0.26f, 0.27f), housing = rgb(0.05f, 0.05f, 0.05f);
  const auto B = SemanticClass::Background, L = SemanticClass::TrafficLight;
  const float arm = rng.uniform(3.5f, 5.0f);
  o.parts.push_back(cylinder(Material::Metal, B, {0, 0, 2.85f}, 0.09f, 2.85f, metal));
  o.parts.push_back(box(Material::Metal, B, {0, arm / 2, 5.5f}, {0.06f, arm / 2, 0.06f}, metal));
  const uint32_t lit = static_cast<uint32_t>(rng.integer(0, 2));
  for (int head = 0; head < 2; ++head) {  // one over the road, one on the pole at eye height
    const Vec3 c = head == 0 ? Vec3(0, arm - 0.2f, 4.9f) : Vec3(-0.2f, 0, 3.0f);
    o.parts.push_back(box(Material::Housing, L, c, {0.14f, 0.17f, 0.48f}, housing));
    for (uint32_t k = 0; k < 3; ++k) {
      Part lamp = ellipsoid(k == 0 ? Material::LampRed : k == 1 ? Material::LampAmber : Material::LampGreen, L,
                            c + Vec3(-0.13f, 0, 0.3f - 0.3f * k), {0.05f, 0.11f, 0.11f}, rgb(0, 0, 0));
      lamp.pattern = k == lit ? 1 : 0;
      o.parts.push_back(lamp);
    }
  }
  return o;
}

Object make_sign(Random& rng, Vec3 at, float heading) {
  Object o = make_object("traffic sign", SemanticClass::TrafficSign, at, heading);
  o.parts.push_back(cylinder(Material::Metal, SemanticClass::Background, {0, 0, 1.3f}, 0.04f, 1.3f, rgb(0.5f, 0.5f, 0.52f)));
  Part face = box(Material::SignFace, SemanticClass::TrafficSign, {0, 0, 2.35f}, {0.02f, 0.34f, 0.34f}, rgb(0.6f, 0.6f, 0.6f));
  face.pattern = static_cast<uint32_t>(rng.integer(0, 3));  // 0 prohibition ring, 1 blue mandatory, 2 warning, 3 info
  o.parts.push_back(face);
  return o;
}

}  // namespace

float EgoPath::speed(double t) const {
  const double w = 2 * M_PI / speed_period;
  return static_cast<float>(base_speed * (1 + speed_swing * std::sin(w * t + speed_phase)));
}

float EgoPath::x(double t) const {
  const double w = 2 * M_PI / speed_period;
  return static_cast<float>(start_x + base_speed * (t - speed_swing / w * (std::cos(w * t + speed_phase) - std::cos(speed_phase))));
}

namespace {
double lane_progress(const EgoPath& e, double t, double* rate) {
  const double u = std::clamp((t - e.change_start) / e.change_duration, 0.0, 1.0);
  if (rate) *rate = 30 * u * u * (u * u - 2 * u + 1) / e.change_duration;  // derivative of smootherstep
  return u * u * u * (u * (6 * u - 15) + 10);
}
}  // namespace

float EgoPath::y(double t) const {
  return static_cast<float>(lane_from + (lane_to - lane_from) * lane_progress(*this, t, nullptr));
}

float EgoPath::heading(double t) const {
  double rate = 0;
  lane_progress(*this, t, &rate);
  return static_cast<float>(std::atan2((lane_to - lane_from) * rate, speed(t)));
}

Street build_street(uint64_t seed, double duration) {
  Street street;
  street.seed = seed;
  {
    Random rng(derive_seed(seed, kEgo));
    EgoPath& e = street.ego;
    const bool outer_first = rng.chance(0.5f);
    e.lane_from = outer_first ? -1.5f * kLaneWidth : -0.5f * kLaneWidth;
    e.lane_to = outer_first ? -0.5f * kLaneWidth : -1.5f * kLaneWidth;
    e.base_speed = rng.uniform(7.0f, 10.0f);
    e.speed_swing = rng.uniform(0.15f, 0.25f);
    e.speed_period = rng.uniform(5.0f, 8.0f);
    e.speed_phase = rng.uniform(0, 2 * kPi);
    e.change_start = rng.uniform(0.4f, 1.5f);
    e.change_duration = rng.uniform(2.5f, 3.5f);
  }
  {
    Random rng(derive_seed(seed, kSun));
    const float azimuth = rng.uniform(0, 2 * kPi), elevation = rng.uniform(0.55f, 1.05f);
    street.sun = Vec3(std::cos(azimuth) * std::cos(elevation), std::sin(azimuth) * std::cos(elevation), std::sin(elevation));
  }
  const float ego_end = street.ego.x(duration);
  const float view_end = ego_end + kDrawDistance + 30.0f;  // + the longest object
  const float max_traffic_speed = 14.0f;

  // Every object gets a sort key (start X, category, sequence) so instance ids depend only on what
  // lies before a point of the street, not on the clip length.
  std::vector<std::tuple<float, int, int, Object>> made;
  auto add = [&](int category, int sequence, Object o) {
    compute_bounds(o);
    made.emplace_back(o.start.x(), category, sequence, std::move(o));
  };

  for (int s = 0; s < 2; ++s) {  // buildings and trees, lot by lot from the street start
    const float side = s == 0 ? -1.0f : 1.0f;
    float x = kStreetStart;
    for (int lot = 0; x < view_end; ++lot) {
      Random rng(derive_seed(seed, kBuildings, s, lot));
      const float length = rng.uniform(8, 24), gap = rng.chance(0.3f) ? rng.uniform(2, 8) : 0.4f;
      add(0, lot * 2 + s, make_building(rng, x + length / 2, length, side));
      x += length + gap;
    }
    x = kStreetStart + (s == 0 ? 3.0f : 7.0f);
    for (int i = 0; x < view_end; ++i) {
      Random rng(derive_seed(seed, kTrees, s, i));
      if (rng.chance(0.75f)) add(1, i * 2 + s, make_tree(rng, {x, side * (kSidewalkOuter - 0.9f), kCurbHeight}));
      x += rng.uniform(9, 16);
    }
    x = kStreetStart;
    for (int i = 0; x < view_end; ++i) {  // parked cars in the parking strip, nose along the traffic
      Random rng(derive_seed(seed, kParked, s, i));
      if (rng.chance(0.55f))
        add(2, i * 2 + s, make_car(rng, {x, side * (kRoadHalfWidth - 1.0f), 0}, s == 0 ? 0 : kPi));
      x += rng.uniform(6.0f, 7.5f);
    }
    x = kStreetStart + 20.0f;
    for (int i = 0; x < view_end; ++i) {  // traffic signs and traffic lights at the curb
      Random rng(derive_seed(seed, kFurniture, s, i));
      const Vec3 at(x, side * (kRoadHalfWidth + 0.45f), kCurbHeight);
      if (i % 4 == 2) {
        add(3, i * 2 + s, make_traffic_light(rng, at, s == 0 ? 0 : kPi));
        if (s == 0) street.crosswalks.push_back(x - 5.0f);  // zebra stripes before the ego's lights
      } else if (rng.chance(0.7f)) {
        add(4, i * 2 + s, make_sign(rng, at, s == 0 ? 0 : kPi));
      }
      x += rng.uniform(18, 30);
    }
    for (int lane = 0; lane < 3; ++lane) {  // pedestrians: two walking lanes (one each way), one standing
      Random lane_rng(derive_seed(seed, kWalkers, s, 100 + lane));
      const float y = side * (lane == 0 ? 10.2f : lane == 1 ? 11.1f : 12.7f);
      const float dir = lane == 0 ? 0 : kPi, speed = lane == 2 ? 0 : lane_rng.uniform(1.1f, 1.6f);
      x = kStreetStart + lane_rng.uniform(0, 10);
      for (int i = 0; x < view_end + 20; ++i) {
        Random rng(derive_seed(seed, kWalkers, s * 3 + lane, i));
        add(5, (i * 2 + s) * 3 + lane, make_pedestrian(rng, {x, y, kCurbHeight}, dir, speed));
        x += rng.uniform(6, 22) * (lane == 2 ? 2.5f : 1.0f);
      }
    }
  }

  for (int lane = 0; lane < 4; ++lane) {  // moving traffic, one speed per lane so cars never overlap
    Random lane_rng(derive_seed(seed, kTraffic, 100 + lane));
    const bool oncoming = lane >= 2;
    const float y = (oncoming ? 1 : -1) * (lane % 2 == 0 ? 0.5f : 1.5f) * kLaneWidth;
    // Cars in the ego's direction are faster than the ego's top speed and start ahead of it, so the
    // ego never catches one, whatever lane it is in.
    const float speed = oncoming ? lane_rng.uniform(8, 13) : lane_rng.uniform(14.5f, max_traffic_speed + 3);
    float x = oncoming ? kStreetStart + 30 : street.ego.start_x + lane_rng.uniform(14, 30);
    const float end = oncoming ? view_end + speed * static_cast<float>(duration) : view_end;
    for (int i = 0; x < end; ++i) {
      Random rng(derive_seed(seed, kTraffic, lane, i));
      Object car = make_car(rng, {x, y, 0}, oncoming ? kPi : 0);
      car.speed = speed;
      car.info.moving = true;
      add(6, i * 4 + lane, std::move(car));
      x += rng.uniform(18, 55);
    }
  }

  std::sort(made.begin(), made.end(), [](const auto& a, const auto& b) {
    return std::tie(std::get<0>(a), std::get<1>(a), std::get<2>(a)) < std::tie(std::get<0>(b), std::get<1>(b), std::get<2>(b));
  });
  street.objects.reserve(made.size());
  for (auto& m : made) {
    Object& o = std::get<3>(m);
    o.info.instance = static_cast<int32_t>(street.objects.size() + 1);
    street.objects.push_back(std::move(o));
  }
  return street;
}

}  // namespace lfg::synth
