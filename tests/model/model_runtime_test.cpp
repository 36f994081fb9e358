// configure_torch_cpu: LibTorch gets the threads asked for, OpenBLAS's own pool is kept to one thread,
// float matmuls run in the libblas.so.3 LibTorch links, and a large freed block stays in the heap for the
// next op instead of going back to the kernel.
#include <gtest/gtest.h>

#include <link.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "recon/model/runtime_info.h"

namespace lfg {
namespace {

TEST(TorchCpu, SetsIntraOpThreadsAndKeepsOpenBlasToOneThread) {
  configure_torch_cpu(1);
  EXPECT_EQ(torch_runtime_info().intra_op_threads, 1);
  configure_torch_cpu(2);
  EXPECT_EQ(torch_runtime_info().intra_op_threads, 2);
  if (std::getenv("OPENBLAS_NUM_THREADS") != nullptr) GTEST_SKIP() << "OPENBLAS_NUM_THREADS is set: it is left alone";
  if (openblas_threads() == 0) GTEST_SKIP() << "the BLAS loaded is not OpenBLAS (" << loaded_blas() << ")";
  EXPECT_EQ(openblas_threads(), 1);
}

// Full-size pi3 (1024 wide) windows take 36 s with two BLAS threads against 55 s with one; a 64-wide
// network is slower with two (runtime_info.cpp has the figures).
TEST(TorchCpu, AWideNetworkSharesItsMatmulsOverLibTorchsThreads) {
  configure_torch_cpu(2);
  if (std::getenv("OPENBLAS_NUM_THREADS") != nullptr) GTEST_SKIP() << "OPENBLAS_NUM_THREADS is set: it is left alone";
  if (openblas_threads() == 0) GTEST_SKIP() << "the BLAS loaded is not OpenBLAS (" << loaded_blas() << ")";
  fit_blas_threads_to_network(1024);
  EXPECT_EQ(openblas_threads(), 2);
  fit_blas_threads_to_network(64);
  EXPECT_EQ(openblas_threads(), 1);
}

// The resolved path of the loaded library whose file name is `name`, or "".
std::string loaded_library(const std::string& name) {
  struct Search {
    std::string name, found;
  } search{name, ""};
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* data) {
        auto& s = *static_cast<Search*>(data);
        const std::filesystem::path path = info->dlpi_name ? info->dlpi_name : "";
        if (s.found.empty() && path.filename() == s.name) s.found = std::filesystem::canonical(path).string();
        return 0;
      },
      &search);
  return search.found;
}

// LibTorch's float matmuls call sgemm_, which the loader takes from the first library in its search
// order that defines it. Debian's Ceres links ATLAS (libf77blas), which came first and made every
// matmul 2-3x slower than the OpenBLAS behind libblas.so.3 (CMakeLists.txt says how the link avoids it).
TEST(TorchCpu, FloatMatmulsRunInTheLoadedLibblas) {
  const std::string blas = loaded_library("libblas.so.3");
  ASSERT_FALSE(blas.empty()) << "LibTorch links libblas.so.3, yet none is loaded (" << loaded_blas() << ")";
  EXPECT_EQ(sgemm_library(), blas);
}

#ifdef __GLIBC__
#if defined(__SANITIZE_ADDRESS__)
#define LFG_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LFG_UNDER_ASAN 1
#endif
#endif

TEST(TorchCpu, AFreedLargeBlockStaysInTheHeapForReuse) {
#ifdef LFG_UNDER_ASAN
  GTEST_SKIP() << "AddressSanitizer replaces malloc: glibc's mallopt settings do not apply and mallinfo2 reports 0";
#endif
  configure_torch_cpu(1);
  // 64 MB: above glibc's default mmap threshold (at most 32 MB), so by default it would be mapped on
  // malloc and unmapped on free, and be page-faulted again by the next op that needs it.
  const size_t bytes = size_t{64} << 20;
  const size_t free_before = mallinfo2().fordblks;
  void* block = std::malloc(bytes);
  ASSERT_NE(block, nullptr);
  static_cast<volatile char*>(block)[0] = 1;
  std::free(block);
  EXPECT_GE(mallinfo2().fordblks, free_before + bytes);
}
#endif

}  // namespace
}  // namespace lfg
