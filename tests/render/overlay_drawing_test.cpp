#include "render/overlay_drawing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "pose/pats_skeleton.h"
#include "render/overlay_plan.h"
#include "core/pats_interval.h"

namespace zsm {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A one-frame track: neck at (nx, ny), right shoulder 80 px right of it, right elbow 100 px below
// the shoulder; every other joint missing.
PoseTrack arm_track(double nx, double ny, const std::string& label) {
  PoseTrack t;
  t.label = label;
  t.pose_key = "pose/data";
  t.absolute = Array2D<double>(1, kPatsPoseColumns, kNaN);
  auto set = [&](int j, double x, double y) {
    t.absolute.at(0, pats_x_column(j)) = x;
    t.absolute.at(0, pats_y_column(j)) = y;
    t.present[static_cast<std::size_t>(j)] = true;
  };
  set(pats_joint::kNeck, nx, ny);
  set(pats_joint::kRShoulder, nx + 80, ny);
  set(pats_joint::kRElbow, nx + 80, ny + 100);
  return t;
}

cv::Mat to_bgr(const Yuv420Image& im) {
  cv::Mat bgr;
  cv::cvtColor(im.buffer, bgr, cv::COLOR_YUV2BGR_I420);
  return bgr;
}

// Within `tol` of the BGR colour on every channel.
bool near_colour(const cv::Vec3b& px, const cv::Scalar& c, int tol) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(px[k] - static_cast<int>(c[k])) > tol) return false;
  return true;
}

const cv::Scalar kGrey(128, 128, 128);

