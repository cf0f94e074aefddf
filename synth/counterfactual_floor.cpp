#include "synth/counterfactual_floor.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/error.h"
#include "eval/pose_accuracy.h"
#include "eval/pose_layout.h"
#include "pose/pose_normalization.h"
#include "storage/header_csv.h"
#include "storage/pats_h5.h"
#include "synth/content_timeline.h"
#include "synth/gesture_synthesis.h"
#include "synth/redrawn_gestures.h"
#include "synth/sentence_grammar.h"
#include "synth/speaker_style.h"
#include "synth/synthetic_corpus.h"

namespace zsm::synth {
namespace {

namespace fs = std::filesystem;

constexpr double kReproductionTolerancePx = 0.01;
constexpr int kSampledRedraws = 8;  // single redraws averaged for redraw_l1

// The columns asked for, by name, of every row of a CSV with a header.
struct Table {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> lines;
};

Table read_table(const fs::path& path, const std::vector<std::string>& columns) {
  const HeaderCsv csv = read_header_csv(path.string(), "cannot open it (is this a synth-corpus folder?)", "empty file, expected a header row");
  std::vector<int> at;
  for (const auto& c : columns) {
    at.push_back(csv.column({c.c_str()}));
    if (at.back() < 0) throw InputError(path.string(), "the header has no column " + c);
  }
  Table t;
  for (const auto& r : csv.records) {
    if (r.fields.size() < csv.header.size()) throw InputError(path.string(), "line " + std::to_string(r.line) + " has too few fields");
    std::vector<std::string> row;
    for (int k : at) row.push_back(r.field(k));
    t.rows.push_back(std::move(row));
    t.lines.push_back(r.line);
  }
  return t;
}

double number_at(const fs::path& path, std::size_t line, const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw InputError(path.string(), "line " + std::to_string(line) + ": \"" + text + "\" is not a number");
}

std::map<std::string, std::vector<TimedWord>> read_word_timings(const fs::path& path) {
  const Table t = read_table(path, {"interval_id", "word", "start", "end", "stressed", "energy"});
  std::map<std::string, std::vector<TimedWord>> out;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& r = t.rows[i];
    TimedWord w;
    w.vocabulary_index = vocabulary_index(r[1]);
    if (w.vocabulary_index < 0)
      throw InputError(path.string(), "line " + std::to_string(t.lines[i]) + ": \"" + r[1] + "\" is not a word of the generator's vocabulary");
    const auto& v = vocabulary()[static_cast<std::size_t>(w.vocabulary_index)];
    w.word_class = v.word_class;
    w.number_value = v.number_value;
    w.start_s = number_at(path, t.lines[i], r[2]);
    w.end_s = number_at(path, t.lines[i], r[3]);
    w.stressed = r[4] == "1";
    w.energy = number_at(path, t.lines[i], r[5]);
    out[r[0]].push_back(w);
  }
  return out;
}

std::uint64_t attribute_u64(const PatsInterval& iv, const std::string& path, const std::string& key) {
  const auto it = iv.attributes.find(key);
  if (it == iv.attributes.end()) throw InputError(path, "no attribute " + key + " (not written by synth-corpus)");
  try {
    return std::stoull(it->second);
  } catch (const std::exception&) {
    throw InputError(path, "attribute " + key + " is not a number: " + it->second);
  }
}

double mean_speed(const Array2D<double>& pose, const std::vector<std::size_t>& columns) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t t = 1; t < pose.rows; ++t)
    for (std::size_t c : columns) {
      sum += std::abs(pose.at(t, c) - pose.at(t - 1, c));
      ++n;
    }
  return n ? sum / static_cast<double>(n) : 0.0;
}

}  // namespace

