#include "render/pose_track.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "storage/pats_h5.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

using zsm::testing::TempDir;

// Two frames: the neck at (500, 300) then (510, 300); the right shoulder 60 px right of it; the
// right elbow unknown (relative (0, 0)) in frame 0 and 100 px below the shoulder in frame 1.
Array2D<double> two_frames() {
  Array2D<double> rel(2, kPatsPoseColumns, 0.0);
  for (std::size_t t = 0; t < 2; ++t) {
    rel.at(t, pats_x_column(0)) = 500.0 + 10.0 * static_cast<double>(t);
    rel.at(t, pats_y_column(0)) = 300.0;
    rel.at(t, pats_x_column(pats_joint::kRShoulder)) = 60.0;
  }
  rel.at(1, pats_x_column(pats_joint::kRElbow)) = 60.0;
  rel.at(1, pats_y_column(pats_joint::kRElbow)) = 100.0;
  return rel;
}

TEST(PoseTrack, AbsolutePositionsAreNeckPlusRelativeAndUnknownJointsAreMissing) {
  const Array2D<double> abs = absolute_pats_pose(two_frames());
  EXPECT_EQ(abs.at(0, pats_x_column(0)), 500.0);
  EXPECT_EQ(abs.at(0, pats_x_column(pats_joint::kRShoulder)), 560.0);
  EXPECT_EQ(abs.at(0, pats_y_column(pats_joint::kRShoulder)), 300.0);
  EXPECT_TRUE(std::isnan(abs.at(0, pats_x_column(pats_joint::kRElbow))));
  EXPECT_EQ(abs.at(1, pats_x_column(pats_joint::kRElbow)), 570.0);
  EXPECT_EQ(abs.at(1, pats_y_column(pats_joint::kRElbow)), 400.0);
}

TEST(PoseTrack, FrameWithoutANeckHasNoJoint) {
  Array2D<double> rel = two_frames();
  rel.at(0, pats_x_column(0)) = 0;
  rel.at(0, pats_y_column(0)) = 0;
  const Array2D<double> abs = absolute_pats_pose(rel);
  for (int j = 0; j < kPatsSkeletonJoints; ++j) EXPECT_TRUE(std::isnan(abs.at(0, pats_x_column(j)))) << j;
  EXPECT_EQ(abs.at(1, pats_x_column(0)), 510.0);
}

TEST(PoseTrack, ReadsTheAttributesSynthesizeWrites) {
  TempDir tmp;
  PatsInterval iv;
  iv.pose_data = two_frames();
  iv.attributes["generator"] = "zsm-pipeline synthesize";
  iv.attributes["source_speaker"] = "oliver";
  iv.attributes["style_spec"] = "seth";
  iv.attributes["checkpoint"] = "feedbeef";
  iv.attributes["source_interval"] = "iv1";
  const std::string path = (tmp / "transfer.h5").string();
  write_pats_interval(path, iv);
  const PoseTrack t = load_pose_track(path);
  EXPECT_EQ(t.frames(), 2u);
  EXPECT_DOUBLE_EQ(t.seconds(), 2.0 / 15.0);
  EXPECT_EQ(t.pose_key, "pose/data");
  EXPECT_EQ(t.speaker, "oliver");
  EXPECT_EQ(t.style_spec, "seth");
  EXPECT_EQ(t.checkpoint_hash, "feedbeef");
  EXPECT_EQ(t.source_interval, "iv1");
  EXPECT_EQ(t.label, "oliver in seth");  // told apart from oliver's own track
  EXPECT_TRUE(t.present[pats_joint::kRElbow]);
  EXPECT_FALSE(t.present[pats_joint::kLElbow]);
  EXPECT_EQ(load_pose_track(path, "mine").label, "mine");
}

TEST(PoseTrack, SpeakerFromTheProcessedFolderWhenTheFileHasNone) {
  TempDir tmp;
  PatsInterval iv;
  iv.pose_data = two_frames();
  std::filesystem::create_directories(tmp / "processed" / "seth");
  const std::string path = (tmp / "processed" / "seth" / "42.h5").string();
  write_pats_interval(path, iv);
  const PoseTrack t = load_pose_track(path);
  EXPECT_EQ(t.speaker, "seth");
  EXPECT_EQ(t.label, "seth");
}

TEST(PoseTrack, UnreadableFilesAreInputErrorsNamingTheFile) {
  TempDir tmp;
  const std::string missing = (tmp / "missing.h5").string();
  try {
    load_pose_track(missing);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), missing);
  }
  const std::string text = (tmp / "text.h5").string();
  std::ofstream(text) << "not hdf5";
  EXPECT_THROW(load_pose_track(text), InputError);
  PatsInterval no_pose;
  no_pose.silence = std::vector<std::int64_t>{0, 1};
  const std::string audio_only = (tmp / "audio_only.h5").string();
  write_pats_interval(audio_only, no_pose);
  try {
    load_pose_track(audio_only);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), audio_only);
    EXPECT_NE(e.problem().find("neither pose/data nor pose/normalize"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace zsm
