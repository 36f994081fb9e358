#pragma once
// The one rule for a user-given thread count: 0 (or less) means every core, and a request above the
// machine's core count is capped at it with a logged note, so `--threads 10000` cannot start
// thousands of threads.
namespace lfg {

int usable_threads(int requested);

}  // namespace lfg
