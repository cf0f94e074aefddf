#include "eval/baseline_systems.h"

#include <algorithm>
#include <limits>

#include "core/error.h"

namespace zsm {
namespace {

const std::vector<SpeakerSegment>& target_segments(const EvaluationInputs& inputs, const EvaluationCase& c) {
  const auto it = inputs.speaker_segments.find(c.target_speaker);
  if (it == inputs.speaker_segments.end() || it->second.empty())
    throw Error("target speaker " + c.target_speaker + " has no segments of its own gestures (pair with source " +
                c.source_interval + ")");
  return it->second;
}

double squared_distance(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size())
    throw Error("content features of " + std::to_string(a.size()) + " and " + std::to_string(b.size()) +
                " dimensions cannot be compared");
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return s;
}

SystemPoses source_poses(const EvaluationInputs& inputs) {
  SystemPoses out;
  for (const auto& c : inputs.cases) out.push_back(c.source_pose);
  return out;
}

SystemPoses mean_poses(const EvaluationInputs& inputs) {
  SystemPoses out;
  const std::size_t cols = 2 * inputs.joints.size();
  std::map<std::string, std::vector<double>> means;
  for (const auto& c : inputs.cases) {
    auto it = means.find(c.target_speaker);
    if (it == means.end()) {
      std::vector<double> m(cols, 0.0);
      std::size_t frames = 0;
      for (const auto& s : target_segments(inputs, c)) {
        if (s.pose.cols != cols) throw Error("a segment of " + c.target_speaker + " has poses of the wrong width");
        for (std::size_t t = 0; t < s.pose.rows; ++t)
          for (std::size_t k = 0; k < cols; ++k) m[k] += s.pose.at(t, k);
        frames += s.pose.rows;
      }
      if (frames == 0) throw Error("the segments of target speaker " + c.target_speaker + " have no frames");
      for (double& v : m) v /= static_cast<double>(frames);
      it = means.emplace(c.target_speaker, std::move(m)).first;
    }
    Array2D<double> p(c.source_pose.rows, cols);
    for (std::size_t t = 0; t < p.rows; ++t) std::copy(it->second.begin(), it->second.end(), p.row(t));
    out.push_back(std::move(p));
  }
  return out;
}

SystemPoses retrieved_poses(const EvaluationInputs& inputs) {
  SystemPoses out;
  const std::size_t cols = 2 * inputs.joints.size();
  const std::size_t W = inputs.window_frames;
  if (W == 0) throw Error("nearest neighbour: window_frames is 0");
  for (const auto& c : inputs.cases) {
    const auto& segments = target_segments(inputs, c);
    const std::size_t T = c.source_pose.rows;
    const std::size_t windows = (T + W - 1) / W;
    if (c.source_content.size() != windows)
      throw Error("nearest neighbour: source " + c.source_interval + " has " + std::to_string(c.source_content.size()) +
                  " content windows for " + std::to_string(T) + " frames (expected " + std::to_string(windows) +
                  " windows of " + std::to_string(W) + ")");
    Array2D<double> p(T, cols);
    for (std::size_t w = 0; w < windows; ++w) {
      const SpeakerSegment* best = nullptr;
      double best_d = std::numeric_limits<double>::infinity();
      for (const auto& s : segments) {
        if (s.pose.rows == 0) continue;
        const double d = squared_distance(c.source_content[w], s.content);
        if (d < best_d) best_d = d, best = &s;
      }
      if (!best) throw Error("the segments of target speaker " + c.target_speaker + " have no frames");
      if (best->pose.cols != cols) throw Error("a segment of " + c.target_speaker + " has poses of the wrong width");
      for (std::size_t t = w * W; t < std::min(T, (w + 1) * W); ++t) {
        const double* row = best->pose.row((t - w * W) % best->pose.rows);
        std::copy(row, row + cols, p.row(t));
      }
    }
    out.push_back(std::move(p));
  }
  return out;
}

SystemPoses counterfactual_poses(const EvaluationInputs& inputs) {
  SystemPoses out;
  for (const auto& c : inputs.cases) {
    if (!c.ground_truth)
      throw Error("pair (" + c.source_interval + ", " + c.target_speaker + ") has no counterfactual ground truth");
    out.push_back(*c.ground_truth);
  }
  return out;
}

}  // namespace

PoseSystem source_gestures_baseline() { return {"source", SystemRole::baseline, source_poses}; }
PoseSystem target_mean_pose_baseline() { return {"target_mean_pose", SystemRole::baseline, mean_poses}; }
PoseSystem nearest_neighbour_baseline() { return {"nearest_neighbour", SystemRole::baseline, retrieved_poses}; }
PoseSystem counterfactual_reference() { return {"counterfactual", SystemRole::reference, counterfactual_poses}; }
std::vector<PoseSystem> default_baselines() {
  return {source_gestures_baseline(), target_mean_pose_baseline(), nearest_neighbour_baseline()};
}

}  // namespace zsm
