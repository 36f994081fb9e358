#pragma once
// Places every prediction window in one world frame. Each window's maps are defined only up to a
// similarity, so window w is fitted to window w-1 (already in the world frame) on the frames both
// contain: the same pixel of the same source frame is one correspondence, weighted by confidence,
// with moving pixels (motion > max_motion), sky, low-confidence and depth-edge pixels left out, and
// a robust Sim(3) fit (RANSAC + Cauchy IRLS). On a shared observed frame the rotation is then taken
// from that frame's two cameras and the translation re-fitted (window_chain.cpp says why); the fit
// keeps the scale, or, by default, the scale comes from the road (below). The world frame is the
// first observed camera of the first window: its pose is the identity in every result (the scale
// stays the model's).
//
// Scale from the road (ChainScale::Ground): the fit's scale passes each window's depth error on to
// every later window. A model whose depth of a window's last frame is 3 % short of its depth of the
// first (the small bundled models on real video) shrinks a 25-window drive to half its length. So each
// window's scale is instead the one that puts the camera of the shared frame at the height above the
// road plane (ground_height.h) that the first window's first camera has, and the window is placed on
// the shared camera, its position as well as its rotation (the points of the shared frame disagree by
// the depth error the road corrects). A window whose road plane cannot be found keeps the fit's scale
// and translation, with a warning.
//
// Overlap rules, in order: observed frames of both windows; failing that, window w-1's predicted
// frames that window w observes (a warning says so: predicted geometry is less exact). A window with
// neither is an error naming it, unless allow_gaps: then it starts a new segment, placed so its first
// camera continues from the previous window's last camera at the previous scale, with a warning.
#include <string>
#include <vector>

#include "recon/fusion/filtered_frames.h"
#include "recon/fusion/filters.h"
#include "recon/fusion/ground_height.h"
#include "recon/fusion/sim3.h"
#include "recon/prediction.h"
#include "recon/scene.h"

namespace lfg::fusion {

enum class ChainScale { Overlap, Ground };
ChainScale parse_chain_scale(const std::string& text);  // "overlap" | "ground"; throws lfg::Error otherwise
std::string to_string(ChainScale scale);

struct ChainOptions {
  ChainScale scale = ChainScale::Ground;
  float max_motion = 0.5f;          // pixels with motion probability above this are left out
  int max_correspondences = 200000; // overlap pixels are subsampled evenly to at most this many
  int min_correspondences = 100;    // fewer usable pixels than this count as no overlap
  bool allow_gaps = false;
  RobustFitOptions fit;
  GroundOptions ground;
};

struct ChainResult {
  std::vector<Sim3> window_to_world;          // per window index
  std::vector<WindowAlignment> alignments;    // per window index, for Scene4D::windows
  std::vector<int> segment;                   // per window: 0, 1, ... increasing at each gap
  int ground_scaled = 0;                      // windows whose scale came from the road plane
  // Per window, the camera's height above the road in world units (its shared frames' median road
  // plane, times its scale); NaN where no plane was found. Metric scale reads them (metric_scale.h).
  std::vector<double> road_heights;
  std::vector<std::string> warnings;
};

// The overlap frames' usable pixels (and the road planes' candidates) are FILTERED's masks, which a
// fusion shares with its later steps. Throws lfg::Error for a window without overlap (unless
// allow_gaps) and for a prediction without frames.
ChainResult chain_windows(const Prediction& prediction, FilteredFrames& filtered, const ChainOptions& options);
// The same with the masks of FILTER made for this call alone (whole-clip trajectories, tests).
ChainResult chain_windows(const Prediction& prediction, const FilterOptions& filter, const ChainOptions& options);

}  // namespace lfg::fusion
