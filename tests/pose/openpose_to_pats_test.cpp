#include "pose/openpose_to_pats.h"

#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "pose/pats_skeleton.h"
#include "storage/openpose_json.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

// The mapping as docs/pats-format.md states it, written out by hand: {array, keypoint} for each
// PATS joint. 0 = pose_keypoints_2d, 1 = hand_left_keypoints_2d, 2 = hand_right_keypoints_2d.
std::pair<int, int> documented_source(int j) {
  static const int kBody[10] = {1, 2, 3, 4, 5, 6, 7, 0, 15, 16};
  if (j < 10) return {0, kBody[j]};
  if (j <= 30) return {1, j - 10};
  return {2, j - 31};
}

TEST(OpenPoseToPats, FixtureFrameMapsEachJointToTheDocumentedKeypoint) {
  const std::string path = testing::fixtures_dir() + "/openpose/video_000000000004_keypoints.json";
  std::ifstream in(path);
  const auto doc = nlohmann::json::parse(in);
  const auto& person = doc["people"][0];
  const char* keys[3] = {"pose_keypoints_2d", "hand_left_keypoints_2d", "hand_right_keypoints_2d"};

  const OpenPoseFrame frame = read_openpose_frame(path);
  PoseSequence seq = make_pose_sequence(1);
  map_openpose_person(frame.people.at(0), seq, 0);
  int detected = 0;
  for (int j = 0; j < kPatsSkeletonJoints; ++j) {
    const auto [part, k] = documented_source(j);
    const auto& arr = person[keys[part]];
    const double x = arr[3 * k].get<double>(), y = arr[3 * k + 1].get<double>(), c = arr[3 * k + 2].get<double>();
    EXPECT_NEAR(seq.xy.at(0, pats_x_column(j)), x, 1e-3) << "joint " << j;
    EXPECT_NEAR(seq.xy.at(0, pats_y_column(j)), y, 1e-3) << "joint " << j;
    EXPECT_NEAR(seq.confidence.at(0, pats_x_column(j)), c, 1e-6) << "joint " << j;
    EXPECT_NEAR(seq.confidence.at(0, pats_y_column(j)), c, 1e-6) << "joint " << j;
    EXPECT_EQ(seq.known.at(0, j) != 0, c > 0) << "joint " << j;
    detected += c > 0;
  }
  EXPECT_GT(detected, 30);  // the fixture's hands are detected: the test is not vacuous
}

TEST(OpenPoseToPats, TrackMapsTheChosenPersonAndLeavesEmptyFramesUnknown) {
  OpenPosePerson a, b;
  a.body.assign(75, 0);
  a.hand_left.assign(63, 0);
  a.hand_right.assign(63, 0);
  b = a;
  a.body[3] = 100; a.body[4] = 50; a.body[5] = 0.9f;  // neck
  b.body[3] = 700; b.body[4] = 60; b.body[5] = 0.8f;
  std::vector<OpenPoseFrame> frames(3);
  frames[0].people = {a, b};
  frames[2].people = {b, a};
  const auto seq = map_openpose_track(frames, {1, -1, 0}, {0.0, 0.04, 0.08});
  EXPECT_DOUBLE_EQ(seq.xy.at(0, pats_x_column(0)), 700);
  EXPECT_EQ(seq.known.at(1, 0), 0);
  EXPECT_DOUBLE_EQ(seq.xy.at(2, pats_x_column(0)), 700);
  EXPECT_DOUBLE_EQ(seq.times[1], 0.04);
}

TEST(OpenPoseToPats, UndetectedNeckIsTheShouldersMidpointWithConfidenceZero) {
  OpenPosePerson p;
  p.body.assign(75, 0);
  p.hand_left.assign(63, 0);
  p.hand_right.assign(63, 0);
  p.body[2 * 3] = 100; p.body[2 * 3 + 1] = 200; p.body[2 * 3 + 2] = 0.9f;  // RShoulder
  p.body[5 * 3] = 300; p.body[5 * 3 + 1] = 220; p.body[5 * 3 + 2] = 0.8f;  // LShoulder
  PoseSequence seq = make_pose_sequence(2);
  map_openpose_person(p, seq, 0);
  EXPECT_EQ(seq.known.at(0, 0), 1);
  EXPECT_DOUBLE_EQ(seq.xy.at(0, pats_x_column(0)), 200);
  EXPECT_DOUBLE_EQ(seq.xy.at(0, pats_y_column(0)), 210);
  EXPECT_EQ(seq.confidence.at(0, pats_x_column(0)), 0.0);
  p.body[5 * 3 + 2] = 0;  // one shoulder only: the neck stays unknown
  map_openpose_person(p, seq, 1);
  EXPECT_EQ(seq.known.at(1, 0), 0);
}

// OpenPose run without --hand: no hand keypoints anywhere; the hand roots (which the model reads)
// go to the body's wrists where those are seen, known with confidence 0; the fingers stay unknown.
TEST(OpenPoseToPats, WithoutHandKeypointsTheHandRootsAreTheBodysWrists) {
  OpenPosePerson p;
  p.body.assign(75, 0);
  p.body[4 * 3] = 120; p.body[4 * 3 + 1] = 330; p.body[4 * 3 + 2] = 0.7f;  // RWrist (BODY_25 4, PATS 3)
  p.body[7 * 3] = 410; p.body[7 * 3 + 1] = 340; p.body[7 * 3 + 2] = 0.6f;  // LWrist (BODY_25 7, PATS 6)
  p.hand_left.assign(63, 0);
  p.hand_right.assign(63, 0);
  std::vector<OpenPoseFrame> frames(3);
  frames[0].people = {p};
  frames[1].people = {p};
  frames[1].people[0].body[7 * 3 + 2] = 0;  // the left wrist not seen in frame 1
  const std::vector<int> chosen = {0, 0, -1};
  EXPECT_FALSE(any_hand_keypoints(frames, chosen));
  PoseSequence seq = map_openpose_track(frames, chosen, {0.0, 0.1, 0.2});
  hand_roots_from_wrists(seq);
  using namespace pats_joint;
  EXPECT_EQ(seq.known.at(0, kRHandRoot), 1);
  EXPECT_DOUBLE_EQ(seq.xy.at(0, pats_x_column(kRHandRoot)), 120);
  EXPECT_DOUBLE_EQ(seq.xy.at(0, pats_y_column(kRHandRoot)), 330);
  EXPECT_EQ(seq.confidence.at(0, pats_x_column(kRHandRoot)), 0.0);
  EXPECT_EQ(seq.known.at(0, kLHandRoot), 1);
  EXPECT_DOUBLE_EQ(seq.xy.at(0, pats_x_column(kLHandRoot)), 410);
  EXPECT_DOUBLE_EQ(seq.xy.at(0, pats_y_column(kLHandRoot)), 340);
  EXPECT_EQ(seq.known.at(1, kRHandRoot), 1);
  EXPECT_EQ(seq.known.at(1, kLHandRoot), 0);  // its wrist unseen: a gap, filled as any
  EXPECT_EQ(seq.known.at(2, kRHandRoot), 0);  // nobody in frame 2
  EXPECT_EQ(seq.known.at(0, kLHandRoot + 1), 0);  // a finger
  // One hand keypoint anywhere: the JSON has hands.
  frames[1].people[0].hand_right[5 * 3 + 2] = 0.3f;
  EXPECT_TRUE(any_hand_keypoints(frames, chosen));
  EXPECT_FALSE(any_hand_keypoints(frames, {0, -1, -1}));  // but not in the chosen people's frames
}

}  // namespace
}  // namespace zsm
