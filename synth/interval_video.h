#pragma once
// The video of one synthetic interval: the figure (pose/data) drawn over a plain background with
// the interval's speech, as H.264 + AAC in an mp4, so rendering and the perceptual study have
// source videos.
#include <string>
#include <vector>

#include "core/array2d.h"

namespace zsm::synth {

// `pose_data`: (T, 104) PATS pose/data in the figure's 1280x720 pixel space; the video is drawn
// at `scale` of that size (0.5: 640x360). Throws zsm::Error naming the file.
void write_interval_video(const std::string& path, const Array2D<double>& pose_data, const std::vector<float>& audio,
                          int sample_rate, double scale = 0.5);

}  // namespace zsm::synth
