#include "storage/openpose_json.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;
using testing::fixtures_dir;

std::string openpose_fixture_dir() { return fixtures_dir() + "/openpose"; }

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

TEST(OpenPoseJson, ReadsTheFixtureFramesInOrderWithBodyAndHands) {
  const auto files = list_openpose_frames(openpose_fixture_dir());
  ASSERT_EQ(files.size(), 9u);
  EXPECT_EQ(fs::path(files.front()).filename(), "video_000000000000_keypoints.json");
  EXPECT_EQ(fs::path(files.back()).filename(), "video_000000000008_keypoints.json");
  const OpenPoseFrame f = read_openpose_frame(files.front());
  ASSERT_EQ(f.people.size(), 1u);
  const OpenPosePerson& p = f.people[0];
  ASSERT_EQ(p.body.size(), 75u);
  ASSERT_EQ(p.hand_left.size(), 63u);
  ASSERT_EQ(p.hand_right.size(), 63u);
  // The first numbers of pose_keypoints_2d in the fixture file: nose, then neck.
  EXPECT_FLOAT_EQ(p.body[0], 627.385f);
  EXPECT_FLOAT_EQ(p.body[1], 245.392f);
  EXPECT_FLOAT_EQ(p.body[2], 0.816087f);
  EXPECT_FLOAT_EQ(p.body[3], 633.285f);
  EXPECT_FLOAT_EQ(p.body[4], 362.953f);
  // Keypoint 8 (MidHip) is not detected in the fixture: OpenPose writes 0, 0, 0.
  EXPECT_EQ(p.body[8 * 3 + 2], 0.0f);
}

TEST(OpenPoseJson, OrdersFramesByNumberNotByName) {
  TempDir dir;
  for (int n : {10, 2, 1})
    write_file(dir / ("clip_" + std::to_string(n) + "_keypoints.json"), R"({"people": []})");
  write_file(dir / "notes.txt", "not a frame");
  // macOS' AppleDouble twin of a frame (copied onto an exFAT or SMB drive): no frame, not read.
  write_file(dir / "._clip_2_keypoints.json", std::string("\x00\x05\x16\x07\x00\x02\x00\x00Mac OS X", 16));
  const auto files = list_openpose_frames(dir.str());
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(fs::path(files[0]).filename(), "clip_1_keypoints.json");
  EXPECT_EQ(fs::path(files[1]).filename(), "clip_2_keypoints.json");
  EXPECT_EQ(fs::path(files[2]).filename(), "clip_10_keypoints.json");
}

TEST(OpenPoseJson, MissingHandsAreZerosAndEmptyPeopleIsNoPerson) {
  std::string body = "[";
  for (int i = 0; i < 75; ++i) {
    if (i) body += ',';
    body += std::to_string(i + 1);
  }
  body += "]";
  const auto f = parse_openpose_frame(R"({"people":[{"pose_keypoints_2d":)" + body + R"(,"hand_left_keypoints_2d":[]}]})",
                                      "x.json");
  ASSERT_EQ(f.people.size(), 1u);
  EXPECT_EQ(f.people[0].body[74], 75.0f);
  ASSERT_EQ(f.people[0].hand_left.size(), 63u);
  EXPECT_EQ(f.people[0].hand_left[2], 0.0f);
  EXPECT_EQ(f.people[0].hand_right[62], 0.0f);
  EXPECT_TRUE(parse_openpose_frame(R"({"version":1.3,"people":[]})", "y.json").people.empty());
}

TEST(OpenPoseJson, BadInputNamesTheFileAndTheProblem) {
  try {
    parse_openpose_frame("{\"people\": [", "/raw/a/clip_openpose/clip_000000000003_keypoints.json");
    FAIL() << "corrupt JSON accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "/raw/a/clip_openpose/clip_000000000003_keypoints.json");
    EXPECT_NE(e.problem().find("not valid JSON"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_openpose_frame(R"({"frames": []})", "f.json"), InputError);
  std::string coco = "[";
  for (int i = 0; i < 54; ++i) coco += i ? ",1" : "1";
  coco += "]";
  try {
    parse_openpose_frame(R"({"people":[{"pose_keypoints_2d":)" + coco + "}]}", "coco.json");
    FAIL() << "COCO body accepted";
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find("BODY_25"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_openpose_frame(R"({"people":[{"pose_keypoints_2d":["a"]}]})", "s.json"), InputError);
  TempDir empty;
  EXPECT_THROW(list_openpose_frames(empty.str()), InputError);
  EXPECT_THROW(list_openpose_frames((empty / "absent").string()), InputError);
  EXPECT_THROW(read_openpose_frame((empty / "absent_keypoints.json").string()), InputError);
}

// Found by fuzz/openpose_json_fuzz.cpp: a number past double's range ("0.56e428", as a damaged
// write can leave) made nlohmann::json throw out_of_range, not parse_error, so it escaped as a
// plain exception: raw ingest, which turns an unreadable frame (InputError) into a gap, lost the
// whole video instead.
TEST(OpenPoseJson, ANumberPastDoublesRangeIsAnUnreadableFrameNamingTheFile) {
  std::string body = "[";
  for (int i = 0; i < kBody25Keypoints * 3; ++i) body += i == 0 ? "633.313" : i == 14 ? ",0.56e428" : ",0.5";
  body += "]";
  const std::string path = "/raw/a/clip_openpose/clip_000000000007_keypoints.json";
  try {
    parse_openpose_frame(R"({"version":1.3,"people":[{"pose_keypoints_2d":)" + body + "}]}", path);
    FAIL() << "a keypoint of 0.56e428 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(e.problem().find("not valid JSON"), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find("0.56e428"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_openpose_frame(R"({"people":[],"version":-1e999})", "v.json"), InputError);
}

// A keypoint of 1e200 parses as a double but becomes infinity as a float, which would reach the
// PATS file (and fail it there, naming the intermediate file): the frame is unreadable here.
TEST(OpenPoseJson, AKeypointNoPictureHasIsAnUnreadableFrame) {
  for (const char* huge : {"1e200", "-3e38", "12000000.5"}) {
    std::string body = "[";
    for (int i = 0; i < kBody25Keypoints * 3; ++i) body += i == 0 ? "633.313" : i == 4 ? std::string(",") + huge : ",0.5";
    body += "]";
    try {
      parse_openpose_frame(R"({"people":[{"pose_keypoints_2d":)" + body + "}]}", "big.json");
      ADD_FAILURE() << huge << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), "big.json");
      EXPECT_NE(e.problem().find("people[0].pose_keypoints_2d[4] is "), std::string::npos) << e.what();
      EXPECT_NE(e.problem().find("not a pixel coordinate or confidence"), std::string::npos) << e.what();
    }
  }
  std::string body = "[";
  for (int i = 0; i < kBody25Keypoints * 3; ++i) body += i == 0 ? "7679.5" : ",-0.25";  // 8K pixels, normalised coordinates
  body += "]";
  EXPECT_EQ(parse_openpose_frame(R"({"people":[{"pose_keypoints_2d":)" + body + "}]}", "ok.json").people.size(), 1u);
}

}  // namespace
}  // namespace zsm
