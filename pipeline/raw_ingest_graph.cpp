#include "pipeline/raw_ingest_graph.h"

#include <oneapi/tbb/flow_graph.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/log.h"
#include "core/text_case.h"
#include "nodes/raw_audio_node.h"
#include "nodes/raw_interval_assembly_node.h"
#include "nodes/raw_interval_writer_node.h"
#include "nodes/raw_pose_node.h"
#include "nodes/raw_text_node.h"
#include "nodes/raw_video_source.h"
#include "storage/intervals_csv.h"
#include "storage/pats_corpus_listing.h"
#include "core/pats_interval.h"

namespace zsm {

namespace fs = std::filesystem;

namespace {

// "raw" + 16 hex digits + ".h5": a file this ingest writes (nodes/raw_video_source raw_interval_id).
bool is_raw_interval_file(const fs::path& p, const std::string& ext = ".h5") {
  const std::string name = p.filename().string();
  if (name.size() != 3 + 16 + ext.size() || name.rfind("raw", 0) != 0 || p.extension() != ext) return false;
  for (std::size_t i = 3; i < 19; ++i)
    if (!std::isxdigit(static_cast<unsigned char>(name[i]))) return false;
  return true;
}

// Removes interval files (and their speech files) an earlier run wrote for videos that are gone or
// failed now, so the PATS listing does not find files without a CSV row. Only raw-ingest file
// names are touched.
std::size_t remove_stale_raw_intervals(const std::string& pats_out, const std::set<std::string>& written) {
  std::size_t removed = 0;
  const auto prune = [&](const fs::path& folder, const std::string& ext) {
    std::error_code ec;
    for (const auto& speaker : fs::directory_iterator(folder, ec)) {
      if (!speaker.is_directory()) continue;
      for (const auto& f : fs::directory_iterator(speaker.path(), ec)) {
        // A killed run's partial file (<id><ext>.tmp) goes too.
        const std::string name = f.path().filename().string();
        const bool partial = name.ends_with(".tmp") && is_raw_interval_file(f.path().parent_path() / name.substr(0, name.size() - 4), ext);
        if (!f.is_regular_file() || (!partial && !is_raw_interval_file(f.path(), ext)) || written.count(f.path().string())) continue;
        std::error_code rm;
        if (fs::remove(f.path(), rm)) {
          ++removed;
          log_info("raw ingest: removed " + f.path().string() + " (its video is gone or failed in this run)");
        }
      }
    }
  };
  prune(fs::path(pats_out) / "processed", ".h5");
  prune(fs::path(pats_out) / "raw", ".m4a");  // <speaker>_cropped/<id>.m4a
  return removed;
}

constexpr const char* kRawSourceMarker = ".zsm-raw-ingest-source";  // the raw folder the PATS folder is written from

std::string absolute_text(const std::string& p) {
  std::error_code ec;
  fs::path a = fs::weakly_canonical(fs::absolute(p), ec);
  if (ec) a = fs::absolute(p).lexically_normal();
  std::string t = a.string();
  while (t.size() > 1 && t.back() == '/') t.pop_back();
  return t;
}

// Makes `pats_out` the PATS folder of `raw_root`, or refuses (PatsOutRefused): a run prunes the
// interval files of videos it no longer finds, so a folder shared by two raw folders, or a corpus
// of its own, would lose files. The folder keeps the raw folder's absolute path in
// kRawSourceMarker. A folder whose recorded raw folder is gone (moved with it, remounted) is taken
// over; one without a record only when it is new or holds nothing but raw-ingest rows (written
// before the marker existed).
void claim_pats_out(const std::string& raw_root, const std::string& pats_out) {
  const std::string root = absolute_text(raw_root), out = absolute_text(pats_out);
  std::error_code ec;
  if (root == out || fs::equivalent(raw_root, pats_out, ec))
    throw PatsOutRefused(pats_out, "is the raw folder itself: give --pats-out another folder (the default is " +
                                       default_raw_pats_out(raw_root) + ")");
  const auto inside = [](const std::string& inner, const std::string& outer) {
    return inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 && (outer == "/" || inner[outer.size()] == '/');
  };
  if (inside(out, root))
    throw PatsOutRefused(pats_out, "is inside the raw folder " + root + ": a rerun would read it as a speaker folder there (or its files " +
                                       "as a speaker's); give --pats-out a folder outside it (the default is " +
                                       default_raw_pats_out(raw_root) + ")");
  if (inside(root, out))  // its raw/<speaker>_cropped/ speech files and pruning would reach into the raw folder
    throw PatsOutRefused(pats_out, "holds the raw folder " + root + ": give --pats-out a folder beside it, not above it (the default is " +
                                       default_raw_pats_out(raw_root) + ")");
  const fs::path marker = fs::path(pats_out) / kRawSourceMarker;
  std::string source;
  if (std::ifstream in(marker); in) {
    std::getline(in, source);
    source = trim_whitespace(source);
  }
  if (!source.empty() && source != root) {
    std::error_code same;
    if (fs::exists(source, ec) && !fs::equivalent(source, raw_root, same))
      throw PatsOutRefused(pats_out, "holds the PATS folder of the raw folder " + source + ", not of " + root +
                                         ": give each raw folder its own --pats-out (a run removes the files of videos it "
                                         "does not find; to hand the folder over, remove its " +
                                         std::string(kRawSourceMarker) + ")");
    log_info("raw ingest: " + out + " was written from " + source + ", which is gone (moved?): taken over for " + root);
  }
  if (source.empty()) {
    const fs::path csv = fs::path(pats_out) / kIntervalsCsvName;
    if (fs::exists(csv, ec)) {
      IntervalsCsv rows;
      try {
        rows = read_intervals_csv(csv.string());
      } catch (const InputError& e) {
        throw PatsOutRefused(pats_out, "holds a " + std::string(kIntervalsCsvName) + " the raw ingest cannot read (" + e.problem() +
                                           "): give --pats-out a folder of its own, which the raw ingest then writes");
      }
      for (const auto& row : rows.rows)
        if (!is_raw_interval_file(row.interval_id + ".h5"))
          throw PatsOutRefused(pats_out, "holds a PATS corpus the raw ingest did not write (" + std::string(kIntervalsCsvName) +
                                             " lists " + row.interval_id +
                                             "): give --pats-out a folder of its own, which the raw ingest then writes");
    }
  }
  if (source == root) return;
  fs::create_directories(pats_out, ec);
  if (ec) throw InputError(pats_out, "cannot be created: " + ec.message());
  const fs::path tmp = marker.string() + ".tmp";  // written whole, then renamed: a kill leaves no empty record
  {
    std::ofstream m(tmp, std::ios::trunc);
    m << root << "\n";
    if (!m) throw InputError(pats_out, "cannot be written (" + tmp.string() + ")");
  }
  fs::rename(tmp, marker, ec);
  if (ec) throw InputError(pats_out, "cannot be written (" + marker.string() + ": " + ec.message() + ")");
}

}  // namespace

std::string default_raw_pats_out(const std::string& raw_root) {
  fs::path root = fs::absolute(raw_root).lexically_normal();
  if (root.filename().empty()) root = root.parent_path();  // trailing slash
  return (root.parent_path() / (root.filename().string() + "_pats")).string();
}

RawIngestReport run_raw_ingest(const RawIngestOptions& options) {
  // Log lines with the caller's names for its folders (RawIngestOptions::shown_as).
  const auto shown = [&](std::string text) {
    for (const auto& [from, to] : options.shown_as) text = replace_all(std::move(text), from, to);
    return text;
  };
  const auto warn = [&](const std::string& text) { log_warn(shown(text)); };
  const auto info = [&](const std::string& text) { log_info(shown(text)); };
  namespace flow = tbb::flow;
  const auto start = std::chrono::steady_clock::now();
  const std::size_t jobs =
      options.jobs ? options.jobs : static_cast<std::size_t>(std::max(1, tbb::info::default_concurrency()));
  RawVideoListing listing = list_raw_videos(options.raw_root);
  const std::string pats_out = options.pats_out.empty() ? default_raw_pats_out(options.raw_root) : options.pats_out;
  if (options.before_writing) options.before_writing(pats_out);
  claim_pats_out(options.raw_root, pats_out);  // before anything is written there
  std::error_code ec;
  fs::create_directories(fs::path(pats_out) / "processed", ec);
  if (ec) throw InputError(pats_out, "cannot be created: " + ec.message());

  RawIngestReport report;
  report.jobs = jobs;
  report.problems = listing.problems;
  for (const auto& p : listing.problems) warn(p);
  std::vector<RawVideoOutcome> outcomes;
  for (auto& o : listing.refused) {  // found, not ingested: failures, after the listed videos
    o.index = listing.jobs.size() + outcomes.size();
    warn("not ingested: " + o.reason());
    outcomes.push_back(std::move(o));
  }
  info("raw ingest: " + counted(listing.jobs.size(), "video") + " in " + options.raw_root + " -> " +
           pats_out + " (" + counted(jobs, "job") + ")");

  std::unique_ptr<ProgressBar> progress;
  if (options.progress) progress = std::make_unique<ProgressBar>("raw ingest", listing.jobs.size());
  RawVideoSource source_body(std::move(listing.jobs));
  RawPoseOptions pose_options;
  pose_options.max_gap_seconds = options.max_gap_seconds;
  pose_options.max_unreadable_share = options.max_unreadable_share;
  const RawAudioNode audio_body(options.write_speech);
  const RawPoseNode pose_body(pose_options);
  const RawTextNode text_body;
  const RawIntervalAssemblyNode assembly_body;
  const RawIntervalWriterNode writer_body(pats_out);

  {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, jobs);
    flow::graph g;
    flow::input_node<RawVideoJob> source(g, [&](tbb::flow_control& fc) -> RawVideoJob {
      auto job = source_body.next();
      if (!job) {
        fc.stop();
        return {};
      }
      return std::move(*job);
    });
    flow::limiter_node<RawVideoJob> in_flight(g, kRawInFlightPerJob * jobs);
    flow::broadcast_node<RawVideoJob> fan_out(g);
    flow::function_node<RawVideoJob, RawAudio> audio(g, jobs, audio_body);
    flow::function_node<RawVideoJob, RawPose> pose(g, jobs, pose_body);
    flow::function_node<RawVideoJob, RawText> text(g, jobs, text_body);
    flow::join_node<RawVideoParts, flow::key_matching<std::size_t>> join(
        g, [](const RawVideoJob& j) { return j.index; }, [](const RawAudio& a) { return a.index; },
        [](const RawPose& p) { return p.index; }, [](const RawText& t) { return t.index; });
    flow::function_node<RawVideoParts, RawAssembledInterval> assembly(g, jobs, assembly_body);
    flow::function_node<RawAssembledInterval, flow::continue_msg> writer(
        g, flow::serial, [&](RawAssembledInterval a) {
          RawVideoOutcome o = writer_body(std::move(a));
          if (!o.ok()) warn(o.video_path + ": not ingested: " + o.reason());
          if (progress) progress->advance(1, o.ok() ? "" : "failed: " + o.video_fn);
          outcomes.push_back(std::move(o));
          return flow::continue_msg{};
        });
    flow::make_edge(source, in_flight);
    flow::make_edge(in_flight, fan_out);
    flow::make_edge(fan_out, flow::input_port<0>(join));
    flow::make_edge(fan_out, audio);
    flow::make_edge(fan_out, pose);
    flow::make_edge(fan_out, text);
    flow::make_edge(audio, flow::input_port<1>(join));
    flow::make_edge(pose, flow::input_port<2>(join));
    flow::make_edge(text, flow::input_port<3>(join));
    flow::make_edge(join, assembly);
    flow::make_edge(assembly, writer);
    flow::make_edge(writer, in_flight.decrementer());
    source.activate();
    g.wait_for_all();
  }
  if (progress) progress->finish();

