#include "pipeline/speaker_folder.h"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <set>
#include <unistd.h>

#include "core/error.h"
#include "core/hidden_file.h"
#include "core/log.h"
#include "core/text_case.h"
#include "nodes/raw_video_source.h"
#include "pipeline/raw_ingest_graph.h"
#include "storage/catalog.h"
#include "storage/pats_corpus_listing.h"
#include "storage/pats_h5.h"
#include "storage/pats_validation.h"

namespace zsm {

namespace fs = std::filesystem;

namespace {

std::string joined(const std::set<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// A folder under the system temp dir, removed with what it holds when the object goes away.
class ScratchFolder {
 public:
  ScratchFolder() {
    static std::atomic<unsigned> counter{0};
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = fs::temp_directory_path() /
            ("zsm_speaker_folder_" + std::to_string(::getpid()) + "_" + std::to_string(stamp) + "_" + std::to_string(counter++));
    fs::create_directories(path_);
  }
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// How a caller names the speaker: said where a folder holds several.
constexpr const char* kNameTheSpeaker = " (style add --speaker NAME; synthesize --style-speaker NAME)";

// The intervals of `speaker` in a PATS folder, cut as ingest cuts them (segment_starts at `hop`).
SpeakerFolderSegments read_pats_folder(const std::string& pats, const std::string& shown, const std::string& speaker,
                                       const ModelConfig& config, std::size_t hop) {
  const PatsCorpusListing listing = list_pats_corpus(pats);
  std::set<std::string> names;
  for (const auto& item : listing.items) names.insert(item.speaker);
  SpeakerFolderSegments out;
  if (speaker.empty()) {
    if (names.size() != 1)
      throw InputError(shown, names.empty() ? std::string("holds no readable interval")
                                            : "holds " + counted(names.size(), "speaker") + " (" + joined(names) +
                                                  "); name the one to use" + kNameTheSpeaker);
    out.speaker = *names.begin();
  } else {
    if (!names.count(speaker))
      throw InputError(shown, "has no speaker " + speaker + (names.empty() ? std::string(" (it holds no readable interval)")
                                                                           : " (it holds " + joined(names) + ")"));
    out.speaker = speaker;
  }
  for (const auto& f : listing.failures)
    if (f.speaker.empty() || f.speaker == out.speaker) out.problems.push_back(f.path + ": " + f.reason);
  const std::size_t frames = static_cast<std::size_t>(config.segment_frames);
  for (const auto& item : listing.items) {
    if (item.speaker != out.speaker) continue;
    // As ingest validates and cuts (segments at the hop within the frames the required keys cover)
    // and as `style build` selects (the segments text/bert covers wholly).
    IntervalFeatures features;
    PatsValidation validation;
    try {
      std::vector<std::pair<std::string, std::string>> left_out;  // as ingest leaves them out
      const PatsInterval interval = read_pats_interval_leaving_out(item.path, pats_keys_the_model_ignores(), left_out);
      validation = validate_pats_interval(interval, item.end_time - item.start_time);
      if (!validation.ok()) {
        out.problems.push_back(item.path + ": " + validation.reason());
        continue;
      }
      features = extract_interval_features(interval, config, item.path);
    } catch (const InputError& e) {
      out.problems.push_back(e.what());
      continue;
    }
    features.interval_id = item.interval_id;
    features.speaker = item.speaker;
    features.split = item.split;
    const std::size_t before = out.segments_without_text;
    for (const std::size_t first : segment_starts(validation.covered_frames, hop, validation.frames_without_pose)) {
      if (first + frames > validation.text_frames) {
        ++out.segments_without_text;
        continue;
      }
      if (first + frames > features.frames()) continue;
      out.segments.push_back(slice_frames(features, first, frames));
      out.first_frames.push_back(first);
    }
    if (out.segments_without_text > before) ++out.intervals_with_short_text;
  }
  if (out.segments.empty())
    throw InputError(shown, "no " + std::to_string(frames) + "-frame segment of speaker " + out.speaker + " could be read" +
                                (out.problems.empty() ? std::string(" (its intervals are too short)") : ": " + out.problems.front()));
  return out;
}

// A name of one folder: not empty, no separator, not . or ..
bool is_single_path_component(const std::string& name) {
  return !name.empty() && name.find('/') == std::string::npos && name != "." && name != "..";
}

bool holds_videos(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && is_raw_video_file(e.path().filename().string())) return true;
  return false;
}

}  // namespace

SpeakerFolderSegments read_speaker_folder_segments(const std::string& dir, const std::string& speaker,
                                                   const ModelConfig& config, std::size_t hop) {
  if (hop == 0) throw Error("segment hop must be at least 1 frame");
  if (!fs::is_directory(dir)) throw InputError(dir, "is not a folder (expected a PATS folder or a raw speaker folder)");
  if (fs::exists(fs::path(dir) / kIntervalsCsvName)) return read_pats_folder(dir, dir, speaker, config, hop);

  // A raw speaker folder: raw ingest into a temporary PATS folder first. The raw ingest reads a
  // root of speaker folders: the scratch root links the one speaker folder read (dir itself when
  // it holds the videos, else dir/<speaker> when a speaker is named), so only its videos are read.
  ScratchFolder scratch;
  fs::path raw_root = dir, linked;  // linked: the user's folder behind scratch/raw/<name>
  std::string name;
  const bool self_holds_videos = holds_videos(dir);
  if (!self_holds_videos && speaker.empty()) {
    // A root of speaker folders, none named: refused before any video is converted when it holds several.
    std::set<std::string> names;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.is_directory() && !is_hidden_file_name(e.path().filename().string()) && holds_videos(e.path()))
        names.insert(e.path().filename().string());
    if (names.size() > 1)
      throw InputError(dir, "holds " + counted(names.size(), "speaker folder") + " (" + joined(names) + "); name the one to use" + kNameTheSpeaker);
  }
  if (self_holds_videos || !speaker.empty()) {
    fs::path self = fs::absolute(dir).lexically_normal();
    if (self.filename().empty()) self = self.parent_path();
    if (self_holds_videos) {
      linked = self;
      name = speaker.empty() ? self.filename().string() : speaker;
    } else {
      if (!is_single_path_component(speaker))
        throw InputError(dir, "--speaker \"" + speaker + "\" is not a speaker folder's name (a name, no / or ..)");
      linked = self / speaker;
      name = speaker;
      std::error_code ec;
      if (!fs::is_directory(linked, ec)) {
        std::set<std::string> names;
        for (const auto& e : fs::directory_iterator(self, ec))
          if (e.is_directory() && !is_hidden_file_name(e.path().filename().string())) names.insert(e.path().filename().string());
        throw InputError(dir, "has no speaker folder " + speaker +
                                  (names.empty() ? std::string() : " (it holds " + joined(names) + ")"));
      }
    }
    if (!is_single_path_component(name))
      throw InputError(dir, "--speaker \"" + name + "\" is not a speaker folder's name (a name, no / or ..)");
    if (is_hidden_file_name(name))
      throw InputError(dir, "the speaker folder's name \"" + name + "\" starts with a dot, which the folder listings skip as hidden "
                            "(macOS' ._ files, .Trashes): rename it");
    raw_root = scratch.path() / "raw";
    fs::create_directories(raw_root);
    fs::create_directory_symlink(linked, raw_root / name);
  }
  RawIngestOptions options;
  options.raw_root = raw_root.string();
  options.pats_out = (scratch.path() / "pats").string();
  options.progress = false;
  options.write_speech = false;  // the vectors need no audio file
  if (!linked.empty()) {
    // The speaker folder first (the longer path), then the scratch root, and the temporary PATS
    // folder: the raw ingest's own lines never name the scratch folder.
    options.shown_as.emplace_back((raw_root / name).string(), linked.string());
    // The scratch root stands for the folder given: the speaker folder itself when it holds the
    // videos, else the root of speaker folders it was named in.
    options.shown_as.emplace_back(raw_root.string(), self_holds_videos ? linked.string() : linked.parent_path().string());
    options.shown_as.emplace_back(options.pats_out, "a temporary PATS folder");
  }
  log_info("reading the raw speaker folder " + dir + " (raw ingest into a temporary PATS folder)");
  const RawIngestReport report = run_raw_ingest(options);
  // Messages name the user's files: the linked folder for scratch/raw/<name>, a video for the
  // temporary PATS file made from it.
  std::vector<std::pair<std::string, std::string>> renames;
  for (const auto& v : report.videos)
    if (!v.h5_path.empty()) renames.emplace_back(v.h5_path, v.video_path + " (its converted interval)");
  if (!linked.empty()) renames.emplace_back((raw_root / name).string(), linked.string());
  const auto shown = [&](std::string text) {
    for (const auto& [from, to] : renames) text = replace_all(std::move(text), from, to);
    return text;
  };
  std::vector<std::string> problems = report.problems;
  for (const auto& v : report.videos)
    if (!v.ok()) problems.push_back(v.video_path + ": " + v.reason());
  for (auto& p : problems) p = shown(p);
  if (report.videos_ok == 0)
    throw InputError(dir, "no video could be read" + (problems.empty() ? std::string() : ": " + problems.front()));
  SpeakerFolderSegments out;
  try {
    out = read_pats_folder(options.pats_out, dir, linked.empty() ? speaker : std::string(), config, hop);
  } catch (const InputError& e) {
    throw InputError(e.path(), shown(e.problem()));
  }
  for (auto& p : out.problems) p = shown(p);
  out.problems.insert(out.problems.begin(), problems.begin(), problems.end());
  return out;
}

}  // namespace zsm
