#include "render/splat_sort.h"

#include <algorithm>
#include <chrono>
#include <limits>

namespace lfg::render {

Eigen::Vector4f depth_row(const Eigen::Matrix4f& world_to_camera) { return world_to_camera.row(2).transpose(); }

void sort_far_to_near(const std::vector<Eigen::Vector3f>& positions, const Eigen::Vector4f& row,
                      std::vector<uint32_t>& order, SortScratch& scratch) {
  sort_far_to_near(positions, {}, row, order, scratch);
}

void sort_far_to_near(const std::vector<Eigen::Vector3f>& static_positions,
                      const std::vector<Eigen::Vector3f>& dynamic_positions, const Eigen::Vector4f& row,
                      std::vector<uint32_t>& order, SortScratch& scratch) {
  const size_t n_static = static_positions.size(), n = n_static + dynamic_positions.size();
  order.resize(n);
  if (n == 0) return;
  scratch.depth.resize(n);
  scratch.key.resize(n);
  scratch.histogram.assign(65536, 0);
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  float* depth = scratch.depth.data();
  auto measure = [&](const std::vector<Eigen::Vector3f>& positions, float* out) {
    for (size_t i = 0; i < positions.size(); ++i) {
      const Eigen::Vector3f& p = positions[i];
      const float d = row.x() * p.x() + row.y() * p.y() + row.z() * p.z() + row.w();
      out[i] = d;
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
  };
  measure(static_positions, depth);
  measure(dynamic_positions, depth + n_static);
  // Far first: the key grows as depth shrinks.
  const float scale = hi > lo ? 65535.0f / (hi - lo) : 0.0f;
  uint32_t* hist = scratch.histogram.data();
  uint16_t* key = scratch.key.data();
  for (size_t i = 0; i < n; ++i) {
    const float q = (hi - depth[i]) * scale;
    const uint16_t k = static_cast<uint16_t>(q >= 0 ? std::min(q, 65535.0f) : 0.0f);  // NaN goes to 0
    key[i] = k;
    ++hist[k];
  }
  uint32_t sum = 0;
  for (uint32_t& h : scratch.histogram) {
    const uint32_t c = h;
    h = sum;
    sum += c;
  }
  uint32_t* out = order.data();
  for (size_t i = 0; i < n; ++i) out[hist[key[i]]++] = static_cast<uint32_t>(i);
}

SplatSorter::SplatSorter() : worker_([this] { run(); }) {}

SplatSorter::~SplatSorter() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  worker_.join();
}

void SplatSorter::set_positions(std::vector<Eigen::Vector3f> positions) {
  std::lock_guard<std::mutex> lock(mutex_);
  static_positions_ = std::make_shared<const std::vector<Eigen::Vector3f>>(std::move(positions));
  dynamic_positions_.reset();
  ++static_version_;
  latest_.reset();
  if (last_requested_) pending_ = last_requested_;
  changed_.notify_all();
}

void SplatSorter::set_dynamic_positions(std::vector<Eigen::Vector3f> positions) {
  std::lock_guard<std::mutex> lock(mutex_);
  dynamic_positions_ = std::make_shared<const std::vector<Eigen::Vector3f>>(std::move(positions));
  if (last_requested_) pending_ = last_requested_;
  changed_.notify_all();
}

void SplatSorter::request(const Eigen::Matrix4f& world_to_camera) {
  const Eigen::Vector4f row = depth_row(world_to_camera);
  std::lock_guard<std::mutex> lock(mutex_);
  // Only the direction matters: shifting every depth by the same offset keeps the order.
  if (last_requested_ && last_requested_->head<3>().normalized().dot(row.head<3>().normalized()) >= kResortCosine)
    return;
  last_requested_ = row;
  pending_ = row;
  changed_.notify_all();
}

std::shared_ptr<const SplatSorter::Result> SplatSorter::latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

std::shared_ptr<const SplatSorter::Result> SplatSorter::wait() const {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return (!pending_ && !busy_) || stop_; });
  return latest_;
}

void SplatSorter::run() {
  SortScratch scratch;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return pending_ || stop_; });
    if (stop_) return;
    const Eigen::Vector4f row = *pending_;
    pending_.reset();
    static const std::vector<Eigen::Vector3f> none;
    const Positions fixed = static_positions_, moving = dynamic_positions_;
    const uint64_t version = static_version_;
    if (!fixed && !moving) continue;
    busy_ = true;
    lock.unlock();
    // Reusing the order nobody holds any more spares 4 MB of fresh pages per 1 M splats each sort.
    auto result = spare_ ? std::move(spare_) : std::make_shared<Result>();
    const auto start = std::chrono::steady_clock::now();
    sort_far_to_near(fixed ? *fixed : none, moving ? *moving : none, row, result->order, scratch);
    result->milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    result->depth_row = row;
    lock.lock();
    busy_ = false;
    if (version == static_version_) {  // drop an order of static positions replaced meanwhile
      result->generation = ++generation_;
      // The sorter made latest_ and nobody else holds it: its memory can be written again.
      if (latest_ && latest_.use_count() == 1) spare_ = std::const_pointer_cast<Result>(latest_);
      latest_ = std::move(result);
    }
    changed_.notify_all();
  }
}

}  // namespace lfg::render
