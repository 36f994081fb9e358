#include "recon/clip_camera.h"

#include <algorithm>
#include <array>
#include <nlohmann/json.hpp>
#include <vector>

namespace lfg {
namespace {

Intrinsics recorded_intrinsics(const Prediction& p) {
  const auto options = nlohmann::json::parse(p.options.empty() ? "{}" : p.options, nullptr, false);
  Intrinsics k;
  if (!options.is_object() || !options.contains("clip_intrinsics") || !options["clip_intrinsics"].is_object()) return k;
  const auto& j = options["clip_intrinsics"];
  for (const char* key : {"fx", "fy", "cx", "cy"})
    if (!j.contains(key) || !j[key].is_number()) return k;
  return {j["fx"].get<float>(), j["fy"].get<float>(), j["cx"].get<float>(), j["cy"].get<float>()};
}

Intrinsics median_of_the_model(const Prediction& p) {
  std::array<std::vector<float>, 4> values;
  for (const PredictedFrame& f : p.frames)
    if (!f.is_future && f.intrinsics.valid())
      for (int k = 0; k < 4; ++k) values[k].push_back(std::array{f.intrinsics.fx, f.intrinsics.fy, f.intrinsics.cx, f.intrinsics.cy}[k]);
  if (values[0].empty()) return {};
  std::array<float, 4> median;
  for (int k = 0; k < 4; ++k) {
    auto mid = values[k].begin() + static_cast<std::ptrdiff_t>(values[k].size() / 2);
    std::nth_element(values[k].begin(), mid, values[k].end());
    median[k] = *mid;
  }
  return {median[0], median[1], median[2], median[3]};
}

}  // namespace

ClipCamera clip_camera(const Prediction& p) {
  const Intrinsics recorded = recorded_intrinsics(p);
  if (recorded.valid()) return {recorded, true};
  return {median_of_the_model(p), false};
}

}  // namespace lfg
