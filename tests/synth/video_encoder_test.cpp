// media/video_encoder: an mp4 written from drawn frames, decoded back with media/video_decoder
// and media/audio_decoder.
#include "media/video_encoder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "media/audio_decoder.h"
#include "media/video_decoder.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

TEST(Mp4Writer, H264AndAacRoundTrip) {
  zsm::testing::TempDir dir;
  const std::string path = (dir / "clip.mp4").string();
  Mp4Settings s;
  s.width = 160;
  s.height = 96;
  s.fps = 15;
  s.audio_sample_rate = 22050;
  const int frames = 30;
  {
    Mp4Writer w(path, s);
    std::vector<float> audio(22050 * 2);
    for (std::size_t i = 0; i < audio.size(); ++i) audio[i] = 0.3f * static_cast<float>(std::sin(0.05 * static_cast<double>(i)));
    w.add_audio(audio.data(), audio.size());
    for (int f = 0; f < frames; ++f) {
      // A white square moving right on black: frame f has it at x = 4 f.
      cv::Mat img(s.height, s.width, CV_8UC3, cv::Scalar(0, 0, 0));
      img(cv::Rect(4 * f, 30, 20, 20)).setTo(cv::Scalar(255, 255, 255));
      w.add_frame(img);
    }
    w.finish();
    EXPECT_EQ(w.frames_written(), static_cast<std::size_t>(frames));
  }
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  VideoDecoder dec(path);
  EXPECT_EQ(dec.width(), 160);
  EXPECT_EQ(dec.height(), 96);
  EXPECT_NEAR(dec.nominal_fps(), 15.0, 0.01);
  VideoFrame f;
  int n = 0;
  while (dec.next(f)) {
    // The square is where it was drawn (centre bright, far left of it dark).
    const cv::Vec3b centre = f.bgr.at<cv::Vec3b>(40, 4 * n + 10);
    EXPECT_GT(centre[0], 200) << "frame " << n;
    if (4 * n > 30) {
      EXPECT_LT(f.bgr.at<cv::Vec3b>(40, 4 * n - 20)[0], 60) << "frame " << n;
    }
    ++n;
  }
  EXPECT_EQ(n, frames);
  const DecodedAudio a = decode_audio(path);
  EXPECT_EQ(a.sample_rate, 22050);
  EXPECT_NEAR(a.duration_seconds(), 2.0, 0.1);
}

TEST(Mp4Writer, WrongFrameSizeIsAnErrorAndNoFileIsLeft) {
  zsm::testing::TempDir dir;
  const std::string path = (dir / "bad.mp4").string();
  {
    Mp4Settings s;
    s.width = 64;
    s.height = 64;
    Mp4Writer w(path, s);
    EXPECT_THROW(w.add_frame(cv::Mat(32, 32, CV_8UC3)), Error);
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  Mp4Settings odd;
  odd.width = 63;
  EXPECT_THROW(Mp4Writer((dir / "odd.mp4").string(), odd), Error);
}

}  // namespace
}  // namespace zsm
