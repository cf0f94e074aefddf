#include "pipeline/evaluation_loader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/error.h"
#include "eval/content_features.h"
#include "eval/pose_layout.h"
#include "eval/target_condition.h"
#include "pose/pats_skeleton.h"
#include "storage/catalog.h"
#include "core/text_case.h"
#include "storage/header_csv.h"
#include "storage/pair_columns.h"
#include "storage/pats_h5.h"
#include "storage/pats_validation.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

Array2D<double> to_double(const Array2D<float>& a) {
  Array2D<double> out(a.rows, a.cols);
  std::copy(a.values.begin(), a.values.end(), out.values.begin());
  return out;
}

std::size_t mel_bins(const ModelConfig& c) { return static_cast<std::size_t>(c.mel_bins); }

// pose/normalize of a ground-truth file, the model's joint subset, its first `frames` rows.
Array2D<double> read_ground_truth(const std::string& path, const std::vector<int>& joints, std::size_t frames) {
  const PatsInterval iv = read_pats_interval(path, {"pose/normalize"});
  if (!iv.pose_normalize) throw InputError(path, "the ground-truth file has no pose/normalize");
  const auto& p = *iv.pose_normalize;
  if (p.rows < frames)
    throw InputError(path, "the ground truth has " + std::to_string(p.rows) + " frames, the source " + std::to_string(frames));
  if (p.cols != static_cast<std::size_t>(kPatsPoseColumns))
    throw InputError(path, "the ground truth's pose/normalize has " + std::to_string(p.cols) + " columns, expected " +
                               std::to_string(kPatsPoseColumns));
  // Its values, as ingest checks the corpus' own (a NaN would drop the pair from the means unsaid;
  // 1e300 would be its L1): over the frames compared.
  const std::size_t count = frames * p.cols;
  std::size_t first = 0;
  if (const std::size_t n = count_non_finite(p.values.data(), count, &first))
    throw InputError(path, non_finite_problem("pose/normalize", n, first, p.cols));
  std::size_t beyond = 0, first_beyond = 0;
  for (std::size_t i = 0; i < count; ++i)
    if (std::abs(p.values[i]) > std::numeric_limits<float>::max() && beyond++ == 0) first_beyond = i;
  if (beyond) throw InputError(path, beyond_float32_problem("pose/normalize", beyond, first_beyond, p.cols));
  return subset_from_pats_pose(p, joints, frames);
}

}  // namespace

std::map<std::pair<std::string, std::string>, std::string> read_ground_truth_index(const std::string& csv_path,
                                                                                  const std::string& root) {
  std::map<std::pair<std::string, std::string>, std::string> out;
  std::error_code ec;
  if (!fs::exists(csv_path, ec)) return out;
  const HeaderCsv csv = read_header_csv(csv_path, "cannot be read", "is empty: expected the header source_interval,target_speaker,file");
  const int s = csv.column({"source_interval"}), t = csv.column({"target_speaker"}), f = csv.column({"file"});
  if (s < 0 || t < 0 || f < 0)
    throw InputError(csv_path, "the counterfactuals file needs the columns source_interval, target_speaker and file");
  const auto need = static_cast<std::size_t>(std::max({s, t, f}));
  for (const auto& r : csv.records) {
    // A row that names no file would leave its pair without ground truth, unsaid.
    if (r.fields.size() <= need || trim_whitespace(r.field(f)).empty() || trim_whitespace(r.field(s)).empty() ||
        trim_whitespace(r.field(t)).empty())
      throw InputError(csv_path, "line " + std::to_string(r.line) + ": needs a source_interval, a target_speaker and a file");
    fs::path file = trim_whitespace(r.field(f));
    if (file.is_relative()) file = fs::path(root) / file;
    // Read as the pairs are (storage/pair_columns.h): a pandas-written 100001.0 is interval 100001.
    out[{pair_interval_id(r.field(s)), trim_whitespace(r.field(t))}] = file.string();
  }
  return out;
}

