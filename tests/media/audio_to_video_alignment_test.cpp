#include "media/audio_to_video_alignment.h"

#include <gtest/gtest.h>

#include <vector>

namespace zsm {
namespace {

TEST(RawAudioAlignment, PadsLateAudioCutsEarlyAudioAndTrimsToTheVideo) {
  const std::vector<float> s = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_EQ(align_audio_to_video(s, 10, 0.2, 0.0, 0), (std::vector<float>{0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
  EXPECT_EQ(align_audio_to_video(s, 10, 0.0, 0.3, 0), (std::vector<float>{4, 5, 6, 7, 8, 9, 10}));
  EXPECT_EQ(align_audio_to_video(s, 10, 0.0, 0.0, 0.5), (std::vector<float>{1, 2, 3, 4, 5}));
  EXPECT_TRUE(align_audio_to_video(s, 10, 0.0, 2.0, 0).empty());
}

}  // namespace
}  // namespace zsm
