#include "pipeline/model_pose_systems.h"

#include <algorithm>

#include "core/error.h"
#include "core/text_case.h"
#include "model/interval_synthesis.h"
#include "model/zsmstm_runner.h"

namespace zsm {

PoseSystem model_pose_system(const std::string& name, SystemRole role, const ZsmstmRunner& runner,
                             const std::vector<const IntervalFeatures*>& sources, CaseStyleFn style,
                             std::size_t max_batch_windows) {
  PoseSystem s;
  s.name = name;
  s.role = role;
  s.generate = [&runner, sources, style, max_batch_windows](const EvaluationInputs& inputs) {
    if (sources.size() != inputs.cases.size())
      throw Error(std::to_string(sources.size()) + " source inputs for " + counted(inputs.cases.size(), "pair"));
    std::vector<std::vector<float>> styles;
    styles.reserve(sources.size());
    for (std::size_t i = 0; i < sources.size(); ++i) styles.push_back(style(i));
    std::vector<SynthesisRequest> requests;
    for (std::size_t i = 0; i < sources.size(); ++i) requests.push_back({sources[i], &styles[i]});
    const auto out = synthesize_intervals(runner, requests, max_batch_windows);
    SystemPoses poses;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const std::size_t T = inputs.cases[i].source_pose.rows;
      if (out[i].rows < T)
        throw Error("gave " + std::to_string(out[i].rows) + " frames for the " + std::to_string(T) + " of source " +
                    inputs.cases[i].source_interval);
      Array2D<double> p(T, out[i].cols);
      std::copy(out[i].values.begin(), out[i].values.begin() + static_cast<std::ptrdiff_t>(T * out[i].cols), p.values.begin());
      poses.push_back(std::move(p));
    }
    return poses;
  };
  return s;
}

std::map<std::string, std::vector<float>> speaker_styles(const ZsmstmRunner& runner,
                                                         const std::map<std::string, std::vector<IntervalFeatures>>& segments,
                                                         std::size_t max_batch) {
  std::map<std::string, std::vector<float>> out;
  for (const auto& [speaker, segs] : segments) {
    if (segs.empty()) continue;
    std::vector<float> mean(runner.style_dim(), 0.f);
    for (std::size_t b = 0; b < segs.size(); b += max_batch) {
      const std::vector<IntervalFeatures> chunk(segs.begin() + static_cast<std::ptrdiff_t>(b),
                                                segs.begin() + static_cast<std::ptrdiff_t>(std::min(segs.size(), b + max_batch)));
      for (const auto& v : runner.segment_styles(chunk))
        for (std::size_t k = 0; k < v.size() && k < mean.size(); ++k) mean[k] += v[k] / static_cast<float>(segs.size());
    }
    out[speaker] = std::move(mean);
  }
  return out;
}

}  // namespace zsm