EvaluationLoad load_evaluation(const Catalog& catalog, const std::vector<EvaluationPairRow>& pairs,
                               const EvaluationLoadOptions& o) {
  EvaluationLoad load;
  load.inputs.joints = o.config.joints;
  load.inputs.fps = 15.0;
  load.inputs.window_frames = static_cast<std::size_t>(o.config.segment_frames);
  std::map<std::string, CatalogInterval> intervals;
  for (auto& iv : catalog.intervals()) intervals.emplace(iv.interval_id, std::move(iv));
  std::set<std::string> source_ids;
  for (const auto& p : pairs) source_ids.insert(p.source_interval);
  std::set<std::string> speakers;
  for (const auto& s : catalog.speakers()) speakers.insert(s);
  const std::size_t S = static_cast<std::size_t>(o.config.segment_frames);
  std::map<std::string, std::string> target_problem;

  const auto target_ready = [&](const std::string& speaker) -> std::string {
    if (load.target_features.count(speaker)) return "";
    if (const auto it = target_problem.find(speaker); it != target_problem.end()) return it->second;
    std::string problem;
    if (!speakers.count(speaker)) {
      problem = "no target speaker \"" + speaker + "\" in the catalog " + catalog.path();
    } else {
      // Its train-split segments (any split when it has none), never a pair's source interval;
      // non-overlapping within an interval; evenly picked down to the cap.
      std::vector<CatalogSegment> picked;
      std::set<std::string> left_as_sources;  // the speaker's intervals that are pairs' sources
      for (const std::vector<std::string>& splits : {std::vector<std::string>{"train"}, std::vector<std::string>{}}) {
        CatalogFilter filter;
        filter.speakers = {speaker};
        filter.splits = splits;
        filter.with_text = true;
        std::map<std::string, std::size_t> next_free;
        for (const auto& seg : catalog.segments(filter)) {
          if (source_ids.count(seg.interval_id)) {
            left_as_sources.insert(seg.interval_id);
            continue;
          }
          auto& free_from = next_free[seg.interval_id];
          if (seg.first_frame < free_from) continue;
          picked.push_back(seg);
          free_from = seg.first_frame + seg.length;
        }
        if (!picked.empty()) break;
      }
      if (picked.size() > o.max_target_segments && o.max_target_segments > 0) {
        std::vector<CatalogSegment> even;
        for (std::size_t k = 0; k < o.max_target_segments; ++k) even.push_back(picked[k * picked.size() / o.max_target_segments]);
        picked = std::move(even);
      }
      std::map<std::string, IntervalFeatures> files;
      std::set<std::string> unreadable;  // files read once, that did not read
      std::string first_unreadable;      // why, for the message when no segment reads
      std::vector<SpeakerSegment> segments;
      std::vector<IntervalFeatures> features;
      for (const auto& seg : picked) {
        if (unreadable.count(seg.path)) continue;
        try {
          auto it = files.find(seg.path);
          if (it == files.end()) it = files.emplace(seg.path, load_interval_features(catalog.resolve_path(seg.path), o.config)).first;
          if (seg.first_frame + S > it->second.frames()) continue;
          IntervalFeatures f = slice_frames(it->second, seg.first_frame, S);
          f.interval_id = seg.interval_id;
          f.speaker = speaker;
          f.split = seg.split;
          segments.push_back({seg.interval_id + "@" + std::to_string(seg.first_frame), to_double(f.pose),
                              content_features(f.text, f.mel, mel_bins(o.config), 0, S)});
          features.push_back(std::move(f));
        } catch (const InputError& e) {
          unreadable.insert(seg.path);  // an unreadable file: the speaker's other segments serve
          if (first_unreadable.empty()) first_unreadable = e.what();
          continue;
        }
      }
      if (segments.empty() && picked.empty() && !left_as_sources.empty())
        problem = "target speaker \"" + speaker + "\" has no segment with text to be its reference: its " +
                  counted(left_as_sources.size(), "interval") + " with text " + (left_as_sources.size() == 1 ? "is" : "are") +
                  " the source of a pair in the pairs file (a target's reference is never a source); give it other intervals, "
                  "or leave those pairs to another run";
      else if (segments.empty())
        problem = "target speaker \"" + speaker + "\" has no readable segment with text in the catalog" +
                  (first_unreadable.empty() ? std::string()
                                            : " (" + std::to_string(unreadable.size()) + " of its files did not read; the first: " +
                                                  first_unreadable + ")");
      else {
        load.inputs.speaker_segments[speaker] = std::move(segments);
        load.target_features[speaker] = std::move(features);
      }
    }
    if (!problem.empty()) target_problem[speaker] = problem;
    return problem;
  };

  std::vector<std::string> case_sources;
  for (const auto& p : pairs) {
    const std::string where = "pair (" + p.source_interval + ", " + p.target_speaker + ")";
    const auto fail = [&](const std::string& why) { load.failures.push_back(where + ": " + why); };
    const auto it = intervals.find(p.source_interval);
    if (it == intervals.end()) {
      fail("no source interval \"" + p.source_interval + "\" in the catalog " + catalog.path() +
           " (list them with `zsm-pipeline catalog intervals`)");
      continue;
    }
    const CatalogInterval& iv = it->second;
    if (o.training_speakers.count(iv.speaker) && (iv.split == "train" || iv.split == "dev")) {
      fail("the source interval is in the " + iv.split + " split of " + iv.speaker +
           ", a speaker the model was trained on: evaluation sources must be test intervals, never training material");
      continue;
    }
    if (iv.speaker == p.target_speaker) {
      fail("the source's own speaker is the target: no style transfer to measure");
      continue;
    }
    std::optional<TargetCondition> cond = p.condition;
    if (!cond) {
      const auto c = o.conditions.find(p.target_speaker);
      if (c != o.conditions.end()) cond = parse_condition(c->second);
    }
    if (!cond) {
      fail("no condition for target " + p.target_speaker +
           ": give a condition column (seen|unseen) or a speakers manifest that lists the speaker");
      continue;
    }
    // Seen means trained on: a condition that says otherwise would file the pair under the wrong group.
    if (const bool trained = o.training_speakers.count(p.target_speaker) != 0;
        !o.training_speakers.empty() && (*cond == TargetCondition::seen) != trained) {
      fail(std::string("the condition says ") + condition_name(*cond) + ", but the model was " + (trained ? "" : "not ") +
           "trained on " + p.target_speaker + " (seen means trained on): correct the pairs file or the speakers manifest");
      continue;
    }
    if (const std::string problem = target_ready(p.target_speaker); !problem.empty()) {
      fail(problem);
      continue;
    }
    auto src = load.sources.find(p.source_interval);
    if (src == load.sources.end()) {
      try {
        IntervalFeatures f = load_interval_features(catalog.resolve_path(iv.path), o.config);
        f.interval_id = iv.interval_id;
        f.speaker = iv.speaker;
        f.split = iv.split;
        src = load.sources.emplace(p.source_interval, std::move(f)).first;
      } catch (const InputError& e) {
        fail(std::string("cannot read the source: ") + e.what());
        continue;
      }
    }
    const IntervalFeatures& f = src->second;
    if (f.frames() < 2) {
      fail("the source has fewer than 2 frames with text");
      continue;
    }
    EvaluationCase c;
    c.source_interval = p.source_interval;
    c.source_speaker = iv.speaker;
    c.target_speaker = p.target_speaker;
    c.condition = *cond;
    c.source_pose = to_double(f.pose);
    c.source_content = content_feature_windows(f.text, f.mel, mel_bins(o.config), load.inputs.window_frames);
    if (const auto gt = o.ground_truth_files.find({p.source_interval, p.target_speaker}); gt != o.ground_truth_files.end()) {
      try {
        c.ground_truth = read_ground_truth(gt->second, o.config.joints, f.frames());
      } catch (const InputError& e) {
        fail(std::string("cannot read its ground truth: ") + e.what());
        continue;
      }
    }
    load.inputs.cases.push_back(std::move(c));
    case_sources.push_back(p.source_interval);
  }
  for (const auto& id : case_sources) load.source_features.push_back(&load.sources.at(id));
  return load;
}

}  // namespace zsm
