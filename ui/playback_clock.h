#pragma once
// Playback clock of the timeline: advances a time cursor by wall-clock time scaled by a speed,
// looping or stopping at the end. Plain C++ so tests drive it without a window.
namespace lfg::ui {

class PlaybackClock {
 public:
  PlaybackClock(double start = 0, double end = 0) : start_(start), end_(end), time_(start) {}
  // New bounds (a newly loaded scene); the cursor is clamped into them.
  void set_range(double start, double end);
  double start() const { return start_; }
  double end() const { return end_; }
  void play() { playing_ = true; }
  void pause() { playing_ = false; }
  void toggle() { playing_ = !playing_; }
  bool playing() const { return playing_; }
  void set_speed(double s) { speed_ = s; }
  double speed() const { return speed_; }
  void set_loop(bool loop) { loop_ = loop; }
  bool loop() const { return loop_; }
  void seek(double t);
  double time() const { return time_; }
  // Advances by dt seconds of wall-clock time when playing.
  void tick(double dt);

 private:
  double start_, end_, time_;
  double speed_ = 1;
  bool playing_ = false, loop_ = true;
};

}  // namespace lfg::ui
