#include "eval/evaluation_report.h"

#include <cmath>
#include <functional>
#include <map>
#include <numeric>

#include "core/error.h"
#include "eval/behaviour_metrics.h"
#include "eval/distance_share.h"
#include "eval/frechet_distance.h"
#include "eval/pose_accuracy.h"
#include "eval/pose_layout.h"

namespace zsm {
namespace {

using json = nlohmann::ordered_json;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// Per pair, what the aggregates are made from.
struct PairFigures {
  std::vector<double> target;                          // metric values of the target speaker
  std::map<std::string, std::vector<double>> metrics;  // system -> metric values
  std::map<std::string, double> frechet;               // system -> FD to the target's frames
  std::map<std::string, PoseAccuracy> accuracy;        // system -> vs the ground truth (when present)
};

std::vector<double> metrics_of(const Array2D<double>& pose, const EvaluationInputs& in, const EvaluationOptions& o) {
  return behaviour_metric_values(
      compute_behaviour_metrics(pats_pose_from_subset(pose, in.joints), in.joints, o.wrists, in.fps));
}

json group_json(const std::vector<std::size_t>& members, const std::vector<PairFigures>& pairs,
                const std::vector<EvaluatedSystem>& systems, const EvaluationOptions& o, bool with_accuracy) {
  json g;
  g["n"] = members.size();
  const BootstrapResamples resamples(members.size(), o.resamples, o.seed);
  const auto& names = behaviour_metric_names();
  const auto column = [&](const std::string& system, std::size_t m) {
    std::vector<double> v;
    for (std::size_t i : members) v.push_back(system.empty() ? pairs[i].target[m] : pairs[i].metrics.at(system)[m]);
    return v;
  };
  json behaviour = json::object();
  for (const auto& s : systems) {
    if (s.name == "source") continue;
    json per_metric = json::object();
    for (std::size_t m = 0; m < names.size(); ++m) {
      const auto x = column(s.name, m), src = column("source", m), tgt = column("", m);
      const DistanceShare d = distance_share(x, src, tgt, resamples);
      const Estimate ratio = bootstrap_estimate(resamples, [&](const std::vector<std::size_t>& idx) {
        double a = 0, b = 0;
        for (std::size_t i : idx) a += std::abs(x[i] - tgt[i]), b += std::abs(src[i] - tgt[i]);
        return b > 0 ? a / b : std::nan("");
      }, o.level);
      per_metric[names[m]] = {{"source_distance", estimate_json(d.source_distance)},
                              {"distance", estimate_json(d.distance)},
                              {"share", estimate_json(d.share)},
                              {"ratio", estimate_json(ratio)}};
    }
    behaviour[s.name] = per_metric;
  }
  g["behaviour"] = behaviour;
  const auto mean_of = [&](const std::function<double(const PairFigures&)>& f) {
    std::vector<double> v;
    for (std::size_t i : members) v.push_back(f(pairs[i]));
    return estimate_json(bootstrap_mean(v, o.resamples, o.seed, o.level));
  };
  json frechet = json::object();
  for (const auto& s : systems) frechet[s.name] = mean_of([&](const PairFigures& p) { return p.frechet.at(s.name); });
  g["frechet"] = frechet;
  if (with_accuracy) {
    json acc = json::object();
    for (const auto& s : systems) {
      const auto pick = [&](double PoseAccuracy::*field) {
        return mean_of([&, field](const PairFigures& p) {
          const auto it = p.accuracy.find(s.name);
          return it == p.accuracy.end() ? std::nan("") : it->second.*field;
        });
      };
      acc[s.name] = {{"l1", pick(&PoseAccuracy::l1)},
                     {"pck", pick(&PoseAccuracy::pck)},
                     {"pck_01", pick(&PoseAccuracy::pck_01)},
                     {"pck_02", pick(&PoseAccuracy::pck_02)}};
    }
    g["accuracy"] = acc;
  }
  return g;
}

}  // namespace

json estimate_json(const Estimate& e) {
  return {{"value", number(e.value)}, {"low", number(e.low)}, {"high", number(e.high)}, {"n", e.n}};
}

json evaluation_report(const EvaluationInputs& in, const std::vector<CasePoses>& poses,
                       const std::vector<EvaluatedSystem>& systems, const EvaluationOptions& o) {
  if (poses.size() != in.cases.size())
    throw Error("evaluation report: poses for " + std::to_string(poses.size()) + " of " +
                std::to_string(in.cases.size()) + " pairs");
  bool has_source = false;
  for (const auto& s : systems) has_source |= s.name == "source";
  if (!has_source) throw Error("evaluation report: the systems must include \"source\" (the source's own gestures)");
  const auto evaluated = joint_positions_except(in.joints, o.masked_joints);
  const auto columns = xy_columns(evaluated, in.joints.size());
  const auto& names = behaviour_metric_names();

  // Each target speaker's reference: mean metrics over its segments, pooled frame moments.
  struct TargetReference {
    std::vector<double> metrics;
    GaussianMoments frames;
  };
  std::map<std::string, TargetReference> targets;
  for (const auto& c : in.cases) {
    if (targets.count(c.target_speaker)) continue;
    const auto it = in.speaker_segments.find(c.target_speaker);
    if (it == in.speaker_segments.end() || it->second.empty())
      throw Error("evaluation report: target speaker " + c.target_speaker + " has no segments");
    TargetReference r;
    r.metrics.assign(names.size(), 0.0);
    r.frames = GaussianMoments(columns.size());
    for (const auto& s : it->second) {
      const auto m = metrics_of(s.pose, in, o);
      for (std::size_t k = 0; k < m.size(); ++k) r.metrics[k] += m[k] / static_cast<double>(it->second.size());
      r.frames.merge(row_moments(s.pose, columns));
    }
    targets.emplace(c.target_speaker, std::move(r));
  }

  std::vector<PairFigures> figures(in.cases.size());
  json pairs = json::array();
  for (std::size_t i = 0; i < in.cases.size(); ++i) {
    const auto& c = in.cases[i];
    const auto& ref = targets.at(c.target_speaker);
    PairFigures& f = figures[i];
    f.target = ref.metrics;
    json p;
    p["source_interval"] = c.source_interval;
    p["source_speaker"] = c.source_speaker;
    p["target_speaker"] = c.target_speaker;
    p["condition"] = condition_name(c.condition);
    p["frames"] = c.source_pose.rows;
    p["ground_truth"] = c.ground_truth.has_value();
    json tm = json::object();
    for (std::size_t k = 0; k < names.size(); ++k) tm[names[k]] = number(ref.metrics[k]);
    p["target_metrics"] = tm;
    json per_system = json::object();
    for (const auto& s : systems) {
      const auto it = poses[i].find(s.name);
      if (it == poses[i].end())
        throw Error("evaluation report: no poses of system " + s.name + " for pair (" + c.source_interval + ", " +
                    c.target_speaker + ")");
      const auto& pose = it->second;
      json js;
      f.metrics[s.name] = metrics_of(pose, in, o);
      json metrics = json::object(), distance = json::object();
      for (std::size_t k = 0; k < names.size(); ++k) {
        metrics[names[k]] = number(f.metrics[s.name][k]);
        distance[names[k]] = number(std::abs(f.metrics[s.name][k] - ref.metrics[k]));
      }
      js["metrics"] = metrics;
      js["distance"] = distance;
      f.frechet[s.name] = frechet_distance(row_moments(pose, columns), ref.frames);
      js["frechet"] = number(f.frechet[s.name]);
      if (c.ground_truth) {
        const PoseAccuracy a = pose_accuracy(pose, *c.ground_truth, evaluated);
        f.accuracy[s.name] = a;
        js["l1"] = number(a.l1);
        js["pck_01"] = number(a.pck_01);
        js["pck_02"] = number(a.pck_02);
        js["pck"] = number(a.pck);
      }
      per_system[s.name] = js;
    }
    p["systems"] = per_system;
    pairs.push_back(p);
  }

  json report;
  report["options"] = {{"bootstrap_resamples", o.resamples},
                       {"seed", o.seed},
                       {"level", o.level},
                       {"masked_joints", o.masked_joints},
                       {"wrists", o.wrists},
                       {"fps", in.fps},
                       {"joints", in.joints}};
  json js = json::array();
  for (const auto& s : systems) js.push_back({{"name", s.name}, {"role", system_role_name(s.role)}});
  report["systems"] = js;
  report["metrics"] = names;
  report["pairs"] = pairs;
  json conditions = json::object();
  for (const TargetCondition cond : {TargetCondition::seen, TargetCondition::unseen}) {
    std::vector<std::size_t> members;
    bool gt = false;
    for (std::size_t i = 0; i < in.cases.size(); ++i)
      if (in.cases[i].condition == cond) members.push_back(i), gt |= in.cases[i].ground_truth.has_value();
    if (!members.empty()) conditions[condition_name(cond)] = group_json(members, figures, systems, o, gt);
  }
  report["conditions"] = conditions;
  std::map<std::string, std::vector<std::size_t>> by_target;
  for (std::size_t i = 0; i < in.cases.size(); ++i) by_target[in.cases[i].target_speaker].push_back(i);
  json per_target = json::object();
  for (const auto& [speaker, members] : by_target) {
    bool gt = false;
    for (std::size_t i : members) gt |= in.cases[i].ground_truth.has_value();
    json g = group_json(members, figures, systems, o, gt);
    json t;
    t["condition"] = condition_name(in.cases[members.front()].condition);
    for (auto& [k, v] : g.items()) t[k] = v;
    per_target[speaker] = t;
  }
  report["targets"] = per_target;
  return report;
}

}  // namespace zsm
