#include "recon/train/progress.h"

#include <unistd.h>

#include <cstdio>

namespace lfg::train {

ProgressBar::ProgressBar(int total, int first, bool enabled)
    : total_(total), first_(first), enabled_(enabled), tty_(::isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()), last_print_(start_) {}

void ProgressBar::update(int done, const std::string& status) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!tty_ && now - last_print_ < std::chrono::seconds(30) && done < total_) return;
  last_print_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double per_step = done > first_ ? elapsed / (done - first_) : 0;
  const int eta = static_cast<int>(per_step * (total_ - done));
  constexpr int kWidth = 24;
  const int filled = total_ > 0 ? kWidth * done / total_ : kWidth;
  std::string bar(kWidth, ' ');
  for (int i = 0; i < filled; ++i) bar[i] = '=';
  if (filled < kWidth) bar[filled] = '>';
  std::fprintf(stderr, "%s[%s] %d/%d  %s  %.2f s/step  ETA %dm%02ds%s", tty_ ? "\r" : "", bar.c_str(), done, total_,
               status.c_str(), per_step, eta / 60, eta % 60, tty_ ? "\033[K" : "\n");
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (enabled_ && tty_) std::fprintf(stderr, "\n");
}

}  // namespace lfg::train
