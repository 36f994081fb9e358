#pragma once
// A one-line progress bar on stderr: "[=====>    ] 120/2000  loss 0.8123  lr 1.0e-03  0.41 s/step
// ETA 12m51s". On a terminal it redraws in place; otherwise it prints a line every 30 seconds.
#include <chrono>
#include <string>

namespace lfg::train {

class ProgressBar {
 public:
  ProgressBar(int total, int first, bool enabled);
  void update(int done, const std::string& status);
  void finish();

 private:
  int total_, first_;
  bool enabled_, tty_;
  std::chrono::steady_clock::time_point start_, last_print_;
};

}  // namespace lfg::train
