// The loss log reads its terms by column name: a run resumed from a log written before a loss term
// existed keeps its rows (the new term 0), and a log naming a term the trainer does not know is refused.
#include <gtest/gtest.h>

#include <fstream>

#include "recon/error.h"
#include "recon/train/loss_log.h"
#include "tests/common/test_support.h"

namespace lfg::train {
namespace {

std::filesystem::path write_csv(const std::string& name, const std::string& text) {
  const std::filesystem::path path = lfg::test::scratch_dir("loss-log") / name;
  std::ofstream(path) << text;
  return path;
}

TEST(LossLog, AnOlderLogWithoutATermResumesWithThatTermZero) {
  const auto path = write_csv("older.csv",
                              "step,split,stage,lr,total,points,rays,seconds\n"
                              "1,train,all,0.001,3.5,2.5,1,4.2\n"
                              "2,train,all,0.001,3.0,2.0,1,4.1\n");
  LossLog log({"points", "road", "rays"});
  log.load_csv(path, 2);  // the checkpoint is at step 1: step 2 is run again
  ASSERT_EQ(log.rows().size(), 1u);
  EXPECT_EQ(log.rows()[0].terms, (std::vector<double>{2.5, 0.0, 1.0}));
  EXPECT_DOUBLE_EQ(log.rows()[0].seconds, 4.2);
  // Written again, it has every term's column.
  log.save_csv(path);
  LossLog again({"points", "road", "rays"});
  again.load_csv(path, 10);
  EXPECT_EQ(again.rows()[0].terms, (std::vector<double>{2.5, 0.0, 1.0}));
}

TEST(LossLog, ALogWithAnUnknownTermOrNoSecondsIsRefused) {
  LossLog log({"points"});
  EXPECT_THROW(log.load_csv(write_csv("unknown.csv", "step,split,stage,lr,total,points,wobble,seconds\n"), 10), Error);
  EXPECT_THROW(log.load_csv(write_csv("short.csv", "step,split,stage,lr,total,points\n"), 10), Error);
}

}  // namespace
}  // namespace lfg::train
