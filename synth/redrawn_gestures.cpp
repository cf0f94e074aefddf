#include "synth/redrawn_gestures.h"

#include <algorithm>
#include <string>

#include "core/error.h"
#include "pose/pose_normalization.h"
#include "synth/content_random.h"
#include "synth/gesture_synthesis.h"

namespace zsm::synth {

Array2D<double> redrawn_pose(const ContentTimeline& content, const SpeakerStyle& style, std::uint64_t k) {
  ContentTimeline redrawn = content;
  redrawn.content_seed = derive_seed(content.content_seed, derive_seed(label_key("redraw"), k));
  return normalize_pats_pose(synthesize_gestures(redrawn, style).data);
}

Array2D<double> per_entry_median(const std::vector<Array2D<double>>& poses) {
  if (poses.empty()) throw Error("per_entry_median: no poses");
  for (const auto& p : poses)
    if (p.rows != poses[0].rows || p.cols != poses[0].cols)
      throw Error("per_entry_median: poses of " + std::to_string(p.rows) + " x " + std::to_string(p.cols) + " and " +
                  std::to_string(poses[0].rows) + " x " + std::to_string(poses[0].cols));
  Array2D<double> median(poses[0].rows, poses[0].cols);
  std::vector<double> values(poses.size());
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  for (std::size_t i = 0; i < median.values.size(); ++i) {
    for (std::size_t k = 0; k < poses.size(); ++k) values[k] = poses[k].values[i];
    std::nth_element(values.begin(), middle, values.end());
    median.values[i] = *middle;
  }
  return median;
}

}  // namespace zsm::synth
