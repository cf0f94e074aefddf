#include "pipeline/study_kit.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <tuple>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/log.h"
#include "core/removal_on_interrupt.h"
#include "media/video_encoder.h"
#include "model/zsmstm_runner.h"
#include "pipeline/render_graph.h"
#include "pipeline/synthesis_graph.h"
#include "render/overlay_plan.h"
#include "render/pose_track.h"
#include "storage/catalog.h"
#include "study/skeleton_svg.h"
#include "study/study_design.h"
#include "study/study_page.h"

namespace zsm {
namespace {

// ": <first>; <second>; ..." of every problem (at most 20, then how many more): why no pair could be made.
std::string all_problems_text(const std::vector<std::string>& problems) {
  if (problems.empty()) return "";
  std::string out = ": ";
  const std::size_t shown = std::min<std::size_t>(problems.size(), 20);
  for (std::size_t i = 0; i < shown; ++i) out += (i ? "; " : "") + problems[i];
  if (shown < problems.size()) out += "; and " + std::to_string(problems.size() - shown) + " more";
  return out;
}


namespace fs = std::filesystem;

std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '_') ? c : '_';
  return out;
}

// The training picture: the Reference's skeleton at its middle frame (the first complete frame
// from there on).
std::string training_picture(const std::string& pose_path) {
  const PoseTrack track = load_pose_track(pose_path);
  const std::vector<int> joints = track_joints(track, false);
  for (std::size_t k = 0; k < track.frames(); ++k) {
    const std::size_t row = (track.frames() / 2 + k) % track.frames();
    std::vector<double> frame(track.absolute.cols);
    for (std::size_t c = 0; c < frame.size(); ++c) frame[c] = track.absolute.at(row, c);
    bool complete = true;
    for (int j : joints) complete = complete && std::isfinite(frame[static_cast<std::size_t>(pats_x_column(j))]);
    if (complete) return skeleton_svg(frame, joints);
  }
  return "";
}

// The transfer file of a pair: <out>/poses/<source>__<target>.h5.
fs::path transfer_path(const fs::path& out, const std::string& source_id, const std::string& target_speaker) {
  return out / "poses" / (slug(source_id) + "__" + slug(target_speaker) + ".h5");
}

// Where a run's transfers wait until its design is checked against an earlier key.
fs::path pending_transfers(const fs::path& out) { return out / "poses" / ".pending"; }

// The files a kit in `out` may have written: those its key.csv names, and those kit-files.txt
// lists (written before a run synthesises and renders, removed when it is done: a killed run leaves
// it, with what it may have written). Only videos in kit/videos/ and transfers in poses/ count,
// never a path out of them; a key.csv that is not a study's key is refused, never replaced.
struct KitFiles {
  std::set<fs::path> videos, transfers;  // lexically normal
};

fs::path tracked_files_path(const fs::path& out) { return out / "kit-files.txt"; }

void add_kit_file(KitFiles& k, const fs::path& out, const fs::path& file) {
  const fs::path p = file.lexically_normal();
  if (p.parent_path() == (out / "kit" / "videos").lexically_normal() && p.extension() == ".mp4") k.videos.insert(p);
  if (p.parent_path() == (out / "poses").lexically_normal() && p.extension() == ".h5") k.transfers.insert(p);
}

bool file_exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

// `earlier_key` gets the stimuli of the key.csv there (none without one).
KitFiles earlier_kit_files(const fs::path& out, std::vector<StudyStimulus>& earlier_key) {
  KitFiles k;
  earlier_key.clear();
  if (const fs::path key = out / "key.csv"; file_exists(key)) {
    std::vector<StudyStimulus>& stimuli = earlier_key;
    try {
      stimuli = read_study_key(key.string());
    } catch (const std::exception& e) {
      throw InputError(key.string(), std::string("is not a study's key (") + e.what() +
                                         "), and a study writes its key there: give another --out, or move the file");
    }
    for (const auto& s : stimuli) {
      for (const std::string* v : {&s.a_video, &s.b_video, &s.reference_video, &s.triplet_video}) add_kit_file(k, out, out / "kit" / *v);
      if (!s.attention) add_kit_file(k, out, transfer_path(out, s.pair_info.source_id, s.pair_info.target_speaker));
    }
  }
  std::ifstream tracked(tracked_files_path(out));
  for (std::string line; std::getline(tracked, line);)
    if (!line.empty()) add_kit_file(k, out, out / line);
  return k;
}

