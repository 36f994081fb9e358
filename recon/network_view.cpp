#include "recon/network_view.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "recon/error.h"

namespace lfg {

AspectMode parse_aspect_mode(const std::string& text) {
  if (text == "crop") return AspectMode::Crop;
  if (text == "pad") return AspectMode::Pad;
  throw Error("aspect mode '" + text + "': expected crop or pad");
}

const char* aspect_mode_name(AspectMode mode) { return mode == AspectMode::Crop ? "crop" : "pad"; }

std::string patch_size_problem(InputSize size, int patch) {
  if (size.width > 0 && size.height > 0 && size.width % patch == 0 && size.height % patch == 0) return "";
  return "input size " + size.text() + " is not a positive multiple of the patch size " + std::to_string(patch);
}

namespace {

const char* kind_name(NetworkView::Kind kind) {
  switch (kind) {
    case NetworkView::Kind::Crop: return "crop";
    case NetworkView::Kind::Pad: return "pad";
    default: return "whole";
  }
}

}  // namespace

Eigen::Vector2d NetworkView::to_network(const Eigen::Vector2d& p) const {
  return {(p.x() - region.x + 0.5) * scale_x() - 0.5, (p.y() - region.y + 0.5) * scale_y() - 0.5};
}

Eigen::Vector2d NetworkView::to_source(const Eigen::Vector2d& q) const {
  return {(q.x() + 0.5) / scale_x() - 0.5 + region.x, (q.y() + 0.5) / scale_y() - 0.5 + region.y};
}

Intrinsics NetworkView::to_network(const Intrinsics& k) const {
  if (!k.valid()) return k;
  const Eigen::Vector2d c = to_network(Eigen::Vector2d(k.cx, k.cy));
  return {static_cast<float>(k.fx * scale_x()), static_cast<float>(k.fy * scale_y()), static_cast<float>(c.x()),
          static_cast<float>(c.y())};
}

bool NetworkView::is_padding(int x, int y) const {
  const Eigen::Vector2d s = to_source(Eigen::Vector2d(x, y));
  return s.x() < -0.5 || s.y() < -0.5 || s.x() > source_width - 0.5 || s.y() > source_height - 0.5;
}

cv::Mat NetworkView::cut(const cv::Mat& image) const {
  if (image.cols != source_width || image.rows != source_height)
    throw Error("frame is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                ", the network view was made for " + std::to_string(source_width) + "x" + std::to_string(source_height));
  const cv::Rect frame(0, 0, source_width, source_height);
  if (region == frame) return image;
  if ((region & frame) == region) return image(region);
  // padding: the frame on a zero canvas of the region's size (black, or "no label")
  cv::Mat canvas(region.size(), image.type(), cv::Scalar::all(0));
  const cv::Rect inside = region & frame;
  image(inside).copyTo(canvas(inside - region.tl()));
  return canvas;
}

cv::Mat NetworkView::apply(const cv::Mat& rgb) const { return resize_for_network(cut(rgb), {width, height}); }

cv::Mat NetworkView::apply_labels(const cv::Mat& labels) const {
  cv::Mat out;
  cv::resize(cut(labels), out, cv::Size(width, height), 0, 0, cv::INTER_NEAREST);
  return out;
}

nlohmann::json NetworkView::to_json() const {
  return {{"kind", kind_name(kind)},
          {"source", {source_width, source_height}},
          {"region", {region.x, region.y, region.width, region.height}},
          {"size", {width, height}}};
}

NetworkView NetworkView::from_json(const nlohmann::json& j) {
  try {
    NetworkView v;
    const std::string kind = j.at("kind").get<std::string>();
    if (kind == "whole") v.kind = Kind::Whole;
    else if (kind == "crop") v.kind = Kind::Crop;
    else if (kind == "pad") v.kind = Kind::Pad;
    else throw Error("network_view: unknown kind '" + kind + "'");
    v.source_width = j.at("source").at(0).get<int>();
    v.source_height = j.at("source").at(1).get<int>();
    const auto& r = j.at("region");
    v.region = cv::Rect(r.at(0).get<int>(), r.at(1).get<int>(), r.at(2).get<int>(), r.at(3).get<int>());
    v.width = j.at("size").at(0).get<int>();
    v.height = j.at("size").at(1).get<int>();
    if (v.region.width <= 0 || v.region.height <= 0 || v.width <= 0 || v.height <= 0 || v.source_width <= 0 ||
        v.source_height <= 0)
      throw Error("network_view: sizes must be positive");
    return v;
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("network_view: ") + e.what());
  }
}

NetworkView whole_frame_view(int source_width, int source_height, int width, int height) {
  NetworkView v;
  v.kind = NetworkView::Kind::Whole;
  v.source_width = source_width;
  v.source_height = source_height;
  v.width = width;
  v.height = height;
  v.region = cv::Rect(0, 0, source_width, source_height);
  return v;
}

NetworkView fit_network_view(int source_width, int source_height, int width, int height, AspectMode mode) {
  NetworkView v = whole_frame_view(source_width, source_height, width, height);
  // Width and height of the region with the network's aspect, one side equal to the source's.
  const bool source_wider = static_cast<long>(source_width) * height > static_cast<long>(source_height) * width;
  const bool keep_height = source_wider == (mode == AspectMode::Crop);
  const int w = keep_height ? static_cast<int>(std::lround(static_cast<double>(source_height) * width / height)) : source_width;
  const int h = keep_height ? source_height : static_cast<int>(std::lround(static_cast<double>(source_width) * height / width));
  if (w == source_width && h == source_height) return v;  // the network's aspect already, to the pixel
  v.kind = mode == AspectMode::Crop ? NetworkView::Kind::Crop : NetworkView::Kind::Pad;
  // Centred; an odd pixel left over (cut or padded) goes to the right or bottom side.
  v.region = cv::Rect((source_width - w) / 2, (source_height - h) / 2, w, h);
  return v;
}

NetworkView prediction_network_view(const Prediction& p, int source_width, int source_height) {
  const auto options = nlohmann::json::parse(p.options, nullptr, false);
  if (!options.is_object() || !options.contains("network_view"))
    return whole_frame_view(source_width, source_height, p.width, p.height);
  NetworkView v = NetworkView::from_json(options["network_view"]);
  if (v.source_width != source_width || v.source_height != source_height)
    throw Error("the prediction was made from " + std::to_string(v.source_width) + "x" + std::to_string(v.source_height) +
                " frames, this clip's are " + std::to_string(source_width) + "x" + std::to_string(source_height));
  if (v.width != p.width || v.height != p.height)
    throw Error("the prediction's network_view is for " + std::to_string(v.width) + "x" + std::to_string(v.height) +
                " maps, the prediction's are " + std::to_string(p.width) + "x" + std::to_string(p.height));
  return v;
}

cv::Mat resize_for_network(const cv::Mat& rgb, InputSize size) {
  if (rgb.cols == size.width && rgb.rows == size.height) return rgb;
  const bool shrink = size.width <= rgb.cols && size.height <= rgb.rows;
  cv::Mat out;
  cv::resize(rgb, out, cv::Size(size.width, size.height), 0, 0, shrink ? cv::INTER_AREA : cv::INTER_LANCZOS4);
  return out;
}

}  // namespace lfg
