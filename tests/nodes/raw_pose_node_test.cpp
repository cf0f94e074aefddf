#include "nodes/raw_pose_node.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <utility>

#include <nlohmann/json.hpp>

#include "media/video_frame_times.h"
#include "pose/pats_skeleton.h"
#include "pose/pose_resampling.h"
#include "tests/support/damaged_video.h"
#include "tests/support/raw_speaker_folder.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;
using namespace zsm::testing;

RawVideoJob signer_job(const fs::path& root) {
  RawVideoJob j;
  j.index = 3;
  j.video_path = add_signer_video(root, "signer", "clip").string();
  j.openpose_dir = (root / "signer" / "clip_openpose").string();
  return j;
}

TEST(RawPoseNode, SignerFixtureGivesSixFramesAt15Fps) {
  TempDir tmp;
  const RawPose p = RawPoseNode{}(signer_job(tmp.path()));
  ASSERT_TRUE(p.status.ok()) << p.status.reason();
  EXPECT_EQ(p.index, 3u);
  EXPECT_EQ(p.source_frames, 9u);
  EXPECT_NEAR(p.source_fps, 24.0, 1e-6);
  EXPECT_EQ(p.width, 1280);
  EXPECT_EQ(p.frames_without_speaker, 0u);
  ASSERT_TRUE(p.pose.has_value());
  EXPECT_EQ(p.pose->data.rows, 6u);  // 9 frames at 24 fps span 1/3 s: t/15 for t = 0..5
  EXPECT_EQ(p.pose->data.cols, 104u);
  EXPECT_EQ(p.pose->normalize.rows, 6u);
  EXPECT_EQ(p.pose->confidence.rows, 6u);
  // Frame 0 is the first JSON frame exactly: its neck is BODY_25 keypoint 1 (633.285, 362.953).
  EXPECT_NEAR(p.pose->data.at(0, pats_x_column(0)), 633.285, 1e-3);
  EXPECT_NEAR(p.pose->data.at(0, pats_y_column(0)), 362.953, 1e-3);
  // Nose (BODY_25 0: 627.385, 245.392) relative to the neck.
  EXPECT_NEAR(p.pose->data.at(0, pats_x_column(7)), 627.385 - 633.285, 1e-3);
  EXPECT_NEAR(p.pose->confidence.at(0, pats_x_column(7)), 0.816087, 1e-5);
}

TEST(RawPoseNode, BystanderIsIgnoredAndAMissingFrameIsFilled) {
  TempDir tmp;
  const fs::path dir = tmp / "spk";
  fs::create_directories(dir);
  fs::copy_file(fixtures_dir() + "/video/signer-720p-9f.mp4", dir / "v.mp4");
  write_synthetic_openpose(dir / "v_openpose", "v", 9, /*bystander=*/true);
  // Frame 4: the speaker is not detected, only the bystander.
  write_text_file(dir / "v_openpose" / "v_000000000004_keypoints.json",
                  R"({"people":[{"pose_keypoints_2d":[)" + [] {
                    std::string s;
                    for (int k = 0; k < 25; ++k) s += std::string(k ? "," : "") + "30,30,0.9";
                    return s;
                  }() + "]}]}");
  RawVideoJob j;
  j.video_path = (dir / "v.mp4").string();
  j.openpose_dir = (dir / "v_openpose").string();
  const RawPose p = RawPoseNode{}(j);
  ASSERT_TRUE(p.status.ok()) << p.status.reason();
  EXPECT_EQ(p.frames_without_speaker, 1u);
  EXPECT_EQ(p.frames_filled, 1u);
  ASSERT_TRUE(p.pose.has_value());
  // The speaker's neck is at x = 180 + 0.5 i in source frame i (i / 24 s): at output frame t,
  // time t / 15, x = 180 + 0.5 * 24 t / 15, whether or not the frame around it was filled.
  for (std::size_t t = 0; t < p.pose->data.rows; ++t)
    EXPECT_NEAR(p.pose->data.at(t, pats_x_column(0)), 180.0 + 0.5 * 24.0 * static_cast<double>(t) / 15.0, 1e-6) << t;
  // Output frame 2 (2/15 s = source 3.2) lies between source frames 3 and 4 (filled): confidence 0.
  EXPECT_EQ(p.pose->confidence.at(2, pats_x_column(3)), 0.0);
  EXPECT_GT(p.pose->confidence.at(1, pats_x_column(3)), 0.0);
}