TEST(OverlayDrawing, DrawsEachTrackInItsColourAtItsJointsAndLeavesTheRestBitIdentical) {
  const std::vector<PoseTrack> tracks = {arm_track(100, 100, "a"), arm_track(300, 120, "b")};
  OverlayPlanOptions po;
  po.panel = {480, 320};
  const OverlayPlan plan = make_overlay_plan(tracks, po);
  ASSERT_EQ(plan.panels.size(), 1u);
  const Yuv420Image source = make_yuv420_image(480, 320, kGrey);
  Yuv420Image frame = clone(source);
  draw_overlay(frame, plan, {0, 0}, 1.25);
  const cv::Mat bgr = to_bgr(frame);

  // The middle of each track's neck-to-shoulder bone and shoulder-to-elbow bone is its colour.
  EXPECT_TRUE(near_colour(bgr.at<cv::Vec3b>(100, 140), track_colour(0), 40)) << bgr.at<cv::Vec3b>(100, 140);
  EXPECT_TRUE(near_colour(bgr.at<cv::Vec3b>(150, 180), track_colour(0), 40)) << bgr.at<cv::Vec3b>(150, 180);
  EXPECT_TRUE(near_colour(bgr.at<cv::Vec3b>(120, 340), track_colour(1), 40)) << bgr.at<cv::Vec3b>(120, 340);
  EXPECT_TRUE(near_colour(bgr.at<cv::Vec3b>(170, 380), track_colour(1), 40)) << bgr.at<cv::Vec3b>(170, 380);
  ASSERT_FALSE(near_colour(cv::Vec3b(128, 128, 128), track_colour(0), 40));

  // Far from every joint, the legend and the strip, the planes are exactly the source's.
  const cv::Rect untouched(200, 240, 60, 30);
  ASSERT_TRUE((untouched & plan.panels[0].strip).empty());
  EXPECT_EQ(cv::norm(frame.y(untouched), source.y(untouched), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(frame.y(cv::Rect(440, 60, 30, 100)), source.y(cv::Rect(440, 60, 30, 100)), cv::NORM_INF), 0.0);

  // Legend (top left) and strip (bottom) are drawn: darker than the grey source there.
  EXPECT_LT(cv::mean(frame.y(plan.panels[0].strip))[0], cv::mean(source.y(plan.panels[0].strip))[0] - 20);
  EXPECT_LT(cv::mean(frame.y(plan.panels[0].legend))[0], cv::mean(source.y(plan.panels[0].legend))[0] - 20);
}

TEST(OverlayDrawing, TrackOutsideItsFramesIsNotDrawn) {
  const std::vector<PoseTrack> tracks = {arm_track(100, 100, "a")};
  OverlayPlanOptions po;
  po.panel = {320, 240};
  const OverlayPlan plan = make_overlay_plan(tracks, po);
  const Yuv420Image source = make_yuv420_image(320, 240, kGrey);
  Yuv420Image frame = clone(source);
  draw_overlay(frame, plan, {-1}, 0.0);
  const cv::Rect bones(90, 90, 110, 120);
  EXPECT_EQ(cv::norm(frame.y(bones), source.y(bones), cv::NORM_INF), 0.0);
}

TEST(OverlayDrawing, SideBySidePutsEachTrackInItsOwnPanelOverACopyOfTheSource) {
  const std::vector<PoseTrack> tracks = {arm_track(100, 100, "a"), arm_track(100, 100, "b")};
  OverlayPlanOptions po;
  po.panel = {320, 240};
  po.layout = RenderLayout::kSideBySide;
  const OverlayPlan plan = make_overlay_plan(tracks, po);
  ASSERT_EQ(plan.frame, cv::Size(640, 240));
  ASSERT_EQ(plan.panels.size(), 2u);
  Yuv420Image source = make_yuv420_image(320, 240, kGrey);
  source.y(cv::Rect(250, 20, 40, 40)).setTo(30);  // a mark to find in both panels
  Yuv420Image frame = compose_panels(source, plan);
  ASSERT_EQ(frame.width(), 640);
  draw_overlay(frame, plan, {0, 0}, 0.0);
  const cv::Mat bgr = to_bgr(frame);
  EXPECT_TRUE(near_colour(bgr.at<cv::Vec3b>(100, 140), track_colour(0), 40));
  EXPECT_TRUE(near_colour(bgr.at<cv::Vec3b>(100, 320 + 140), track_colour(1), 40));
  EXPECT_FALSE(near_colour(bgr.at<cv::Vec3b>(100, 140), track_colour(1), 40));
  EXPECT_EQ(cv::norm(frame.y(cv::Rect(250, 20, 40, 40)), source.y(cv::Rect(250, 20, 40, 40)), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(frame.y(cv::Rect(570, 20, 40, 40)), source.y(cv::Rect(250, 20, 40, 40)), cv::NORM_INF), 0.0);
}

TEST(OverlayPlan, CanvasBoxFitMapsTheJointsBoundingBoxInsideTheCanvasKeepingTheAspectRatio) {
  // Joints span x 100..180, y 100..200 in pose pixels; the canvas is 640x480.
  const std::vector<PoseTrack> tracks = {arm_track(100, 100, "a")};
  OverlayPlanOptions po;
  po.panel = {640, 480};
  po.fit = PoseFit::kBox;
  const OverlayPlan plan = make_overlay_plan(tracks, po);
  const SkeletonDrawStyle& s = plan.tracks[0].style;
  const double top = 100 * s.scale + s.offset.y, bottom = 200 * s.scale + s.offset.y;
  const double left = 100 * s.scale + s.offset.x, right = 180 * s.scale + s.offset.x;
  EXPECT_NEAR(top, 480 / 20, 1e-9);  // the height binds: 5 % margin above
  EXPECT_LE(bottom, plan.panels[0].strip.y);  // clear of the annotation strip
  EXPECT_NEAR((left + right) / 2, 320, 1e-9);  // centred
  EXPECT_NEAR((right - left) / (bottom - top), 0.8, 1e-9);
}

// Side by side: kBox maps every panel alike (sizes compare), kBoxPerPanel fits each panel to its
// own track, as each would be alone (a small Reference of another video fills its panel too).
TEST(OverlayPlan, SideBySideBoxFitIsSharedOrPerPanel) {
  PoseTrack big = arm_track(100, 100, "big"), small = arm_track(10, 10, "small");
  for (std::size_t c = 0; c < small.absolute.cols; ++c)  // a quarter of the size, joints at 10..30
    if (!std::isnan(small.absolute.at(0, c))) small.absolute.at(0, c) = 10 + (small.absolute.at(0, c) - 10) / 4;
  OverlayPlanOptions po;
  po.panel = {640, 480};
  po.layout = RenderLayout::kSideBySide;
  po.fit = PoseFit::kBox;
  const OverlayPlan shared = make_overlay_plan({big, small}, po);
  EXPECT_EQ(shared.tracks[0].style.scale, shared.tracks[1].style.scale);
  po.fit = PoseFit::kBoxPerPanel;
  const OverlayPlan own = make_overlay_plan({big, small}, po);
  const OverlayPlan alone = make_overlay_plan({small}, OverlayPlanOptions{RenderLayout::kOverlay, {640, 480}, PoseFit::kBox});
  EXPECT_NEAR(own.tracks[1].style.scale, 4 * own.tracks[0].style.scale, 1e-9);
  EXPECT_NEAR(own.tracks[1].style.scale, alone.tracks[0].style.scale, 1e-9);
  EXPECT_NEAR(own.tracks[1].style.offset.x, alone.tracks[0].style.offset.x, 1e-9);
  EXPECT_NEAR(own.tracks[1].style.offset.y, alone.tracks[0].style.offset.y, 1e-9);
}

// arm_track(100, 100) over 40 frames, drifting by half a pixel a frame, fitted into a 640x480 canvas
// after `wild` changes some of its values.
OverlayPlan drifting_arm_plan(const std::function<void(Array2D<double>&)>& wild) {
  PoseTrack track = arm_track(100, 100, "a");
  Array2D<double> frames(40, kPatsPoseColumns, kNaN);
  for (std::size_t t = 0; t < frames.rows; ++t)
    for (std::size_t c = 0; c < frames.cols; ++c) frames.at(t, c) = track.absolute.at(0, c) + 0.5 * static_cast<double>(t);
  wild(frames);
  track.absolute = frames;
  OverlayPlanOptions po;
  po.panel = {640, 480};
  po.fit = PoseFit::kBox;
  return make_overlay_plan({track}, po);
}

// One wild value (1e5 where the arm is) must not shrink the figure to a dot: it is left out of the fit.
TEST(OverlayPlan, CanvasBoxFitLeavesFarOutValuesOut) {
  const OverlayPlan plan = drifting_arm_plan([](Array2D<double>& frames) { frames.at(17, pats_x_column(pats_joint::kRElbow)) = 1e5; });
  EXPECT_EQ(plan.box_outliers, 1u);
  const SkeletonDrawStyle& s = plan.tracks[0].style;
  // The box is the arm's (x 100..199.5, y 100..219.5): its height fills the canvas less the margins.
  EXPECT_GT(119.5 * s.scale, 0.7 * 480);
  EXPECT_NEAR(100 * s.scale + s.offset.y, 480 / 20, 1e-9);
}

// A joint at 1e30 in every frame is in every frame's span, so no median keeps it out: beyond any
// picture's size it is no pose, and the arm still fills the canvas.
TEST(OverlayPlan, CanvasBoxFitLeavesAJointAtAWildValueInEveryFrameOut) {
  const OverlayPlan plan = drifting_arm_plan([](Array2D<double>& frames) {
    for (std::size_t t = 0; t < frames.rows; ++t) frames.at(t, pats_x_column(pats_joint::kRElbow)) = 1e30;
  });
  EXPECT_EQ(plan.box_outliers, 40u);
  const SkeletonDrawStyle& s = plan.tracks[0].style;
  EXPECT_GT(19.5 * s.scale, 0.05 * 480);  // the shoulder's drift is visible, not squashed to a line
  EXPECT_GT(100 * s.scale + s.offset.y, 0.0);
}

// With the fingers drawn most points are hands: a calm speaker's head and shoulders, far from the
// hands, are still in the box (the fences are each joint's own).
TEST(OverlayPlan, CanvasBoxFitKeepsTheHeadWhenMostPointsAreFingers) {
  PoseTrack track;
  track.label = "calm";
  track.pose_key = "pose/data";
  track.absolute = Array2D<double>(60, kPatsPoseColumns, kNaN);
  auto set = [&](std::size_t t, int j, double x, double y) {
    track.absolute.at(t, pats_x_column(j)) = x;
    track.absolute.at(t, pats_y_column(j)) = y;
    track.present[static_cast<std::size_t>(j)] = true;
  };
  for (std::size_t t = 0; t < track.absolute.rows; ++t) {
    const double wobble = 8.0 * std::sin(0.7 * static_cast<double>(t));
    set(t, pats_joint::kNose, 640, 200);
    set(t, pats_joint::kNeck, 640, 300);
    set(t, pats_joint::kRShoulder, 560, 310);
    set(t, pats_joint::kLShoulder, 720, 310);
    for (int j = pats_joint::kLHandRoot; j < kPatsSkeletonJoints; ++j) set(t, j, 600 + 2.0 * (j % 20), 600 + wobble + (j % 7));
  }
  OverlayPlanOptions po;
  po.panel = {640, 480};
  po.fit = PoseFit::kBox;
  po.fingers = true;
  const OverlayPlan plan = make_overlay_plan({track}, po);
  EXPECT_EQ(plan.box_outliers, 0u);
  const SkeletonDrawStyle& s = plan.tracks[0].style;
  EXPECT_NEAR(200 * s.scale + s.offset.y, 480 / 20, 1e-9);  // the nose is the box's top
}

TEST(OverlayPlan, StripNamesSpeakerStyleAndCheckpoint) {
  std::vector<PoseTrack> tracks = {arm_track(100, 100, "transfer")};
  tracks[0].speaker = "oliver";
  tracks[0].style_spec = "seth";
  tracks[0].checkpoint_hash = "0123456789abcdef0123";
  OverlayPlanOptions po;
  po.panel = {640, 480};
  const OverlayPlan plan = make_overlay_plan(tracks, po);
  EXPECT_EQ(plan.panels[0].strip_text, "transfer: speaker oliver | style seth | ckpt 0123456789ab");
}

TEST(OverlayPlan, BlindPlansShowLabelsOnlyInOneColour) {
  // A perceptual study must not tell which track is the model: no style or checkpoint, one colour.
  std::vector<PoseTrack> tracks = {arm_track(100, 100, "Animation A"), arm_track(100, 100, "Reference")};
  tracks[0].speaker = "oliver";
  tracks[0].style_spec = "seth";
  tracks[0].checkpoint_hash = "0123456789abcdef0123";
  OverlayPlanOptions po;
  po.panel = {640, 480};
  po.layout = RenderLayout::kSideBySide;
  po.blind = true;
  const OverlayPlan plan = make_overlay_plan(tracks, po);
  ASSERT_EQ(plan.panels.size(), 2u);
  EXPECT_EQ(plan.panels[0].strip_text, "Animation A");
  EXPECT_EQ(plan.panels[1].strip_text, "Reference");
  EXPECT_EQ(plan.tracks[0].colour, plan.tracks[1].colour);
  po.blind = false;
  EXPECT_NE(make_overlay_plan(tracks, po).tracks[0].colour, make_overlay_plan(tracks, po).tracks[1].colour);
}

TEST(OverlayPlan, FingersAreDrawnOnlyWhenAskedAndPresent) {
  PoseTrack t = arm_track(100, 100, "a");
  t.present[12] = true;  // a left-hand finger joint
  EXPECT_EQ(track_joints(t, false), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(track_joints(t, true), (std::vector<int>{0, 1, 2, 12}));
}

}  // namespace
}  // namespace zsm
