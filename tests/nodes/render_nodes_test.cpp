// The render graph's nodes, each run alone: the frame source's clocks and window, the draw node's
// choice of pose frame, the encode node's audio cut and padding.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "media/audio_decoder.h"
#include "media/audio_encoder.h"
#include "media/video_decoder.h"
#include "media/video_encoder.h"
#include "nodes/render_draw_node.h"
#include "nodes/render_encode_node.h"
#include "nodes/render_frame_source.h"
#include "core/pats_interval.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

using zsm::testing::TempDir;

TEST(RenderFrameSource, PoseFrameAtToleratesRoundingOnFrameBoundaries) {
  EXPECT_EQ(pose_frame_at(0.0), 0);
  EXPECT_EQ(pose_frame_at(1.0 / 15 * 7), 7);
  EXPECT_EQ(pose_frame_at(7.0 / 15 - 1e-3), 6);
  EXPECT_EQ(pose_frame_at(-0.01), -1);
}

TEST(RenderFrameSource, CanvasFramesAtTheCanvasRateUntilThePosesEnd) {
  RenderSourceOptions o;
  o.canvas = {64, 48};
  o.canvas_fps = 30;
  o.pose_end = 0.5;
  RenderFrameSource source(o);
  std::size_t n = 0;
  while (auto f = source.next()) {
    EXPECT_EQ(f->index, n);
    EXPECT_NEAR(f->pts, static_cast<double>(n) / 30, 1e-9);
    EXPECT_NEAR(f->duration, 1.0 / 30, 1e-9);
    EXPECT_EQ(f->image.width(), 64);
    ++n;
  }
  EXPECT_EQ(n, 15u);
}

TEST(RenderFrameSource, VideoFramesInsideThePosesSpanStartAtZero) {
  TempDir tmp;
  const std::string video = (tmp / "v.mp4").string();
  {
    Mp4Settings s;
    s.width = 64;
    s.height = 48;
    s.fps = 20;
    Mp4Writer w(video, s);
    const cv::Mat black(48, 64, CV_8UC3, cv::Scalar(0, 0, 0));
    for (int i = 0; i < 40; ++i) w.add_frame(black);  // 2 s
    w.finish();
  }
  RenderSourceOptions o;
  o.video = video;
  o.pose_start = 0.5;  // pose time 0 at the video's frame 10
  o.pose_end = 1.0;    // until frame 30
  RenderFrameSource source(o);
  std::vector<RenderFrame> frames;
  while (auto f = source.next()) frames.push_back(std::move(*f));
  ASSERT_EQ(frames.size(), 20u);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_NEAR(frames[i].pts, static_cast<double>(i) / 20, 1e-6);
    EXPECT_NEAR(frames[i].pose_time, static_cast<double>(i) / 20, 1e-6);
    EXPECT_NEAR(frames[i].source_pts, 0.5 + static_cast<double>(i) / 20, 1e-6);
    EXPECT_NEAR(frames[i].duration, 1.0 / 20, 1e-6);
  }
}

TEST(RenderDrawNode, DrawsThePoseFrameCoveringTheFramesTime) {
  // Frame 0 has the right shoulder at x = 20, frame 1 at x = 44: a 30 fps frame at 0.05 s (pose
  // frame 0) and one at 0.1 s (pose frame 1).
  PoseTrack t;
  t.label = "t";
  t.absolute = Array2D<double>(2, kPatsPoseColumns, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 0; k < 2; ++k) {
    t.absolute.at(k, pats_x_column(0)) = 10;
    t.absolute.at(k, pats_y_column(0)) = 30;
    t.absolute.at(k, pats_x_column(1)) = k == 0 ? 20 : 44;
    t.absolute.at(k, pats_y_column(1)) = 30;
  }
  t.present[0] = t.present[1] = true;
  const std::vector<PoseTrack> tracks = {t};
  OverlayPlanOptions po;
  po.panel = {64, 64};
  const OverlayPlan plan = make_overlay_plan(tracks, po);
  const RenderDrawNode draw(plan);
  auto shoulder_drawn = [&](double pose_time, int x) {
    RenderFrame f;
    f.pose_time = pose_time;
    f.image = make_yuv420_image(64, 64, cv::Scalar(0, 0, 0));
    const RenderFrame out = draw(std::move(f));
    return out.image.y.at<uchar>(30, x) > 40;
  };
  EXPECT_TRUE(shoulder_drawn(0.05, 15));
  EXPECT_FALSE(shoulder_drawn(0.05, 36));
  EXPECT_TRUE(shoulder_drawn(0.1, 36));
}

TEST(RenderEncodeNode, AudioShorterThanTheVideoIsPaddedWithSilenceToTheVideosEnd) {
  TempDir tmp;
  const std::string speech = (tmp / "speech.wav").string();
  write_audio_file(speech, std::vector<float>(24000, 0.2f), 48000);  // 0.5 s
  const std::string out = (tmp / "out.mp4").string();
  Mp4Settings s;
  s.width = 64;
  s.height = 48;
  s.fps = 25;
  s.time_base = 90000;
  s.audio_sample_rate = 48000;
  RenderEncodeStats stats;
  {
    RenderEncodeNode encode(out, s, std::make_unique<AudioReader>(speech), RenderAudioClock::kPoseClock);
    for (std::size_t i = 0; i < 25; ++i) {
      RenderFrame f;
      f.index = i;
      f.pts = f.pose_time = static_cast<double>(i) / 25;
      f.duration = 1.0 / 25;
      f.image = make_yuv420_image(64, 48, cv::Scalar(0, 0, 0));
      encode(f);
    }
    stats = encode.finish();
  }
  EXPECT_EQ(stats.frames, 25u);
  EXPECT_NEAR(stats.video_seconds, 1.0, 1e-6);
  EXPECT_NEAR(stats.audio_seconds, 1.0, 1.0 / 48000);
  EXPECT_NEAR(stats.audio_silence_seconds, 0.5, 1.0 / 48000);
  const DecodedAudio a = decode_audio(out);
  EXPECT_NEAR(a.duration_seconds(), 1.0, 1.0 / 25);
}

TEST(RenderEncodeNode, NotFinishedLeavesNoFile) {
  TempDir tmp;
  const std::string out = (tmp / "out.mp4").string();
  Mp4Settings s;
  s.width = 64;
  s.height = 48;
  {
    RenderEncodeNode encode(out, s, nullptr, RenderAudioClock::kPoseClock);
    RenderFrame f;
    f.duration = 1.0 / 25;
    f.image = make_yuv420_image(64, 48, cv::Scalar(0, 0, 0));
    encode(f);
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".tmp"));
}

}  // namespace
}  // namespace zsm