// OpenPose run without --hand writes empty hand lists (or none): the hand roots follow the
// body's wrists (pose/openpose_to_pats.h), and the pose says so.
TEST(RawPoseNode, KeypointsWithoutHandsPutTheHandRootsAtTheWrists) {
  TempDir tmp;
  const fs::path dir = tmp / "spk";
  fs::create_directories(dir);
  fs::copy_file(fixtures_dir() + "/video/signer-720p-9f.mp4", dir / "v.mp4");
  write_synthetic_openpose(dir / "v_openpose", "v", 9, /*bystander=*/false);
  RawVideoJob j;
  j.video_path = (dir / "v.mp4").string();
  j.openpose_dir = (dir / "v_openpose").string();
  const RawPose with_hands = RawPoseNode{}(j);
  ASSERT_TRUE(with_hands.status.ok()) << with_hands.status.reason();
  EXPECT_FALSE(with_hands.hand_roots_from_wrists);
  for (const auto& e : fs::directory_iterator(dir / "v_openpose")) {
    const fs::path f = e.path();
    std::string text;
    {
      std::ifstream in(f);
      text.assign(std::istreambuf_iterator<char>(in), {});
    }
    auto doc = nlohmann::json::parse(text);
    doc["people"][0]["hand_left_keypoints_2d"] = nlohmann::json::array();  // as OpenPose 1.7 without --hand
    doc["people"][0].erase("hand_right_keypoints_2d");                     // as older versions
    std::ofstream(f) << doc.dump();
  }
  const RawPose p = RawPoseNode{}(j);
  ASSERT_TRUE(p.status.ok()) << p.status.reason();
  EXPECT_TRUE(p.hand_roots_from_wrists);
  ASSERT_TRUE(p.pose.has_value());
  using namespace pats_joint;
  for (std::size_t t = 0; t < p.pose->data.rows; ++t) {
    for (const auto& [root, wrist] : {std::pair{kLHandRoot, kLWrist}, std::pair{kRHandRoot, kRWrist}}) {
      EXPECT_DOUBLE_EQ(p.pose->data.at(t, pats_x_column(root)), p.pose->data.at(t, pats_x_column(wrist))) << t;
      EXPECT_DOUBLE_EQ(p.pose->data.at(t, pats_y_column(root)), p.pose->data.at(t, pats_y_column(wrist))) << t;
      EXPECT_GT(std::abs(p.pose->data.at(t, pats_x_column(root))) + std::abs(p.pose->data.at(t, pats_y_column(root))), 1.0) << t;  // not on the neck
    }
  }
}

TEST(RawPoseNode, BadInputBecomesAnErrorNamingTheFile) {
  TempDir tmp;
  {
    RawVideoJob j = signer_job(tmp / "a");
    fs::remove(fs::path(j.openpose_dir) / "clip_000000000008_keypoints.json");
    const RawPose p = RawPoseNode{}(j);
    EXPECT_NE(p.status.reason().find("has 8 *_keypoints.json files"), std::string::npos) << p.status.reason();
    EXPECT_NE(p.status.reason().find("has 9 frames"), std::string::npos) << p.status.reason();
    EXPECT_FALSE(p.pose.has_value());
  }
  {
    RawVideoJob j = signer_job(tmp / "b");
    const std::string bad = (fs::path(j.openpose_dir) / "clip_000000000002_keypoints.json").string();
    write_text_file(bad, "{\"people\": [ {");
    const RawPose p = RawPoseNode{}(j);
    EXPECT_NE(p.status.reason().find(bad), std::string::npos) << p.status.reason();
  }
  {
    RawVideoJob j = signer_job(tmp / "c");
    j.openpose_dir += "_absent";
    const OutcomeStatus status = RawPoseNode{}(j).status;
    EXPECT_EQ(status.kind, OutcomeStatus::Kind::kInvalid);
    EXPECT_NE(status.message.find("does not exist"), std::string::npos) << status.message;
    EXPECT_EQ(status.reason().rfind("raw_pose: ", 0), 0u) << status.reason();  // the node's name first: it is a failure reason
  }
  {
    RawVideoJob j = signer_job(tmp / "d");
    for (int i = 0; i < 9; ++i)
      write_text_file(fs::path(j.openpose_dir) / ("clip_00000000000" + std::to_string(i) + "_keypoints.json"),
                      R"({"version":1.3,"people":[]})");
    EXPECT_NE(RawPoseNode{}(j).status.reason().find("detects no person"), std::string::npos);
  }
  {
    RawVideoJob j = signer_job(tmp / "e");
    write_text_file(j.video_path, "garbage, not a video");
    const RawPose p = RawPoseNode{}(j);
    EXPECT_NE(p.status.reason().find(j.video_path), std::string::npos) << p.status.reason();
  }
}

