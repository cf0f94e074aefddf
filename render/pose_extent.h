#pragma once
// Where a pose track's joints lie against a picture: how many of its joint positions fall outside
// it, and the span they cover. render checks this over a video, where pose pixels are the video's
// pixels: poses found on a picture of another size (a downscaled copy, a canvas) miss the figure.
#include <cstddef>
#include <span>

#include <opencv2/core.hpp>

#include "core/array2d.h"

namespace zsm {

struct PoseExtent {
  std::size_t points = 0;   // finite joint positions, over all frames
  std::size_t outside = 0;  // of those, outside [0, width) x [0, height)
  double min_x = 0, max_x = 0, min_y = 0, max_y = 0;  // their span (0 when there is none)
  double outside_share() const { return points > 0 ? static_cast<double>(outside) / static_cast<double>(points) : 0.0; }
};

// `absolute`: (T, 104) absolute PATS positions (render/pose_track.h), NaN where a joint is missing;
// `joints`: the PATS joints to count.
PoseExtent pose_extent(const Array2D<double>& absolute, cv::Size picture, std::span<const int> joints);

}  // namespace zsm
