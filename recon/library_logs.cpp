#include "recon/library_logs.h"

#include <dlfcn.h>
#include <glog/logging.h>
#include <png.h>

#include <atomic>
#include <cstdlib>
#include <opencv2/core/utils/logger.hpp>

namespace lfg {
namespace {

std::atomic<bool> quiet_png{false};

// libpng's default handlers print "libpng error: ..." / "libpng warning: ..." to stderr before OpenCV
// sees the failure (OpenCV installs none of its own). These say nothing; the error one jumps back to
// OpenCV's setjmp as the default does, and the clip reader then names the file.
[[noreturn]] void png_error_quietly(png_structp png, png_const_charp) { png_longjmp(png, 1); }
void png_warning_quietly(png_structp, png_const_charp) {}

}  // namespace

void configure_library_logs(bool verbose) {
  // Both Ceres and LibTorch's c10d log through the one libglog; initialised, it stops announcing that
  // it was not, and logtostderr keeps it from writing files under /tmp.
  if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("lfg4d");
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = verbose ? google::GLOG_WARNING : google::GLOG_FATAL;
  cv::utils::logging::setLogLevel(verbose ? cv::utils::logging::LOG_LEVEL_WARNING : cv::utils::logging::LOG_LEVEL_SILENT);
  // OpenCV reads this when it first opens a video and passes it to av_log_set_level: -8 is AV_LOG_QUIET.
  if (!verbose) setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", /*overwrite=*/0);
  quiet_png = !verbose;
}

}  // namespace lfg

// OpenCV's PNG decoder creates its reader with no error handlers; this library, loaded before libpng,
// gives it the quiet ones above (unless --verbose), and otherwise is libpng's own function.
extern "C" png_structp png_create_read_struct(png_const_charp version, png_voidp error_ptr, png_error_ptr error_fn,
                                              png_error_ptr warn_fn) {
  using Create = png_structp (*)(png_const_charp, png_voidp, png_error_ptr, png_error_ptr);
  static const auto libpng = reinterpret_cast<Create>(dlsym(RTLD_NEXT, "png_create_read_struct"));
  if (lfg::quiet_png) {
    if (!error_fn) error_fn = lfg::png_error_quietly;
    if (!warn_fn) warn_fn = lfg::png_warning_quietly;
  }
  return libpng(version, error_ptr, error_fn, warn_fn);
}