// A video with damaged packets: OpenPose (which decodes) writes one JSON per frame that decodes,
// fewer than the packets. The poses follow the decoded frames, and the damage is counted; as many
// JSON as packets (a tool that counted packets) still match the packets.
TEST(RawPoseNode, DamagedVideoPacketsAreMatchedAsTheDecoderSkipsThem) {
  TempDir tmp;
  const fs::path dir = tmp / "spk";
  fs::create_directories(dir);
  const auto video = write_damaged_video((dir / "v.mp4").string());
  if (!video) GTEST_SKIP() << "ffmpeg/ffprobe CLI not installed";
  if (video->decoded_frames == video->packets) GTEST_SKIP() << "this FFmpeg decodes every damaged packet";
  RawVideoJob j;
  j.video_path = (dir / "v.mp4").string();
  j.openpose_dir = (dir / "v_openpose").string();
  write_synthetic_openpose(j.openpose_dir, "v", video->decoded_frames, /*bystander=*/false);
  RawPose p = RawPoseNode{}(j);
  ASSERT_TRUE(p.status.ok()) << p.status.reason();
  EXPECT_EQ(p.source_frames, video->decoded_frames);
  EXPECT_EQ(p.undecodable_frames, video->packets - video->decoded_frames);
  fs::remove_all(j.openpose_dir);
  write_synthetic_openpose(j.openpose_dir, "v", video->packets, /*bystander=*/false);
  p = RawPoseNode{}(j);
  ASSERT_TRUE(p.status.ok()) << p.status.reason();
  EXPECT_EQ(p.undecodable_frames, 0u);
  // Neither count: the message gives both.
  fs::remove_all(j.openpose_dir);
  write_synthetic_openpose(j.openpose_dir, "v", 20, /*bystander=*/false);
  p = RawPoseNode{}(j);
  EXPECT_NE(p.status.reason().find("has " + std::to_string(video->packets) + " frames (" + std::to_string(video->decoded_frames) +
                                   " of them decode)"),
            std::string::npos)
      << p.status.reason();
}

// Damage at the start: the first second decodes to nothing. The poses still start at the video's
// first packet, where the audio and the words start: frames with no pose, then the decoded ones.
TEST(RawPoseNode, AVideoWhoseStartDoesNotDecodeKeepsPoseTimeZeroAtItsStart) {
  TempDir tmp;
  const fs::path dir = tmp / "spk";
  fs::create_directories(dir);
  const std::string path = (dir / "v.mp4").string();
  const auto video = write_damaged_video(path, Damage::kStart);
  if (!video) GTEST_SKIP() << "ffmpeg/ffprobe CLI not installed";
  const std::vector<double> packets = video_frame_times(path), decoded = decoded_video_frame_times(path);
  if (decoded.empty() || !(decoded.front() > packets.front() + 0.1)) GTEST_SKIP() << "this FFmpeg decodes the damaged start";
  RawVideoJob j;
  j.video_path = path;
  j.openpose_dir = (dir / "v_openpose").string();
  write_synthetic_openpose(j.openpose_dir, "v", decoded.size(), /*bystander=*/false);
  const RawPose p = RawPoseNode{}(j);
  ASSERT_TRUE(p.status.ok()) << p.status.reason();
  ASSERT_TRUE(p.pose.has_value());
  EXPECT_EQ(p.source_frames, decoded.size());
  EXPECT_EQ(p.frames_without_speaker, 0u);  // the frame standing for the undecoded start is not one of the video's
  EXPECT_EQ(p.pose->data.rows, resampled_frame_count(decoded.back() - packets.front(), 15.0));
  EXPECT_GT(p.pose->data.rows, resampled_frame_count(decoded.back() - decoded.front(), 15.0));
}