CounterfactualFloor counterfactual_floor(const std::string& corpus_root, const CounterfactualFloorOptions& o) {
  if (o.draws < 1) throw Error("counterfactual floor: draws must be >= 1");
  const fs::path root(corpus_root);
  const fs::path params_path = root / kStyleParamsFile;
  const Table params = read_table(params_path, {"speaker", "condition"});
  const Table pairs = read_table(root / kCounterfactualsFile, {"source_interval", "source_speaker", "target_speaker", "condition", "file"});
  const auto words = read_word_timings(root / kWordTimingsManifest);
  const auto evaluated = joint_positions_except(o.joints, o.masked_joints);
  const auto columns = xy_columns(evaluated, o.joints.size());

  CounterfactualFloor out;
  std::vector<SpeakerStyle> styles;  // from the corpus seed, once the first source file gives it
  std::map<std::string, std::size_t> condition_at;
  for (const auto& r : pairs.rows) {
    const std::string source_path = (root / "processed" / r[1] / (r[0] + ".h5")).string();
    const std::string truth_path = (root / r[4]).string();
    try {
      const PatsInterval source = read_pats_interval(source_path, {"pose/normalize"});
      if (!source.pose_normalize) throw InputError(source_path, "no pose/normalize");
      if (styles.empty()) {
        int unseen = 0;
        for (const auto& p : params.rows) unseen += p[1] == "unseen";
        styles = sample_speaker_styles(static_cast<int>(params.rows.size()), unseen, attribute_u64(source, source_path, "corpus_seed"));
        for (std::size_t s = 0; s < styles.size(); ++s)
          if (styles[s].name != params.rows[s][0])
            throw InputError(params_path.string(), "speaker " + params.rows[s][0] + " is not the generator's speaker " +
                                                      std::to_string(s + 1) + " for this corpus seed (" + styles[s].name + ")");
      }
      const SpeakerStyle* style = nullptr;
      for (const auto& s : styles)
        if (s.name == r[2]) style = &s;
      if (!style) throw InputError((root / kCounterfactualsFile).string(), "target speaker " + r[2] + " is not in " + kStyleParamsFile);
      const PatsInterval truth_file = read_pats_interval(truth_path, {"pose/normalize"});
      if (!truth_file.pose_normalize) throw InputError(truth_path, "no pose/normalize");

      ContentTimeline timeline;
      timeline.content_seed = attribute_u64(source, source_path, "content_seed");
      timeline.frames = source.pose_normalize->rows;
      if (const auto w = words.find(r[0]); w != words.end()) timeline.words = w->second;
      const std::size_t T = timeline.frames;
      const auto subset = [&](const Array2D<double>& pats) { return subset_from_pats_pose(pats, o.joints, T); };
      const Array2D<double> truth = subset(*truth_file.pose_normalize);

      FloorPair p{r[0], r[1], r[2], r[3], T, 0, {}};
      p.reproduction_l1 = pose_l1(subset(normalize_pats_pose(synthesize_gestures(timeline, *style).data)), truth, evaluated);
      if (!(p.reproduction_l1 <= kReproductionTolerancePx)) {
        std::ostringstream msg;
        msg << "the source's own draws do not reproduce this counterfactual (L1 " << p.reproduction_l1
            << " px): not written by this version of synth-corpus, or the manifests do not match it";
        throw InputError(truth_path, msg.str());
      }
      const Array2D<double> floor = subset(median_of_redraws(timeline, *style, o.draws));
      p.figures.floor_l1 = pose_l1(floor, truth, evaluated);
      const int sampled = std::min(kSampledRedraws, o.draws);
      for (int k = 1; k <= sampled; ++k)
        p.figures.redraw_l1 += pose_l1(subset(redrawn_pose(timeline, *style, static_cast<std::uint64_t>(k))), truth, evaluated) / sampled;
      p.figures.source_l1 = pose_l1(subset(*source.pose_normalize), truth, evaluated);
      const double truth_speed = mean_speed(truth, columns);
      p.figures.floor_speed_ratio = truth_speed > 0 ? mean_speed(floor, columns) / truth_speed : 0.0;
      out.pairs.push_back(p);
    } catch (const InputError& e) {
      if (e.path() == params_path.string()) throw;  // the speakers are not the generator's: no pair can be right
      out.failures.push_back(std::string("pair (") + r[0] + ", " + r[2] + "): " + e.what());
      continue;
    } catch (const Error& e) {
      out.failures.push_back(std::string("pair (") + r[0] + ", " + r[2] + "): " + e.what());
      continue;
    }
    const auto& p = out.pairs.back();
    auto [it, added] = condition_at.try_emplace(p.condition, out.conditions.size());
    if (added) out.conditions.push_back({p.condition, 0, {}});
    auto& c = out.conditions[it->second];
    ++c.pairs;
    c.mean.source_l1 += p.figures.source_l1;
    c.mean.redraw_l1 += p.figures.redraw_l1;
    c.mean.floor_l1 += p.figures.floor_l1;
    c.mean.floor_speed_ratio += p.figures.floor_speed_ratio;
  }
  for (auto& c : out.conditions) {
    const auto n = static_cast<double>(c.pairs);
    c.mean = {c.mean.source_l1 / n, c.mean.redraw_l1 / n, c.mean.floor_l1 / n, c.mean.floor_speed_ratio / n};
  }
  return out;
}

}  // namespace zsm::synth