  std::sort(outcomes.begin(), outcomes.end(),
            [](const RawVideoOutcome& a, const RawVideoOutcome& b) { return a.index < b.index; });
  std::vector<IntervalRow> rows;
  std::set<std::string> written;
  for (const auto& o : outcomes)
    if (o.ok()) {
      written.insert(o.h5_path);
      if (!o.audio_path.empty()) written.insert(o.audio_path);
    }
  remove_stale_raw_intervals(pats_out, written);
  for (const auto& o : outcomes) {
    report.frames_filled += o.frames_filled;
    if (!o.ok()) {
      ++report.videos_failed;
      continue;
    }
    report.unreadable_frames += o.unreadable_frames.size();
    for (const auto& u : o.unreadable_frames) warn(o.video_fn + ": unreadable OpenPose frame, read as no detection: " + u);
    for (const auto& n : o.notes) warn(o.video_fn + ": " + n);
    if (o.undecodable_frames)
      warn(o.video_fn + ": " + std::to_string(o.undecodable_frames) + " damaged video packet(s) decode to no frame: the " +
               std::to_string(o.source_frames) + " OpenPose frames are matched to the frames that decode");
    ++report.videos_ok;
    IntervalRow row;
    row.interval_id = o.interval_id;
    row.speaker = o.speaker;
    row.start_time = 0;
    row.end_time = static_cast<double>(o.frames) / kPatsFps;
    row.video_fn = o.video_fn;
    row.split = o.split;
    rows.push_back(std::move(row));
    if (o.frames_filled > 0)
      info(o.video_fn + ": filled " + std::to_string(o.frames_filled) + " of " + std::to_string(o.source_frames) +
               " frames where the speaker was not detected");
    // Frames in gaps longer than --max-gap: written without a pose (all zeros, confidence 0), which
    // no segment covers (the PATS ingest cuts around them): said where a user looks, as data lost.
    if (o.frames_without_speaker > o.frames_filled) {
      char gap[32];
      std::snprintf(gap, sizeof gap, "%.2f s", options.max_gap_seconds);
      warn(o.video_fn + ": " + std::to_string(o.frames_without_speaker - o.frames_filled) + " of " +
               std::to_string(o.source_frames) + " frames have no detected speaker, in gaps --max-gap does not fill (longer than " +
               gap + ", or at the video's start or end): written without a pose (all zeros, confidence 0), which no segment "
               "covers; a larger --max-gap fills the inner ones");
    }
  }
  report.pats_out = pats_out;
  report.intervals_csv = (fs::path(pats_out) / "cmu_intervals_df.csv").string();
  write_intervals_csv(report.intervals_csv, rows);
  report.videos = std::move(outcomes);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  char timing[32];
  std::snprintf(timing, sizeof timing, "%.1f s", report.seconds);
  info("raw ingest: " + counted(report.videos_ok, "video") + " written, " +
           std::to_string(report.videos_failed) + " failed, " + std::to_string(report.frames_filled) +
           " frames filled by interpolation" +
           (report.unreadable_frames ? " (" + std::to_string(report.unreadable_frames) + " unreadable OpenPose frames among them)" : std::string()) +
           ", in " + timing);
  return report;
}

nlohmann::json raw_ingest_report_json(const RawIngestReport& r) {
  nlohmann::json videos = nlohmann::json::array();
  for (const auto& v : r.videos)
    videos.push_back({{"video", v.video_fn},
                      {"interval_id", v.interval_id},
                      {"split", v.split},
                      {"ok", v.ok()},
                      {"reason", v.reason()},
                      {"h5", v.h5_path},
                      {"audio", v.audio_path},
                      {"frames", v.frames},
                      {"source_frames", v.source_frames},
                      {"frames_without_speaker", v.frames_without_speaker},
                      {"frames_filled", v.frames_filled},
                      {"unreadable_frames", v.unreadable_frames},
                      {"undecodable_frames", v.undecodable_frames},
                      {"absent", v.absent},
                      {"notes", v.notes}});
  return {{"pats_out", r.pats_out},         {"videos_ok", r.videos_ok}, {"videos_failed", r.videos_failed},
          {"frames_filled", r.frames_filled}, {"unreadable_frames", r.unreadable_frames}, {"problems", r.problems}, {"jobs", r.jobs},
          {"seconds", r.seconds},            {"videos", videos}};
}

}  // namespace zsm
