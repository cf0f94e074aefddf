#include "nodes/raw_interval_assembly_node.h"

#include <gtest/gtest.h>

#include "pose/pats_skeleton.h"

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

TEST(RawIntervalAssemblyNode, HandRootsFromTheWristsAreNotedAndRecorded) {
  RawVideoParts parts = parts_with_pose(6);
  EXPECT_TRUE(RawIntervalAssemblyNode{}(parts).outcome.notes.empty());
  std::get<2>(parts).hand_roots_from_wrists = true;
  std::get<0>(parts).openpose_dir = "/data/signer/clip_openpose";
  const auto a = RawIntervalAssemblyNode{}(parts);
  ASSERT_TRUE(a.outcome.ok()) << a.outcome.reason();
  ASSERT_EQ(a.outcome.notes.size(), 1u);
  EXPECT_EQ(a.outcome.notes[0].find("/data/signer/clip_openpose: no hand keypoints in any frame"), 0u) << a.outcome.notes[0];
  EXPECT_EQ(a.interval->attributes.at("pose:hand_roots"), "the body's wrists (no hand keypoints)");
}

// PATS scales pose/normalize by the right shoulder: without one in any frame the left one is used,
// noted; without either the video fails (its poses would be on no other speaker's scale). A pose
// with no neck in any frame (nobody detected) is left to the PATS checks.
TEST(RawIntervalAssemblyNode, AMissingRightShoulderIsNotedAndNoShoulderFailsTheVideo) {
  RawVideoParts parts = parts_with_pose(6);
  std::get<0>(parts).openpose_dir = "/data/signer/clip_openpose";
  auto& data = std::get<2>(parts).pose->data;
  for (std::size_t t = 0; t < data.rows; ++t) {
    data.at(t, pats_x_column(pats_joint::kRShoulder)) = 0;
    data.at(t, pats_y_column(pats_joint::kRShoulder)) = 0;
  }
  const auto left = RawIntervalAssemblyNode{}(parts);
  ASSERT_TRUE(left.outcome.ok()) << left.outcome.reason();
  ASSERT_EQ(left.outcome.notes.size(), 1u);
  EXPECT_EQ(left.outcome.notes[0].find("/data/signer/clip_openpose: no right shoulder in any frame"), 0u) << left.outcome.notes[0];
  EXPECT_EQ(left.interval->attributes.at("pose:normalize_scale"), "the left shoulder (no right shoulder in any frame)");

  for (std::size_t t = 0; t < data.rows; ++t) {
    data.at(t, pats_x_column(pats_joint::kLShoulder)) = 0;
    data.at(t, pats_y_column(pats_joint::kLShoulder)) = 0;
  }
  const auto none = RawIntervalAssemblyNode{}(parts);
  EXPECT_FALSE(none.outcome.ok());
  EXPECT_NE(none.outcome.reason().find("/data/signer/clip_openpose: no shoulder in any frame"), std::string::npos) << none.outcome.reason();

  data = Array2D<double>(6, 104, 0.0);
  EXPECT_TRUE(RawIntervalAssemblyNode{}(parts).outcome.ok());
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

// Word timings past the video's end belong to another recording, or are in milliseconds: their
// words would get no frame, silently. The video fails, naming the timings file.
TEST(RawIntervalAssemblyNode, WordsAfterTheVideosEndFailTheVideoNamingTheTimings) {
  auto parts = parts_with_pose(15);  // 1 s
  std::get<0>(parts).word_timings_path = "/data/signer/clip.words.csv";
  RawText& text = std::get<3>(parts);
  WordPieces p;
  p.vectors = Array2D<float>(2, 768, 0.25f);
  p.token_ids = {11, 12};
  p.word_index = {0, 1};
  text.pieces = p;
  text.status = {};
  text.words = {{"hi", 0.0, 0.2}, {"there", 1.4, 1.6}};  // within the 0.5 s of tolerance
  EXPECT_TRUE(RawIntervalAssemblyNode{}(parts).outcome.ok());
  EXPECT_TRUE(RawIntervalAssemblyNode{}(parts).outcome.notes.empty());
  // One of three words later: noted, the video ingested.
  text.words = {{"hi", 0.0, 0.2}, {"there", 0.3, 0.6}, {"again", 2.0, 2.2}};
  p.word_index = {0, 1, 2};
  p.vectors = Array2D<float>(3, 768, 0.25f);
  p.token_ids = {11, 12, 13};
  text.pieces = p;
  const auto noted = RawIntervalAssemblyNode{}(parts);
  ASSERT_TRUE(noted.outcome.ok()) << noted.outcome.reason();
  EXPECT_EQ(noted.outcome.notes, std::vector<std::string>{"/data/signer/clip.words.csv: 1 of the 3 words start after the video's end "
                                                          "(1.00 s; the first, word 2, at 2.000 s): those words have no frame, no text"});
  // Most of them (times in milliseconds): the video fails.
  text.words = {{"hi", 0.0, 0.2}, {"there", 400.0, 750.0}, {"again", 900.0, 950.0}};
  const auto a = RawIntervalAssemblyNode{}(parts);
  ASSERT_FALSE(a.outcome.ok());
  EXPECT_FALSE(a.interval.has_value());
  EXPECT_EQ(a.outcome.reason(), "raw_interval_assembly: /data/signer/clip.words.csv: 2 of the 3 words start after the video's end "
                                "(1.00 s; the first, word 1, at 400.000 s): the timings do not fit the video (times in seconds? of this "
                                "video?)");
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
