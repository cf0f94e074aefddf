#include "eval/evaluation_inputs.h"

#include <cmath>

#include "core/error.h"

namespace zsm {

const char* system_role_name(SystemRole role) {
  switch (role) {
    case SystemRole::model: return "model";
    case SystemRole::ablation: return "ablation";
    case SystemRole::baseline: return "baseline";
    case SystemRole::reference: return "reference";
  }
  return "baseline";
}

std::vector<CasePoses> run_pose_systems(const EvaluationInputs& inputs, const std::vector<PoseSystem>& systems) {
  std::vector<CasePoses> out(inputs.cases.size());
  const std::size_t cols = 2 * inputs.joints.size();
  for (const PoseSystem& system : systems) {
    if (!system.generate) throw Error("system \"" + system.name + "\" has no generate function");
    SystemPoses poses;
    try {
      poses = system.generate(inputs);
    } catch (const Error& e) {
      throw Error("system \"" + system.name + "\": " + e.what());
    }
    if (poses.size() != inputs.cases.size())
      throw Error("system \"" + system.name + "\" gave " + std::to_string(poses.size()) + " pose arrays for " +
                  std::to_string(inputs.cases.size()) + " pairs");
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const EvaluationCase& c = inputs.cases[i];
      const std::string where = "system \"" + system.name + "\", pair (" + c.source_interval + ", " +
                                c.target_speaker + ")";
      if (poses[i].rows != c.source_pose.rows || poses[i].cols != cols)
        throw Error(where + ": poses of " + std::to_string(poses[i].rows) + " x " + std::to_string(poses[i].cols) +
                    ", expected " + std::to_string(c.source_pose.rows) + " x " + std::to_string(cols));
      for (double v : poses[i].values)
        if (!std::isfinite(v)) throw Error(where + ": a pose value is not finite");
      out[i][system.name] = std::move(poses[i]);
    }
  }
  return out;
}

}  // namespace zsm
