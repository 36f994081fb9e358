#pragma once
// Where fusion's moving pixels come from (`--motion`): the model's motion head (motion > max_motion;
// nothing moves without one), the geometric method (geometric_motion.h: optical flow against the
// static world's, on the semantic source's vehicle and person regions), both (their union: a pixel
// either calls moving is; either alone where the prediction lacks what the other needs), or none
// (everything static).
#include <string>

namespace lfg::fusion {

enum class MotionSource { Model, Geometric, Both, None };
MotionSource parse_motion_source(const std::string& text);  // "model" | "geometric" | "both" | "none"; throws lfg::Error
std::string to_string(MotionSource source);

}  // namespace lfg::fusion
