#include "recon/thread_count.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <thread>

namespace lfg {

int usable_threads(int requested) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (requested <= 0) return cores;
  if (requested <= cores) return requested;
  static std::atomic<bool> noted{false};  // once per process: training asks for every clip
  if (!noted.exchange(true))
    spdlog::info("{} threads requested; this machine has {} cores, using {}", requested, cores, cores);
  return cores;
}

}  // namespace lfg
