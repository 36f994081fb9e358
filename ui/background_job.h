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

#include "pipeline/progress.h"

namespace lfg::ui {

// The task's progress and cancel flag, and the exception a cancelled task throws, are the pipeline's
// (pipeline/progress.h): the same ones its stages report through.
using pipeline::Cancelled;
using pipeline::Progress;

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
