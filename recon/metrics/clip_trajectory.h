#pragma once
// The trajectory whole-clip scoring looks at: the world camera pose of each observed source frame,
// once per frame_index (from the first window that observes it, as fusion keeps it), in time order.
#include <vector>

#include "recon/fusion/filters.h"
#include "recon/fusion/window_chain.h"
#include "recon/metrics/trajectory_io.h"
#include "recon/prediction.h"
#include "recon/scene.h"

namespace lfg::metrics {

// The observed cameras of a fused scene (scene folder, `lfg4d fuse` / `run`).
std::vector<TrajectoryFrame> scene_trajectory(const Scene4D& scene);

// A prediction's windows chained into one world frame (fusion's chain_windows with these options), its
// observed frames' cameras moved there. Throws lfg::Error where chaining fails.
std::vector<TrajectoryFrame> chained_trajectory(const Prediction& prediction, const fusion::FilterOptions& filter,
                                                const fusion::ChainOptions& chain);

}  // namespace lfg::metrics
