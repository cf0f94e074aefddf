#include "nodes/raw_interval_writer_node.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "storage/pats_h5.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

RawAssembledInterval assembled(bool ok) {
  RawAssembledInterval a;
  a.outcome.speaker = "signer";
  a.outcome.interval_id = "raw42";
  if (ok) {
    PatsInterval iv;
    iv.pose_data = Array2D<double>(3, 104, 1.5);
    iv.pose_normalize = Array2D<double>(3, 104, 2.5);
    iv.attributes["audio/log_mel_400:absent"] = "the video has no audio stream";
    a.interval = iv;
  } else {
    a.outcome.failures.push_back(OutcomeStatus::failure(OutcomeStatus::Kind::kInvalid, "raw_pose", "bad"));
  }
  return a;
}

TEST(RawIntervalWriterNode, WritesTheIntervalAndRemovesItWhenALaterRunFails) {
  testing::TempDir tmp;
  const RawIntervalWriterNode writer(tmp.str());
  const std::string path = raw_interval_h5_path(tmp.str(), "signer", "raw42");
  EXPECT_EQ(path, (tmp / "processed" / "signer" / "raw42.h5").string());

  const RawVideoOutcome ok = writer(assembled(true));
  ASSERT_TRUE(ok.ok()) << ok.reason();
  EXPECT_EQ(ok.h5_path, path);
  const PatsInterval back = read_pats_interval(path);
  ASSERT_TRUE(back.pose_data.has_value());
  EXPECT_EQ(back.pose_data->rows, 3u);
  EXPECT_DOUBLE_EQ(back.pose_normalize->at(2, 103), 2.5);
  EXPECT_FALSE(back.log_mel_400.has_value());
  EXPECT_EQ(back.attributes.at("audio/log_mel_400:absent"), "the video has no audio stream");

  const RawVideoOutcome failed = writer(assembled(false));
  EXPECT_FALSE(failed.ok());
  EXPECT_EQ(failed.reason(), "raw_pose: bad");
  EXPECT_FALSE(fs::exists(path));
}

}  // namespace
}  // namespace zsm
