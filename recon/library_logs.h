#pragma once
// What the libraries lfg4d uses print on their own: glog (Ceres's "Terminating: ..." lines, c10d's
// socket errors, "Logging before InitGoogleLogging"), OpenCV's log, FFmpeg's ("moov atom not found")
// and libpng's ("libpng error: Read Error"). lfg4d reports every failure itself in one line, so these
// are kept off the terminal unless the user asks for detail.
namespace lfg {

// Call once, before any clip is read or solver run. Quiet: glog shows only FATAL (which aborts anyway)
// and writes no log files; OpenCV, FFmpeg and libpng show nothing (an OPENCV_FFMPEG_LOGLEVEL the user
// set is kept). Verbose: their warnings and errors.
void configure_library_logs(bool verbose);

}  // namespace lfg
