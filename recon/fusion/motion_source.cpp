#include "recon/fusion/motion_source.h"

#include "recon/error.h"

namespace lfg::fusion {

MotionSource parse_motion_source(const std::string& text) {
  if (text == "model") return MotionSource::Model;
  if (text == "geometric") return MotionSource::Geometric;
  if (text == "both") return MotionSource::Both;
  if (text == "none") return MotionSource::None;
  throw Error("unknown motion source '" + text + "' (expected model, geometric, both or none)");
}

std::string to_string(MotionSource source) {
  switch (source) {
    case MotionSource::Model: return "model";
    case MotionSource::Geometric: return "geometric";
    case MotionSource::Both: return "both";
    case MotionSource::None: return "none";
  }
  return "none";
}

}  // namespace lfg::fusion
