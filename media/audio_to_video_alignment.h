#pragma once
// A video's audio on the video's clock: containers may start the audio before or after the first
// video frame (an edit list, a late stream); the PATS features count from the first frame.
#include <vector>

namespace zsm {

// Aligns `samples` (first sample at `audio_start` s) to a clock starting at `video_start` s,
// padding with silence or cutting the start, and cuts it to `duration` s (no cut when duration <= 0).
std::vector<float> align_audio_to_video(const std::vector<float>& samples, int sample_rate, double audio_start,
                                        double video_start, double duration);

}  // namespace zsm
