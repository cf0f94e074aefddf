#include "nodes/raw_audio_node.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/pats_interval.h"
#include "tests/support/raw_speaker_folder.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;
using namespace zsm::testing;

RawVideoJob job_for(const std::string& path) {
  RawVideoJob j;
  j.index = 7;
  j.video_path = path;
  return j;
}

TEST(RawAudioNode, GridVideoGivesBothLogMelsOnTheVideoClock) {
  // MPEG-PS, MP2 stereo 44.1 kHz, 2.95 s of audio in a 3 s video (ffprobe).
  const RawAudio a = RawAudioNode{}(job_for(fixtures_dir() + "/video/grid-bbaf2n.mpg"));
  ASSERT_TRUE(a.status.ok()) << a.status.reason();
  EXPECT_EQ(a.index, 7u);
  EXPECT_EQ(a.native_sample_rate, 44100);
  ASSERT_TRUE(a.log_mel_400 && a.log_mel_512);
  EXPECT_EQ(a.log_mel_400->cols, static_cast<std::size_t>(kLogMel400Bins));
  EXPECT_EQ(a.log_mel_512->cols, static_cast<std::size_t>(kLogMel512Bins));
  EXPECT_NEAR(a.seconds, 2.95, 0.03);
  // 100 frames per second at 16 kHz (hop 160), 44100 / 512 per second at the native rate.
  EXPECT_NEAR(static_cast<double>(a.log_mel_400->rows), 100.0 * a.seconds, 5.0);
  EXPECT_NEAR(static_cast<double>(a.log_mel_512->rows), 44100.0 / 512.0 * a.seconds, 2.0);
  std::size_t finite = 0;
  for (float v : a.log_mel_400->values) finite += std::isfinite(v) ? 1 : 0;
  EXPECT_EQ(finite, a.log_mel_400->values.size());
}

TEST(RawAudioNode, VideoWithoutAudioIsAbsentNotAnError) {
  const RawAudio a = RawAudioNode{}(job_for(fixtures_dir() + "/video/signer-720p-9f.mp4"));
  EXPECT_TRUE(a.status.absent()) << a.status.reason();
  EXPECT_EQ(a.status.message, "the video has no audio stream");
  EXPECT_EQ(a.status.node, RawAudioNode::kName);
  EXPECT_FALSE(a.log_mel_400.has_value());
}

TEST(RawAudioNode, UndecodableFileIsAnErrorNamingIt) {
  TempDir tmp;
  const std::string bad = (tmp / "broken.mp4").string();
  write_text_file(bad, "this is not a video");
  const RawAudio a = RawAudioNode{}(job_for(bad));
  EXPECT_EQ(a.status.kind, OutcomeStatus::Kind::kInvalid);
  EXPECT_NE(a.status.reason().find(bad), std::string::npos) << a.status.reason();
  EXPECT_FALSE(a.log_mel_400.has_value());
}

}  // namespace
}  // namespace zsm
