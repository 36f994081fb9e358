#pragma once
// How far a long task has got, what it is doing, an estimate of the time left, and a cancel flag the
// task checks between steps. The pipeline's stages report through it (pipeline/pipeline.h); the
// viewer's background jobs show it (ui/background_job.h).
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <string>

namespace lfg::pipeline {

// Shared between a long task (writer: a pipeline run, an export) and whoever shows it (reader: the
// viewer polls it each frame).
class Progress {
 public:
  using Clock = std::chrono::steady_clock;
  Progress() : started_(Clock::now()), measured_since_(started_) {}
  void set(double fraction, const std::string& stage = {});
  double fraction() const { return fraction_.load(); }
  std::string stage() const;
  // Seconds left, extrapolated from the rate since the last measure_from() (else since the start);
  // negative while nothing is done since then.
  double eta_seconds(Clock::time_point now = Clock::now()) const;
  // The work from here on sets the pace: a clip's windows, not the decoding and weight loading before
  // them, whose speed says nothing about the model's (from those the viewer once promised 22 s for a
  // clip that took 30).
  void measure_from(Clock::time_point now = Clock::now());
  double elapsed_seconds(Clock::time_point now = Clock::now()) const;
  void cancel() { cancel_ = true; }
  bool cancelled() const { return cancel_.load(); }
  // The flag itself, for a loop that checks it between its own steps (the model between windows).
  std::atomic<bool>& cancel_flag() { return cancel_; }

 private:
  Clock::time_point started_, measured_since_;
  double measured_from_ = 0;  // fraction at measured_since_ (guarded by mutex_)
  std::atomic<double> fraction_{0};
  std::atomic<bool> cancel_{false};
  mutable std::mutex mutex_;
  std::string stage_;
};

// Thrown by a task that saw its cancel flag (or use any exception: done() then has error() set).
struct Cancelled : std::exception {
  const char* what() const noexcept override { return "cancelled"; }
};

}  // namespace lfg::pipeline
