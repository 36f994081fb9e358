#include "recon/train/loss_log.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "recon/atomic_file.h"
#include "recon/error.h"

namespace lfg::train {
namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

}  // namespace

void LossLog::save_csv(const std::filesystem::path& path) const {
  std::ostringstream out;
  out << "step,split,stage,lr,total";
  for (const std::string& n : names_) out << ',' << n;
  out << ",seconds\n";
  out.precision(7);
  for (const LossRow& r : rows_) {
    out << r.step << ',' << r.split << ',' << r.stage << ',' << r.lr << ',' << r.total;
    for (double t : r.terms) out << ',' << t;
    out << ',' << r.seconds << '\n';
  }
  write_file_atomic(path, out.str());
}

void LossLog::load_csv(const std::filesystem::path& path, int before_step) {
  std::ifstream in(path);
  if (!in) throw file_error(path.string(), "cannot open the loss log");
  std::string line;
  std::getline(in, line);
  // Terms by name: a log written before a term existed resumes with that term 0 in its old rows.
  const std::vector<std::string> header = split_csv(line);
  const std::vector<std::string> fixed{"step", "split", "stage", "lr", "total"};
  if (header.size() < fixed.size() + 1 || !std::equal(fixed.begin(), fixed.end(), header.begin()) ||
      header.back() != "seconds")
    throw file_error(path.string(), "header does not match the loss terms");
  std::vector<long> column(names_.size(), -1);
  for (size_t c = fixed.size(); c + 1 < header.size(); ++c) {
    const auto it = std::find(names_.begin(), names_.end(), header[c]);
    if (it == names_.end()) throw file_error(path.string(), "header has the unknown loss term '" + header[c] + "'");
    column[static_cast<size_t>(it - names_.begin())] = static_cast<long>(c);
  }
  const size_t columns = header.size();
  rows_.clear();
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    const auto cells = split_csv(line);
    if (cells.size() != columns) throw file_error(path.string(), "line " + std::to_string(line_number) + " is malformed");
    LossRow r;
    try {
      r.step = std::stoi(cells[0]);
      r.split = cells[1];
      r.stage = cells[2];
      r.lr = std::stod(cells[3]);
      r.total = std::stod(cells[4]);
      for (long c : column) r.terms.push_back(c < 0 ? 0.0 : std::stod(cells[static_cast<size_t>(c)]));
      r.seconds = std::stod(cells.back());
    } catch (const std::exception&) {
      throw file_error(path.string(), "line " + std::to_string(line_number) + " has a bad number");
    }
    if (r.step < before_step) rows_.push_back(std::move(r));
  }
}

void LossLog::save_plot(const std::filesystem::path& path) const {
  const int W = 960, H = 540, left = 70, right = 170, top = 30, bottom = 50;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const std::vector<cv::Scalar> colors = {{40, 40, 40},   {180, 119, 31}, {14, 127, 255}, {44, 160, 44},
                                          {40, 39, 214},  {189, 103, 148}, {75, 86, 140}};  // BGR: total then the terms
  int max_step = 1;
  double lo = 1e30, hi = -1e30;
  auto series_value = [&](const LossRow& r, size_t s) { return s == 0 ? r.total : r.terms[s - 1]; };
  const size_t series = 1 + names_.size();
  for (const LossRow& r : rows_) {
    max_step = std::max(max_step, r.step);
    for (size_t s = 0; s < series; ++s)
      if (series_value(r, s) > 0) {
        lo = std::min(lo, series_value(r, s));
        hi = std::max(hi, series_value(r, s));
      }
  }
  if (lo > hi) lo = 1e-3, hi = 1;
  const double llo = std::floor(std::log10(lo)), lhi = std::ceil(std::log10(hi) + 1e-9);
  auto px = [&](int step) { return left + static_cast<int>((W - left - right) * double(step) / max_step); };
  auto py = [&](double v) {
    const double l = std::log10(std::max(v, std::pow(10.0, llo)));
    return top + static_cast<int>((H - top - bottom) * (lhi - l) / std::max(1.0, lhi - llo));
  };
  cv::rectangle(img, {left, top}, {W - right, H - bottom}, cv::Scalar(0, 0, 0));
  for (double e = llo; e <= lhi; e += 1) {
    const int y = py(std::pow(10.0, e));
    cv::line(img, {left, y}, {W - right, y}, cv::Scalar(220, 220, 220));
    cv::putText(img, "1e" + std::to_string(int(e)), {8, y + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  }
  cv::putText(img, "step " + std::to_string(max_step), {W - right - 90, H - 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0));
  cv::putText(img, "0", {left, H - 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  for (size_t s = 0; s < series; ++s) {
    const cv::Scalar color = colors[s % colors.size()];
    // Training curve smoothed by an exponential moving average; validation rows as dots.
    double ema = -1;
    cv::Point last(-1, -1);
    for (const LossRow& r : rows_) {
      const double v = series_value(r, s);
      if (v <= 0) continue;
      if (r.split == "validation") {
        cv::circle(img, {px(r.step), py(v)}, 4, color, cv::FILLED);
        continue;
      }
      ema = ema < 0 ? v : 0.9 * ema + 0.1 * v;
      const cv::Point p(px(r.step), py(ema));
      if (last.x >= 0) cv::line(img, last, p, color, 2, cv::LINE_AA);
      last = p;
    }
    const std::string label = s == 0 ? "total" : names_[s - 1];
    const int y = top + 20 + 24 * static_cast<int>(s);
    cv::line(img, {W - right + 12, y - 4}, {W - right + 40, y - 4}, color, 2);
    cv::putText(img, label, {W - right + 46, y}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0));
  }
  cv::putText(img, "dots: validation", {W - right + 12, top + 20 + 24 * static_cast<int>(series)},
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(90, 90, 90));
  std::vector<uint8_t> png;
  if (!cv::imencode(".png", img, png)) throw file_error(path.string(), "cannot encode the loss plot");
  write_file_atomic(path, std::string(png.begin(), png.end()));
}

}  // namespace lfg::train
