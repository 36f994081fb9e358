// A figure of frames with no pixels (issue 17): `figure` on 0x0 maps divided by zero (SIGFPE).
#include <gtest/gtest.h>

#include "recon/error.h"
#include "render/figure_grid.h"

namespace lfg::render {
namespace {

TEST(FigureHostile, FramesWithoutPixelsAreAnErrorNotADivisionByZero) {
  Prediction p;  // width = height = 0, one frame of window 0
  p.frames.resize(1);
  p.observed = 1;
  EXPECT_THROW(make_figure(p, nullptr, nullptr, {}), Error);
  Prediction ok = p;
  ok.width = 2;
  ok.height = 1;
  ok.frames[0].local_points.assign(6, 1.0f);
  ok.frames[0].confidence.assign(2, 1.0f);
  ok.frames[0].image.assign(6, 128);
  EXPECT_THROW(make_figure(ok, nullptr, &p, {}), Error);  // the reference without pixels
}

}  // namespace
}  // namespace lfg::render
