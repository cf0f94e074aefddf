#include "nodes/raw_interval_assembly_node.h"

#include <gtest/gtest.h>

namespace zsm {
namespace {

RawVideoParts parts_with_pose(std::size_t frames) {
  RawVideoJob job;
  job.index = 5;
  job.speaker = "signer";
  job.video_fn = "signer/clip.mp4";
  job.interval_id = "raw0123";
  job.split = "dev";
  RawAudio audio;
  audio.index = 5;
  audio.status = OutcomeStatus::absent_because(RawAudioNode::kName, "the video has no audio stream");
  RawPose pose;
  pose.index = 5;
  pose.source_frames = 9;
  pose.frames_filled = 2;
  pose.pose = PatsPoseArrays{Array2D<double>(frames, 104, 1.0), Array2D<double>(frames, 104, 2.0),
                             Array2D<double>(frames, 104, 0.5)};
  RawText text;
  text.index = 5;
  text.status = OutcomeStatus::absent_because(RawTextNode::kName, "no word timings");
  return {job, audio, pose, text};
}

TEST(RawIntervalAssemblyNode, PoseOnlyIntervalRecordsWhatIsAbsent) {
  const auto a = RawIntervalAssemblyNode{}(parts_with_pose(6));
  ASSERT_TRUE(a.outcome.ok()) << a.outcome.reason();
  ASSERT_TRUE(a.interval.has_value());
  EXPECT_EQ(a.outcome.frames, 6u);
  EXPECT_EQ(a.outcome.split, "dev");
  EXPECT_EQ(a.outcome.frames_filled, 2u);
  EXPECT_EQ(a.interval->pose_data->rows, 6u);
  EXPECT_FALSE(a.interval->log_mel_400.has_value());
  EXPECT_FALSE(a.interval->text_bert.has_value());
  EXPECT_EQ(a.interval->attributes.at("audio/log_mel_400:absent"), "the video has no audio stream");
  EXPECT_EQ(a.interval->attributes.at("text/bert:absent"), "no word timings");
  EXPECT_EQ(a.interval->attributes.at("pose:frames_filled"), "2");
  EXPECT_EQ(a.outcome.absent.size(), 4u);  // log_mel_400, log_mel_512, text/bert, text/tokens
}

TEST(RawIntervalAssemblyNode, AlignsTextToThePoseFrames) {
  auto parts = parts_with_pose(10);
  RawText& text = std::get<3>(parts);
  text.words = {{"hi", 0.0, 0.2}, {"there", 0.2, 0.6}};  // frames [0, 3) and [3, 9)
  WordPieces p;
  p.vectors = Array2D<float>(3, 768, 0.25f);
  p.token_ids = {11, 12, 13};
  p.word_index = {0, 1, 1};
  text.pieces = p;
  text.status = {};
  const auto a = RawIntervalAssemblyNode{}(parts);
  ASSERT_TRUE(a.outcome.ok()) << a.outcome.reason();
  EXPECT_EQ(*a.interval->text_tokens, (std::vector<std::int64_t>{11, 11, 11, 12, 12, 12, 13, 13, 13, 0}));
  EXPECT_EQ(a.interval->text_bert->rows, 10u);
}

TEST(RawIntervalAssemblyNode, AnyStageErrorFailsTheVideoWithAllReasons) {
  auto parts = parts_with_pose(6);
  using Kind = OutcomeStatus::Kind;
  std::get<2>(parts).status = OutcomeStatus::failure(Kind::kInvalid, RawPoseNode::kName, "/x/clip_openpose: does not exist");
  std::get<3>(parts).status = OutcomeStatus::failure(Kind::kInvalid, RawTextNode::kName, "/x/clip.words.csv: line 3: bad");
  const auto a = RawIntervalAssemblyNode{}(parts);
  EXPECT_FALSE(a.outcome.ok());
  EXPECT_FALSE(a.interval.has_value());
  ASSERT_EQ(a.outcome.failures.size(), 2u);
  EXPECT_EQ(a.outcome.failures[0].node, RawPoseNode::kName);
  EXPECT_EQ(a.outcome.reason(), "raw_pose: /x/clip_openpose: does not exist; raw_text: /x/clip.words.csv: line 3: bad");
}

}  // namespace
}  // namespace zsm