// OpenPose runs over hours of video leave damaged files behind (a full disk, a killed job): each is
// a frame with no detection, filled like a gap and named; too many fail the video.
TEST(RawPoseNode, UnreadableJsonFramesAreGapsUpToAShare) {
  TempDir tmp;
  const fs::path dir = tmp / "spk";
  fs::create_directories(dir);
  fs::copy_file(fixtures_dir() + "/video/signer-720p-9f.mp4", dir / "v.mp4");
  write_synthetic_openpose(dir / "v_openpose", "v", 9, /*bystander=*/false);
  const auto frame = [&](int i) { return dir / "v_openpose" / ("v_00000000000" + std::to_string(i) + "_keypoints.json"); };
  write_text_file(frame(3), R"({"people":[{"pose_keypoints_2d":[1,2)");  // truncated
  write_text_file(frame(5), std::string("\x89\x00garbage\xff", 11));       // not text at all
  RawVideoJob j;
  j.video_path = (dir / "v.mp4").string();
  j.openpose_dir = (dir / "v_openpose").string();
  RawPoseOptions o;
  o.max_unreadable_share = 0.25;
  RawPose p = RawPoseNode{o}(j);
  ASSERT_TRUE(p.status.ok()) << p.status.reason();
  ASSERT_EQ(p.unreadable_frames.size(), 2u);
  EXPECT_NE(p.unreadable_frames[0].find(frame(3).string()), std::string::npos) << p.unreadable_frames[0];
  EXPECT_NE(p.unreadable_frames[1].find(frame(5).string()), std::string::npos) << p.unreadable_frames[1];
  EXPECT_EQ(p.frames_without_speaker, 2u);
  EXPECT_EQ(p.frames_filled, 2u);
  ASSERT_TRUE(p.pose.has_value());
  // The neck is at x = 180 + 0.5 i in source frame i: interpolated through the damaged frames.
  for (std::size_t t = 0; t < p.pose->data.rows; ++t)
    EXPECT_NEAR(p.pose->data.at(t, pats_x_column(0)), 180.0 + 0.5 * 24.0 * static_cast<double>(t) / 15.0, 1e-6) << t;

  // A keypoint list of the wrong length: a third unreadable frame, 3 of 9 > 25 %: the video fails.
  std::string short_body = R"({"people":[{"pose_keypoints_2d":[1,2,0.5]}]})";
  write_text_file(frame(7), short_body);
  p = RawPoseNode{o}(j);
  EXPECT_NE(p.status.reason().find("3 of its 9 *_keypoints.json files cannot be read"), std::string::npos) << p.status.reason();
  EXPECT_NE(p.status.reason().find("--max-unreadable-frames"), std::string::npos) << p.status.reason();
  EXPECT_FALSE(p.pose.has_value());
}

// OpenPose writes one file per decoded frame: a number missing from the sequence is a lost file.
// The frame is a gap, and the files after it keep their frames (matched by position, they would
// each take the next frame's time, and the count would not match the video's).
TEST(RawPoseNode, AFrameNumberWithoutAFileIsAGapAndTheLaterFramesKeepTheirTimes) {
  TempDir tmp;
  const fs::path dir = tmp / "spk";
  fs::create_directories(dir);
  fs::copy_file(fixtures_dir() + "/video/signer-720p-9f.mp4", dir / "v.mp4");
  write_synthetic_openpose(dir / "v_openpose", "v", 9, /*bystander=*/false);
  fs::remove(dir / "v_openpose" / "v_000000000004_keypoints.json");
  RawVideoJob j;
  j.video_path = (dir / "v.mp4").string();
  j.openpose_dir = (dir / "v_openpose").string();
  RawPoseOptions o;
  o.max_unreadable_share = 0.25;
  const RawPose p = RawPoseNode{o}(j);
  ASSERT_TRUE(p.status.ok()) << p.status.reason();
  EXPECT_EQ(p.source_frames, 9u);
  ASSERT_EQ(p.unreadable_frames.size(), 1u);
  EXPECT_EQ(p.unreadable_frames[0], j.openpose_dir + ": the *_keypoints.json numbering skips a frame after "
                                                     "v_000000000003_keypoints.json: read as no detection");
  EXPECT_EQ(p.frames_filled, 1u);
  // The neck is at x = 180 + 0.5 i in source frame i, at 24 fps: frames after the lost one too.
  for (std::size_t t = 0; t < p.pose->data.rows; ++t)
    EXPECT_NEAR(p.pose->data.at(t, pats_x_column(0)), 180.0 + 0.5 * 24.0 * static_cast<double>(t) / 15.0, 1e-6) << t;

  // Numbers far apart (most frames without a file), or two files of one number: refused.
  fs::rename(dir / "v_openpose" / "v_000000000008_keypoints.json", dir / "v_openpose" / "v_000000009999_keypoints.json");
  EXPECT_NE(RawPoseNode{o}(j).status.reason().find("numbers its 8 *_keypoints.json files from 0 to 9999"), std::string::npos)
      << RawPoseNode{o}(j).status.reason();
  fs::rename(dir / "v_openpose" / "v_000000009999_keypoints.json", dir / "v_openpose" / "v_8_keypoints.json");
  fs::copy_file(dir / "v_openpose" / "v_8_keypoints.json", dir / "v_openpose" / "v_00008_keypoints.json");
  EXPECT_NE(RawPoseNode{o}(j).status.reason().find("has the frame number of"), std::string::npos) << RawPoseNode{o}(j).status.reason();
}

}  // namespace
}  // namespace zsm
