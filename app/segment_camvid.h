#pragma once
// The street segmenter scored on CamVid's val split (`lfg4d segment --camvid`), by the protocol of the
// teacher README's reference figure: every labelled val frame (320x240) resized whole to `size`
// (640x480 there), its class map back at 320x240 (StreetSegmenter::segment), CamVid's six merged
// classes as recon/metrics/camvid_scores.h counts them, unlabelled pixels skipped. In app/: the
// segmenter (recon/model) and the scorer (recon/metrics) meet nowhere lower in the layers.
#include <filesystem>
#include <nlohmann/json.hpp>

#include "recon/model/street_segmenter.h"

namespace lfg::app {

// {"segmentation": segmentation_json, "frames", "dir", "size": [w, h], "seconds": network time}.
nlohmann::json validate_camvid_segmenter(const StreetSegmenter& segmenter, InputSize size,
                                         const std::filesystem::path& dir);

}  // namespace lfg::app