// kit-files.txt := `files` (paths relative to `out`), written whole or not at all.
void write_tracked_files(const fs::path& out, const KitFiles& files) {
  const fs::path path = tracked_files_path(out), tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    for (const auto* set : {&files.videos, &files.transfers})
      for (const auto& p : *set) f << p.lexically_relative(out.lexically_normal()).generic_string() << "\n";
    if (!f) throw Error("cannot write " + tmp.string());
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw Error("cannot write " + path.string() + ": " + ec.message());
}

void remove_file(const fs::path& p, const std::string& why) {
  std::error_code ec;
  fs::remove(p, ec);
  if (ec) throw Error("cannot remove " + p.string() + " (" + why + "): " + ec.message());
}

// Whether a key with `stimuli` is the key of `design`: the same stimuli in the same order, each with
// the same pair, Reference and model side (what scoring the answers depends on).
bool same_key(const std::vector<StudyStimulus>& stimuli, const StudyDesign& design) {
  const auto fields = [](const StudyStimulus& s) {
    return std::tuple(s.id, s.session, s.position, s.attention, s.model_side, s.pair_info.source_id, s.pair_info.target_speaker,
                      s.pair_info.reference_id, s.pair_info.condition);
  };
  return std::equal(stimuli.begin(), stimuli.end(), design.stimuli.begin(), design.stimuli.end(),
                    [&](const StudyStimulus& a, const StudyStimulus& b) { return fields(a) == fields(b); });
}

// Answers may already have been collected with the key in `out`: a kit of another design (another
// seed, other pairs, a pair that failed this time) is not written over it unless asked.
void refuse_another_design(const fs::path& out, const std::vector<StudyStimulus>& earlier_key, const StudyDesign& design,
                           bool replace_key, const std::string& why) {
  if (earlier_key.empty() || replace_key || same_key(earlier_key, design)) return;
  throw InputError((out / "key.csv").string(),
                   "holds a study of another design (" + why + "): answers collected with it would be scored against the wrong " +
                       "sides. Give another --out, or --replace-key to make this design and retire that key");
}

// Removes the files of `earlier` that are not in `keep` and exist; returns how many.
std::size_t remove_earlier_files(const std::set<fs::path>& earlier, const std::set<fs::path>& keep) {
  std::size_t removed = 0;
  for (const auto& p : earlier) {
    std::error_code ec;
    if (keep.count(p) || !fs::is_regular_file(fs::symlink_status(p, ec))) continue;
    remove_file(p, "an earlier kit's, which this one does not use");
    ++removed;
  }
  return removed;
}

}  // namespace

std::string interval_audio_path(const std::string& corpus_root, const std::string& speaker, const std::string& interval_id) {
  const fs::path folder = fs::path(corpus_root) / "raw" / (speaker + "_cropped");
  for (const char* ext : {".mp3", ".wav", ".m4a", ".mp4"}) {
    const fs::path p = folder / (interval_id + ext);
    if (fs::is_regular_file(p)) return p.string();
  }
  return "";
}

std::string pick_reference_interval(const std::vector<CatalogInterval>& intervals, const std::string& target_speaker,
                                    const std::string& source_id, std::size_t source_frames) {
  const CatalogInterval* best = nullptr;
  auto distance = [&](const CatalogInterval& iv) { return iv.frames > source_frames ? iv.frames - source_frames : source_frames - iv.frames; };
  for (const auto& iv : intervals) {
    if (iv.speaker != target_speaker || iv.interval_id == source_id || !iv.has_pose) continue;
    if (!best || distance(iv) < distance(*best) || (distance(iv) == distance(*best) && iv.interval_id < best->interval_id)) best = &iv;
  }
  return best ? best->interval_id : "";
}

