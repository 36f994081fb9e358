// The viewer's input queue: a tap shorter than a frame reaches ImGui as a press in one frame and a
// release in the next, in the order typed; nothing is dropped or reordered.
#include <gtest/gtest.h>

#include "ui/input_queue.h"

namespace lfg::ui {
namespace {

constexpr int kRelease = 0, kPress = 1, kRepeat = 2;
constexpr int kKeyA = 65, kKeyB = 66, kLeftButton = 0;

InputEvent key(int code, int action) { return {InputEvent::Kind::Key, code, 0, action, 0, 0, 0}; }
InputEvent text(int codepoint) { return {InputEvent::Kind::Char, codepoint, 0, 0, 0, 0, 0}; }
InputEvent button(int code, int action) { return {InputEvent::Kind::MouseButton, code, 0, action, 0, 0, 0}; }

std::vector<int> actions(const std::vector<InputEvent>& events) {
  std::vector<int> out;
  for (const auto& e : events) out.push_back(e.kind == InputEvent::Kind::Char ? 100 + e.code : e.code * 10 + e.action);
  return out;
}

TEST(UiInputQueue, ATapBetweenTwoFramesTakesTwoFrames) {
  InputQueue q;
  q.push(key(kKeyA, kPress));
  q.push(text('a'));
  q.push(key(kKeyA, kRelease));
  EXPECT_EQ(actions(q.take_frame()), (std::vector<int>{kKeyA * 10 + kPress, 100 + 'a'}));
  EXPECT_EQ(actions(q.take_frame()), (std::vector<int>{kKeyA * 10 + kRelease}));
  EXPECT_TRUE(q.empty());
  EXPECT_TRUE(q.take_frame().empty());
}

TEST(UiInputQueue, DifferentKeysShareAFrameAndOrderIsKept) {
  InputQueue q;
  // Typing "ab" quickly: A down, B down, A up, B up all between two frames.
  q.push(key(kKeyA, kPress));
  q.push(key(kKeyB, kPress));
  q.push(key(kKeyA, kRelease));
  q.push(key(kKeyB, kRelease));
  EXPECT_EQ(actions(q.take_frame()), (std::vector<int>{kKeyA * 10 + kPress, kKeyB * 10 + kPress}));
  EXPECT_EQ(actions(q.take_frame()), (std::vector<int>{kKeyA * 10 + kRelease, kKeyB * 10 + kRelease}));
}

TEST(UiInputQueue, RepeatsAreNotTransitionsAndClicksAreQueuedLikeKeys) {
  InputQueue q;
  q.push(key(kKeyA, kPress));
  q.push(key(kKeyA, kRepeat));
  q.push(key(kKeyA, kRepeat));
  q.push(button(kLeftButton, kPress));
  q.push(button(kLeftButton, kRelease));  // a click shorter than a frame
  q.push(button(kLeftButton, kPress));    // and a second one: a double click
  q.push(button(kLeftButton, kRelease));
  EXPECT_EQ(q.take_frame().size(), 4u);  // the key with its repeats, the first press
  EXPECT_EQ(actions(q.take_frame()), (std::vector<int>{kLeftButton * 10 + kRelease}));
  EXPECT_EQ(actions(q.take_frame()), (std::vector<int>{kLeftButton * 10 + kPress}));
  EXPECT_EQ(actions(q.take_frame()), (std::vector<int>{kLeftButton * 10 + kRelease}));
  EXPECT_TRUE(q.empty());
}

}  // namespace
}  // namespace lfg::ui
