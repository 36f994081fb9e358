#pragma once
// Runs one long task (inference, loading a scene, an export) on a worker thread so the UI thread never
// waits on it. The task reports progress through a Progress and checks its cancel flag; the UI polls
// fraction(), eta_seconds() and done() each frame and takes the result when it is ready.
#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace lfg::ui {

// Shared between the task (writer) and the UI (reader).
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

template <typename Result>
class BackgroundJob {
 public:
  using Task = std::function<Result(Progress&)>;
  BackgroundJob() = default;
  BackgroundJob(const BackgroundJob&) = delete;
  BackgroundJob& operator=(const BackgroundJob&) = delete;
  ~BackgroundJob() { stop(); }

  // Starts TASK; a job still running is cancelled and joined first.
  void start(Task task, std::string name) {
    stop();
    name_ = std::move(name);
    progress_ = std::make_unique<Progress>();
    result_.reset();
    error_ = nullptr;
    done_ = false;
    running_ = true;
    worker_ = std::thread([this, task = std::move(task)] {
      try {
        Result r = task(*progress_);
        std::lock_guard<std::mutex> lock(mutex_);
        result_ = std::move(r);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        error_ = std::current_exception();
      }
      done_ = true;
    });
  }
  bool running() const { return running_ && !done_; }
  bool done() const { return running_ && done_; }
  const std::string& name() const { return name_; }
  Progress* progress() { return progress_.get(); }
  const Progress* progress() const { return progress_.get(); }
  void cancel() {
    if (progress_) progress_->cancel();
  }
  // When done(): the result (nullopt when the task threw) and the exception; the job is then idle.
  std::optional<Result> take(std::exception_ptr* error = nullptr) {
    if (!done()) return std::nullopt;
    worker_.join();
    running_ = false;
    std::lock_guard<std::mutex> lock(mutex_);
    if (error) *error = error_;
    return std::move(result_);
  }
  // Cancels and waits (only at shutdown or when a new job replaces this one).
  void stop() {
    cancel();
    if (worker_.joinable()) worker_.join();
    running_ = false;
  }

 private:
  std::thread worker_;
  std::string name_;
  std::unique_ptr<Progress> progress_;
  std::atomic<bool> done_{false};
  bool running_ = false;
  std::mutex mutex_;
  std::optional<Result> result_;
  std::exception_ptr error_;
};

}  // namespace lfg::ui
