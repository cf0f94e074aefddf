// A display matrix's orientation (media/frame_orientation.h), on matrices made with libavutil's own
// av_display_rotation_set and av_display_matrix_flip. The expected filters are those of the ffmpeg
// CLI's autorotation (fftools/ffmpeg_filter.c, FFmpeg 7): for the angle theta = -av_display_rotation_get,
// 90: transpose clock (cclock_flip when matrix[3] > 0), 180: hflip when matrix[0] < 0 and vflip
// when matrix[4] < 0, 270: transpose cclock (clock_flip when matrix[3] < 0).
#include "media/frame_orientation.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

extern "C" {
#include <libavutil/display.h>
}

namespace zsm {
namespace {

using Matrix = std::array<std::int32_t, 9>;

Matrix rotation(double degrees, bool hflip = false, bool vflip = false) {
  Matrix m{};
  av_display_rotation_set(m.data(), degrees);
  if (hflip || vflip) av_display_matrix_flip(m.data(), hflip, vflip);
  return m;
}

// transpose's four modes and the flips, as orientations (transpose first, then mirrors).
constexpr FrameOrientation kClock{.transpose = true, .flip_x = true, .flip_y = false};    // 90 degrees clockwise
constexpr FrameOrientation kCclock{.transpose = true, .flip_x = false, .flip_y = true};   // 90 degrees counterclockwise
constexpr FrameOrientation kCclockFlip{.transpose = true, .flip_x = false, .flip_y = false};
constexpr FrameOrientation kClockFlip{.transpose = true, .flip_x = true, .flip_y = true};
constexpr FrameOrientation kHflip{.transpose = false, .flip_x = true, .flip_y = false};
constexpr FrameOrientation kHflipVflip{.transpose = false, .flip_x = true, .flip_y = true};

void expect_orientation(const Matrix& m, const FrameOrientation& want, const char* what) {
  const auto got = orientation_of_display_matrix(m.data());
  ASSERT_TRUE(got.has_value()) << what;
  EXPECT_EQ(got->transpose, want.transpose) << what;
  EXPECT_EQ(got->flip_x, want.flip_x) << what;
  EXPECT_EQ(got->flip_y, want.flip_y) << what;
}

TEST(FrameOrientation, QuarterTurnsAndMirrorsAreWhatTheFfmpegCliApplies) {
  // av_display_rotation_get gives 90 for rotation(-90): theta 270, matrix[3] > 0 -> cclock.
  ASSERT_NEAR(av_display_rotation_get(rotation(-90).data()), 90, 1e-9);
  expect_orientation(rotation(-90), kCclock, "get 90");
  expect_orientation(rotation(90), kClock, "get -90 (270)");             // theta 90, matrix[3] < 0
  expect_orientation(rotation(180), kHflipVflip, "get 180");             // both diagonal entries < 0
  expect_orientation(rotation(0, true), kHflip, "a left-right mirror");  // theta 180, matrix[0] < 0 only
  expect_orientation(rotation(-90, true), kClockFlip, "get 90, mirrored");   // theta 270, matrix[3] < 0
  expect_orientation(rotation(90, true), kCclockFlip, "get -90, mirrored");  // theta 90, matrix[3] > 0
  EXPECT_TRUE(orientation_of_display_matrix(rotation(0).data())->identity());
  // The ffmpeg CLI reads a pure top-bottom mirror as theta 0 and leaves it; it is applied here.
  expect_orientation(rotation(0, false, true), {.transpose = false, .flip_x = false, .flip_y = true}, "a top-bottom mirror");
}

TEST(FrameOrientation, MirrorsAreToldFromTurns) {
  EXPECT_FALSE(kCclock.mirrored());
  EXPECT_FALSE(kClock.mirrored());
  EXPECT_FALSE(kHflipVflip.mirrored());
  EXPECT_TRUE(kHflip.mirrored());
  EXPECT_TRUE(kCclockFlip.mirrored());
  EXPECT_TRUE(kClockFlip.mirrored());
  EXPECT_EQ(describe(kCclock), "a 90-degree counterclockwise turn");
  EXPECT_EQ(describe(kHflip), "a left-right mirror");
}

TEST(FrameOrientation, OtherAnglesAndEmptyMatricesHaveNone) {
  EXPECT_FALSE(orientation_of_display_matrix(rotation(45).data()).has_value());
  EXPECT_FALSE(orientation_of_display_matrix(rotation(-30, true).data()).has_value());
  const Matrix zero{};
  EXPECT_FALSE(orientation_of_display_matrix(zero.data()).has_value());
  // A turn a little off a quarter, as fixed point stores it, is still one.
  expect_orientation(rotation(-90.01), kCclock, "90.01");
}

}  // namespace
}  // namespace zsm
