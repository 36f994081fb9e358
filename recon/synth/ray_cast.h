#pragma once
// Casting rays into the posed street: the objects placed at one time, the ground, nearest hits.
// Internal to the synthetic world (world.cpp renders with it, shadows.cpp casts shadow rays).
#include <vector>

#include "recon/synth/street.h"

namespace lfg::synth {

struct PosedObject {
  const Object* object = nullptr;
  Mat3 rotation;  // object frame to street frame
  Vec3 position;
  std::vector<Part> parts;  // swinging parts moved to their pose at this time
};

// Every object of the street at time t (seconds).
std::vector<PosedObject> pose_objects(const Street& street, double t);

struct Ray {
  Vec3 origin, direction;  // street frame; t scales direction (for camera rays t is the depth)
};

struct Nearest {
  float t;          // the nearest hit so far (initially the far limit)
  int object = -1;  // index into the posed objects; -1 for the ground or nothing
  int part = -1;
  bool ground = false;
  Material ground_material = Material::Asphalt;
  Vec3 local{0, 0, 0}, local_normal{0, 0, 1}, normal{0, 0, 1};  // part frame, part frame, street frame
  bool hit() const { return ground || object >= 0; }
};

// The ground: road at Z = 0 between the curbs, sidewalk (and everything beyond) at the curb height,
// the curb faces between them.
void trace_ground(const Ray& r, float t_min, Nearest& best);
// Updates `best` when the ray hits one of the object's parts nearer than best.t.
void trace_object(const PosedObject& posed, int index, const Ray& r, float t_min, Nearest& best);

}  // namespace lfg::synth
