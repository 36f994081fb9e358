#pragma once
// The loss curves of a run: one CSV row per training step and per validation, and a PNG plot
// (log scale, one colour per loss term; validation points drawn as dots).
#include <filesystem>
#include <string>
#include <vector>

namespace lfg::train {

struct LossRow {
  int step = 0;
  std::string split;   // "train" or "validation"
  std::string stage;
  double lr = 0;
  double total = 0;
  std::vector<double> terms;  // LossTerms::names() order
  double seconds = 0;         // wall time of the step (train) or of the validation pass
};

class LossLog {
 public:
  explicit LossLog(std::vector<std::string> term_names) : names_(std::move(term_names)) {}
  void add(LossRow row) { rows_.push_back(std::move(row)); }
  const std::vector<LossRow>& rows() const { return rows_; }
  // Reads a CSV written by save_csv, keeping rows of steps before `before_step` (a resumed run
  // rewrites what came after its checkpoint). Terms are read by their column names, so a log written
  // before a term existed reads with that term 0. Throws lfg::Error naming the file when malformed.
  void load_csv(const std::filesystem::path& path, int before_step);
  void save_csv(const std::filesystem::path& path) const;  // atomic
  void save_plot(const std::filesystem::path& path) const; // PNG, atomic

 private:
  std::vector<std::string> names_;
  std::vector<LossRow> rows_;
};

}  // namespace lfg::train