StudyKitReport build_study_kit(const ZsmstmRunner& runner, const Catalog& catalog, const SynthesisStyleFn& style,
                               const std::vector<StudyPairRow>& pairs, const StudyKitOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  StudyKitReport report;
  const fs::path out(o.out);
  const std::vector<CatalogInterval> all = catalog.intervals();
  std::map<std::string, const CatalogInterval*> by_id;
  for (const auto& iv : all) by_id[iv.interval_id] = &iv;
  const std::string root = catalog.corpus_root();

  // The speakers the model trained on (their train and dev intervals were its training material).
  const std::set<std::string> trained_on = training_speakers(runner.info());

  // 1. The transfers.
  std::vector<SynthesisJob> jobs;
  std::vector<StudyPair> wanted;
  for (const auto& row : pairs) {
    const std::string where = "pair on line " + std::to_string(row.line) + " (" + row.source_id + " in the style of " + row.target_speaker + "): ";
    const auto src = by_id.find(row.source_id);
    if (src == by_id.end()) {
      report.problems.push_back(where + "no interval " + row.source_id + " in the catalog");
      continue;
    }
    // Animation A and B would both be the source speaker's own style: no transfer for a participant to judge.
    if (src->second->speaker == row.target_speaker) {
      report.problems.push_back(where + "the source's own speaker is the target: no style transfer to judge");
      continue;
    }
    std::string reference = row.reference_id;
    if (reference.empty()) reference = pick_reference_interval(all, row.target_speaker, row.source_id, src->second->frames);
    const auto ref = by_id.find(reference);
    if (reference.empty() || ref == by_id.end()) {
      report.problems.push_back(where + (reference.empty() ? "the catalog has no interval of " + row.target_speaker + " to show as the Reference"
                                                           : "no Reference interval " + reference + " in the catalog"));
      continue;
    }
    if (ref->second->speaker != row.target_speaker) {
      report.problems.push_back(where + "the Reference " + reference + " is " + ref->second->speaker + "'s, not the target speaker's");
      continue;
    }
    // Not refused (a pilot may want it), but no test of the model: evaluate refuses such sources.
    if (trained_on.count(src->second->speaker) && (src->second->split == "train" || src->second->split == "dev"))
      report.notes.push_back(where + "the source is in the " + src->second->split + " split of " + src->second->speaker +
                             ", whose gestures the model trained on: a study's sources should be test intervals");
    SynthesisJob job;
    job.index = jobs.size();
    job.source_id = row.source_id;
    job.source_speaker = src->second->speaker;
    job.source_path = catalog.resolve_path(src->second->path);
    job.source_frames = src->second->frames;
    job.style_spec = row.target_speaker;
    // Written aside first (see below), into poses/ once the design is known to be this folder's.
    job.out_path = (pending_transfers(out) / transfer_path(out, row.source_id, row.target_speaker).filename()).string();
    jobs.push_back(job);
    wanted.push_back({row.source_id, src->second->speaker, row.target_speaker, reference, row.condition});
  }
  if (jobs.empty()) throw InputError(o.out, "no pair of the study could be made" + all_problems_text(report.problems));
  // What an earlier kit here wrote (refusing a key.csv that is not a study's before anything is
  // written), and what this run may write, tracked before it writes.
  std::vector<StudyStimulus> earlier_key;
  KitFiles tracked = earlier_kit_files(out, earlier_key);
  // Refused before anything is written, unless the earlier key is this design of its own pairs, a
  // part of this run's (a rerun after pairs failed): whether they fail again decides after the
  // synthesis, below.
  if (!earlier_key.empty() && !o.replace_key) {
    std::set<std::pair<std::string, std::string>> in_key;
    for (const auto& s : earlier_key) in_key.emplace(s.pair_info.source_id, s.pair_info.target_speaker);
    std::vector<StudyPair> part;
    for (const auto& p : wanted)
      if (in_key.count({p.source_id, p.target_speaker})) part.push_back(p);
    if (part.empty() || !same_key(earlier_key, design_study(part, o.per_session, o.seed)))
      refuse_another_design(out, earlier_key, design_study(wanted, o.per_session, o.seed), false, "other pairs, seed or sessions");
  }
  // The transfers go to poses/.pending/ first: a run refused after the synthesis (its design is not
  // the earlier key's) leaves the earlier kit's transfers as they were.
  std::error_code pending_ec;
  fs::remove_all(pending_transfers(out), pending_ec);  // a killed run's
  fs::create_directories(pending_transfers(out));
  struct PendingCleanup {
    fs::path dir;
    ~PendingCleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } pending_cleanup{pending_transfers(out)};
  fs::create_directories(out / "kit" / "videos");
  SynthesisGraphOptions so;
  so.progress = o.progress;
  const SynthesisReport synthesized = run_synthesis_graph(runner, jobs, style, so);
  std::vector<StudyPair> kept;
  std::vector<std::string> transfer_paths;
  for (const auto& outcome : synthesized.outcomes) {
    if (!outcome.ok) {
      report.problems.push_back("pair " + outcome.job.source_id + " in the style of " + outcome.job.style_spec + ": " +
                                synthesis_stage_name(outcome.failed) + ": " + outcome.reason);
      continue;
    }
    if (!outcome.note.empty()) report.notes.push_back(outcome.job.source_id + ": " + outcome.note);
    kept.push_back(wanted[outcome.job.index]);
    transfer_paths.push_back(outcome.job.out_path);  // in poses/.pending/ until the design is checked
  }
  if (kept.empty()) throw InputError(o.out, "no pair of the study could be made" + all_problems_text(report.problems));

  // 2. The design and the key.
  const std::size_t n = kept.size();
  report.design = design_study(kept, o.per_session, o.seed);
  refuse_another_design(out, earlier_key, report.design, o.replace_key,
                        "other pairs than this run made, another seed or other sessions" +
                            (report.problems.empty() ? std::string() : "; this run: " + report.problems.back()));
  // This folder's design: the transfers move into poses/, tracked before they do.
  const std::vector<std::string> pending_paths = transfer_paths;
  for (auto& t : transfer_paths) {
    t = (out / "poses" / fs::path(t).filename()).string();
    add_kit_file(tracked, out, t);
  }
  write_tracked_files(out, tracked);
  for (std::size_t i = 0; i < pending_paths.size(); ++i) {
    std::error_code ec;
    fs::rename(pending_paths[i], transfer_paths[i], ec);
    if (ec) throw Error("cannot move " + pending_paths[i] + " to " + transfer_paths[i] + ": " + ec.message());
  }

  KitFiles kept_files;  // this kit's: its pairs' transfers and its videos
  for (const auto& t : transfer_paths) add_kit_file(kept_files, out, t);
  for (const auto& s : report.design.stimuli)
    for (const std::string* v : {&s.a_video, &s.b_video, &s.reference_video, &s.triplet_video}) add_kit_file(kept_files, out, out / "kit" / *v);
  tracked.videos.insert(kept_files.videos.begin(), kept_files.videos.end());
  write_tracked_files(out, tracked);
  // The earlier key and page go before the videos change: a run killed while rendering leaves no
  // key or page that would pass its videos off as a finished kit (kit-files.txt says what to clean).
  remove_file(out / "key.csv", "the earlier kit's key");
  for (const char* page_file : {"index.html", "stimuli.js"}) remove_file(out / "kit" / page_file, "the earlier kit's page");

  // 3. The videos.
  auto pose_path = [&](const std::string& id) { return catalog.resolve_path(by_id.at(id)->path); };
  auto render = [&](std::vector<std::string> poses, std::vector<std::string> labels, const std::string& audio, bool side_by_side,
                    const std::string& video) {
    RenderOptions r;
    r.poses = std::move(poses);
    r.labels = std::move(labels);
    r.canvas = o.canvas;
    r.audio = audio;
    r.layout = side_by_side ? RenderLayout::kSideBySide : RenderLayout::kOverlay;
    // The triplet's panels are fitted each as its own video is: the Reference is another recording's.
    r.canvas_fit = side_by_side ? PoseFit::kBoxPerPanel : PoseFit::kBox;
    r.blind = true;
    r.out = (out / "kit" / video).string();
    r.jobs = o.jobs;
    r.progress = o.progress;
    // A Ctrl-C or a kill mid-render leaves no videos/X.mp4.tmp behind (as `render`'s own).
    const RemovalOnInterrupt partial_video(Mp4Writer::partial_path(r.out));
    run_render(r);
    ++report.videos;
  };
  for (const auto& s : report.design.stimuli) {
    if (s.attention) continue;  // reuses the videos of its pair
    const StudyPair& p = s.pair_info;
    const std::string transfer = transfer_paths[s.pair], source = pose_path(p.source_id), reference = pose_path(p.reference_id);
    const std::string source_audio = interval_audio_path(root, p.source_speaker, p.source_id);
    const std::string reference_audio = interval_audio_path(root, p.target_speaker, p.reference_id);
    // A stimulus without its speech cannot be judged for speech-driven gesture: a problem (the
    // videos are still made, silent), not a note.
    const auto no_audio = [&](const std::string& speaker, const std::string& id, const std::string& what) {
      report.problems.push_back(s.id + ": no audio file of " + id + " (" + root + "/raw/" + speaker + "_cropped/" + id +
                                ".mp3, .wav, .m4a or .mp4; the raw ingest writes the .m4a): " + what + " silent");
    };
    if (source_audio.empty()) no_audio(p.source_speaker, p.source_id, "A and B are");
    if (reference_audio.empty()) no_audio(p.target_speaker, p.reference_id, "the Reference is");
    const std::string a = s.model_side == 'A' ? transfer : source, b = s.model_side == 'A' ? source : transfer;
    render({a}, {"Animation A"}, source_audio, false, s.a_video);
    render({b}, {"Animation B"}, source_audio, false, s.b_video);
    render({reference}, {"Reference"}, reference_audio, false, s.reference_video);
    render({a, reference, b}, {"Animation A", "Reference", "Animation B"}, source_audio, true, s.triplet_video);
    log_info("study: " + s.id + " rendered (" + std::to_string(s.pair + 1) + " of " + std::to_string(n) + ")");
  }

  // 4. What an earlier kit, or a killed or failed run, in the same folder wrote and this kit does
  // not use (a rerun with fewer pairs): removed before the key and page exist, so that the folder a
  // study serves holds this design only.
  std::set<fs::path> partial;  // a killed render's or synthesis' OUT.tmp (pipeline/render_graph.h, storage/pats_h5.h)
  for (const auto* set : {&tracked.videos, &tracked.transfers})
    for (const auto& f : *set) partial.insert(fs::path(f.string() + ".tmp"));
  remove_earlier_files(partial, {});
  const std::size_t stale_videos = remove_earlier_files(tracked.videos, kept_files.videos);
  const std::size_t stale_poses = remove_earlier_files(tracked.transfers, kept_files.transfers);
  if (stale_videos + stale_poses > 0)
    report.notes.push_back("removed " + std::to_string(stale_videos) + " video(s) and " + std::to_string(stale_poses) +
                           " transfer(s) that an earlier run in " + o.out + " wrote and this kit does not use");

  // 5. Key and page.
  report.key_path = (out / "key.csv").string();
  write_study_key(report.key_path, report.design);
  StudyPageOptions page;
  const StudyStimulus& first = *std::find_if(report.design.stimuli.begin(), report.design.stimuli.end(), [](const StudyStimulus& s) { return !s.attention; });
  page.training_svg = training_picture(pose_path(first.pair_info.reference_id));
  page.training_video = first.reference_video;
  write_study_page((out / "kit").string(), report.design, page);
  report.page_path = (out / "kit" / "index.html").string();

  remove_file(tracked_files_path(out), "the list of files this run might have written");
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

nlohmann::json study_kit_report_json(const StudyKitReport& r) {
  nlohmann::json stimuli = nlohmann::json::array();
  for (const auto& s : r.design.stimuli)
    stimuli.push_back({{"stimulus", s.id}, {"session", s.session}, {"position", s.position}, {"attention", s.attention},
                       {"source", s.pair_info.source_id}, {"target", s.pair_info.target_speaker}, {"reference", s.pair_info.reference_id},
                       {"a", s.a_video}, {"b", s.b_video}, {"reference_video", s.reference_video}, {"triplet", s.triplet_video}});
  return {{"ok", r.problems.empty()}, {"pairs", r.design.pairs.size()}, {"sessions", r.design.sessions}, {"seed", r.design.seed},
          {"videos", r.videos}, {"key", r.key_path}, {"page", r.page_path}, {"stimuli", stimuli}, {"problems", r.problems},
          {"notes", r.notes}, {"seconds", r.seconds}};
}

}  // namespace zsm
