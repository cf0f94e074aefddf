#include "pose/main_speaker_tracking.h"

#include <gtest/gtest.h>

namespace zsm {
namespace {

// A person whose neck is at (x, y) with shoulders `half` pixels to each side and a nose above.
OpenPosePerson person_at(float x, float y, float half) {
  OpenPosePerson p;
  p.body.assign(75, 0);
  p.hand_left.assign(63, 0);
  p.hand_right.assign(63, 0);
  auto set = [&](int k, float px, float py) {
    p.body[static_cast<std::size_t>(3 * k)] = px;
    p.body[static_cast<std::size_t>(3 * k + 1)] = py;
    p.body[static_cast<std::size_t>(3 * k + 2)] = 0.9f;
  };
  set(1, x, y);
  set(2, x - half, y);
  set(5, x + half, y);
  set(0, x, y - half);
  return p;
}

TEST(MainSpeakerTracking, StartsWithTheLargestAndFollowsItWhenTheOrderChanges) {
  const auto big = person_at(640, 360, 150), small = person_at(200, 300, 40);
  std::vector<OpenPoseFrame> frames(4);
  frames[0].people = {small, big};
  frames[1].people = {person_at(645, 362, 150), small};
  frames[2].people = {small, person_at(650, 365, 150)};
  frames[3].people = {person_at(655, 365, 150)};
  SpeakerTrackingOptions o;
  o.image_width = 1280;
  o.image_height = 720;
  EXPECT_EQ(track_main_speaker(frames, o), (std::vector<int>{1, 0, 1, 0}));
}

TEST(MainSpeakerTracking, DoesNotJumpToSomeoneElseWhenTheSpeakerIsMissing) {
  const auto speaker = person_at(640, 360, 150), other = person_at(200, 300, 120);
  std::vector<OpenPoseFrame> frames(4);
  frames[0].people = {speaker, other};
  frames[1].people = {other};  // speaker not detected: a gap, not a switch
  frames[2].people = {};
  frames[3].people = {other, speaker};
  EXPECT_EQ(track_main_speaker(frames), (std::vector<int>{0, -1, -1, 1}));
}

TEST(MainSpeakerTracking, CentralityBreaksNearTiesAndLongAbsenceReacquires) {
  const auto central = person_at(640, 360, 100), corner = person_at(100, 80, 105);
  std::vector<OpenPoseFrame> frames(1);
  frames[0].people = {corner, central};
  SpeakerTrackingOptions o;
  o.image_width = 1280;
  o.image_height = 720;
  EXPECT_EQ(track_main_speaker(frames, o), std::vector<int>{1});

  std::vector<OpenPoseFrame> gone(4);
  gone[0].people = {central};
  gone[3].people = {corner};
  o.reacquire_after_frames = 2;
  EXPECT_EQ(track_main_speaker(gone, o), (std::vector<int>{0, -1, -1, 0}));
  o.reacquire_after_frames = 5;
  EXPECT_EQ(track_main_speaker(gone, o), (std::vector<int>{0, -1, -1, -1}));
}

TEST(MainSpeakerTracking, PeopleWithoutBodyKeypointsAreNeverChosen) {
  OpenPosePerson ghost;
  ghost.body.assign(75, 0);
  ghost.hand_left.assign(63, 0);
  ghost.hand_right.assign(63, 0);
  std::vector<OpenPoseFrame> frames(1);
  frames[0].people = {ghost};
  EXPECT_EQ(track_main_speaker(frames), std::vector<int>{-1});
  double x = 0, y = 0;
  EXPECT_FALSE(person_anchor(ghost, x, y));
  auto no_neck = person_at(100, 100, 50);
  no_neck.body[5] = 0;  // neck undetected: anchor is the mean of the others
  ASSERT_TRUE(person_anchor(no_neck, x, y));
  EXPECT_NEAR(x, (50.0 + 150.0 + 100.0) / 3.0, 1e-4);
}

}  // namespace
}  // namespace zsm
