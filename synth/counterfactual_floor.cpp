#include "synth/counterfactual_floor.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/error.h"
#include "eval/pose_accuracy.h"
#include "eval/pose_layout.h"
#include "pose/pats_skeleton.h"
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
  if (const auto v = parse_finite_double(text)) return *v;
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
    if (r[4] != "0" && r[4] != "1")
      throw InputError(path.string(), "line " + std::to_string(t.lines[i]) + ": stressed is \"" + r[4] + "\", expected 0 or 1");
    w.stressed = r[4] == "1";
    w.energy = number_at(path, t.lines[i], r[5]);
    out[r[0]].push_back(w);
  }
  return out;
}

std::uint64_t attribute_u64(const PatsInterval& iv, const std::string& path, const std::string& key) {
  const auto it = iv.attributes.find(key);
  if (it == iv.attributes.end()) throw InputError(path, "no attribute " + key + " (not written by synth-corpus)");
  const std::string& text = it->second;
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size())
    throw InputError(path, "attribute " + key + " is not an unsigned integer: \"" + text + "\"");
  return v;
}

// pose/normalize of a file, checked: present, 104 columns, at least `frames` rows, finite.
const Array2D<double>& checked_pose(const PatsInterval& iv, const std::string& path, std::size_t frames) {
  if (!iv.pose_normalize) throw InputError(path, "no pose/normalize");
  const auto& p = *iv.pose_normalize;
  if (p.cols != static_cast<std::size_t>(kPatsPoseColumns))
    throw InputError(path, "pose/normalize has " + std::to_string(p.cols) + " columns, expected " + std::to_string(kPatsPoseColumns));
  if (p.rows < frames)
    throw InputError(path, "pose/normalize has " + std::to_string(p.rows) + " frames, the source " + std::to_string(frames));
  for (double v : p.values)
    if (!std::isfinite(v)) throw InputError(path, "pose/normalize holds a non-finite value (NaN or infinity)");
  return p;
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
  const std::string params_path = (root / kStyleParamsFile).string(), pairs_path = (root / kCounterfactualsFile).string(),
                    words_path = (root / kWordTimingsManifest).string();
  const Table params = read_table(params_path, {"speaker", "condition"});
  const Table pairs = read_table(pairs_path, {"source_interval", "source_speaker", "target_speaker", "condition", "file"});
  const auto words = read_word_timings(words_path);
  const auto evaluated = joint_positions_except(o.joints, o.masked_joints);
  const auto columns = xy_columns(evaluated, o.joints.size());
  int unseen = 0;
  for (const auto& p : params.rows) unseen += p[1] == "unseen";

  CounterfactualFloor out;
  // The speakers, from the first source whose corpus_seed gives style_params.csv's names.
  std::vector<SpeakerStyle> styles;
  std::uint64_t styles_seed = 0;
  for (std::size_t i = 0; i < pairs.rows.size(); ++i) {
    const auto& r = pairs.rows[i];
    const std::string source_path = (root / "processed" / r[1] / (r[0] + ".h5")).string();
    const std::string truth_path = (root / r[4]).string();
    try {
      const PatsInterval source = read_pats_interval(source_path, {"pose/normalize"});
      const std::size_t T = source.pose_normalize ? source.pose_normalize->rows : 0;
      const Array2D<double>& source_pose = checked_pose(source, source_path, T);
      const std::uint64_t seed = attribute_u64(source, source_path, "corpus_seed");
      if (styles.empty()) {
        auto drawn = sample_speaker_styles(static_cast<int>(params.rows.size()), unseen, seed);
        for (std::size_t s = 0; s < drawn.size(); ++s)
          if (drawn[s].name != params.rows[s][0])
            throw InputError(source_path, "its corpus_seed " + std::to_string(seed) + " does not give the speakers of " + params_path +
                                              " (speaker " + std::to_string(s + 1) + " is " + params.rows[s][0] + " there, " +
                                              drawn[s].name + " for this seed)");
        styles = std::move(drawn);
        styles_seed = seed;
      } else if (seed != styles_seed) {
        throw InputError(source_path, "its corpus_seed " + std::to_string(seed) + " is not the other files' " + std::to_string(styles_seed));
      }
      const SpeakerStyle* style = nullptr;
      for (const auto& s : styles)
        if (s.name == r[2]) style = &s;
      if (!style) throw InputError(pairs_path, "line " + std::to_string(pairs.lines[i]) + ": target speaker " + r[2] + " is not in " + params_path);
      const auto w = words.find(r[0]);
      if (w == words.end()) throw InputError(words_path, "no words of interval " + r[0]);
      const PatsInterval truth_file = read_pats_interval(truth_path, {"pose/normalize"});
      const auto subset = [&](const Array2D<double>& pats) { return subset_from_pats_pose(pats, o.joints, T); };
      const Array2D<double> truth = subset(checked_pose(truth_file, truth_path, T));

      ContentTimeline timeline;
      timeline.content_seed = attribute_u64(source, source_path, "content_seed");
      timeline.frames = T;
      timeline.words = w->second;
      FloorPair p{r[0], r[1], r[2], r[3], T, 0, {}};
      p.reproduction_l1 = pose_l1(subset(normalize_pats_pose(synthesize_gestures(timeline, *style).data)), truth, evaluated);
      if (!(p.reproduction_l1 <= kReproductionTolerancePx)) {
        std::ostringstream msg;
        msg << "the source's own draws do not reproduce this counterfactual (L1 " << p.reproduction_l1
            << " px): not written by this version of synth-corpus, or the manifests do not match it";
        throw InputError(truth_path, msg.str());
      }
      std::vector<Array2D<double>> redraws;
      for (int k = 1; k <= o.draws; ++k) redraws.push_back(subset(redrawn_pose(timeline, *style, static_cast<std::uint64_t>(k))));
      const Array2D<double> floor = per_entry_median(redraws);
      p.figures.floor_l1 = pose_l1(floor, truth, evaluated);
      const std::size_t sampled = std::min<std::size_t>(kSampledRedraws, redraws.size());
      for (std::size_t k = 0; k < sampled; ++k) p.figures.redraw_l1 += pose_l1(redraws[k], truth, evaluated) / static_cast<double>(sampled);
      p.figures.source_l1 = pose_l1(subset(source_pose), truth, evaluated);
      const double truth_speed = mean_speed(truth, columns);
      p.figures.floor_speed_ratio = truth_speed > 0 ? mean_speed(floor, columns) / truth_speed : 0.0;
      out.pairs.push_back(p);
    } catch (const Error& e) {
      out.failures.push_back("pair (" + r[0] + ", " + r[2] + "): " + e.what());
    }
  }

  std::map<std::string, std::size_t> condition_at;
  for (const auto& p : out.pairs) {
    const auto [it, added] = condition_at.try_emplace(p.condition, out.conditions.size());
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
