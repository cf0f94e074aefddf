#include "nodes/raw_video_source.h"

#include "core/text_case.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>

#include "core/content_hash.h"
#include "core/error.h"
#include "core/hidden_file.h"
#include "storage/csv_record_reader.h"
#include "storage/intervals_csv.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

std::string existing_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) ? p.string() : std::string();
}

struct SplitRow {
  std::string split;
  std::size_t line = 0;
};

// <root>/splits.csv: video -> split (and the line that gave it). A video listed twice with two
// splits is a problem (the later row is used).
std::map<std::string, SplitRow> read_splits(const fs::path& path, std::vector<std::string>& problems) {
  std::map<std::string, SplitRow> splits;
  refuse_folder_as_csv(path.string());
  std::ifstream in(path);
  if (!in) return splits;
  CsvRecordReader records(in);
  std::string line;
  int c_video = -1, c_split = -1;
  while (records.next(line)) {
    const std::size_t n = records.line();
    if (trim_whitespace(line).empty()) continue;
    const auto f = split_csv_line(line);
    if (c_video < 0) {
      for (std::size_t i = 0; i < f.size(); ++i) {
        const std::string h = to_lower_ascii(trim_whitespace(f[i]));
        if (h == "video") c_video = static_cast<int>(i);
        if (h == "dataset" || h == "split") c_split = static_cast<int>(i);
      }
      if (c_video < 0 || c_split < 0)  // ignoring the file would train on its test videos
        throw InputError(path.string(), "line " + std::to_string(n) + ": the header must name both columns, video and dataset");
      continue;
    }
    const auto need = static_cast<std::size_t>(std::max(c_video, c_split));
    if (f.size() <= need) {
      problems.push_back(path.string() + ":" + std::to_string(n) + ": too few fields");
      continue;
    }
    const std::string video = trim_whitespace(f[static_cast<std::size_t>(c_video)]);
    const std::string split = to_lower_ascii(trim_whitespace(f[static_cast<std::size_t>(c_split)]));
    if (split != "train" && split != "dev" && split != "test") {
      problems.push_back(path.string() + ":" + std::to_string(n) + ": split '" + split +
                         "' is not train, dev or test; " + video + " stays train");
      continue;
    }
    if (const auto it = splits.find(video); it != splits.end() && it->second.split != split)
      problems.push_back(path.string() + ":" + std::to_string(n) + ": " + video + " is listed again, as " + split + " (line " +
                         std::to_string(it->second.line) + " says " + it->second.split + "): this later row is used");
    splits[video] = {split, n};
  }
  return splits;
}

// The rows of splits.csv that name no listed video: said, since the video they meant would
// otherwise train unseen (a typo, a video renamed, a name in another case). `refused`: videos the
// listing found but does not ingest, whose own problem is said already.
void note_unmatched_splits(const fs::path& path, const std::map<std::string, SplitRow>& splits, const std::vector<RawVideoJob>& jobs,
                           const std::set<std::string>& refused, std::vector<std::string>& problems) {
  std::set<std::string> listed = refused;
  std::map<std::string, std::string> by_lower_case;
  for (const auto& j : jobs) {
    listed.insert(j.video_fn);
    by_lower_case.emplace(to_lower_ascii(j.video_fn), j.video_fn);
  }
  for (const auto& [video, row] : splits) {
    if (listed.count(video)) continue;
    const auto near = by_lower_case.find(to_lower_ascii(video));
    problems.push_back(path.string() + ":" + std::to_string(row.line) + ": " + video + " is no video of the folder" +
                       (near != by_lower_case.end()                ? " (names are matched with their case: did you mean " + near->second + "?)"
                        : video.find('/') == std::string::npos ? " (rows name videos as <speaker>/<file>)"
                                                               : std::string()) +
                       "; the row is not used");
  }
}

// .mts / .m2ts: AVCHD camcorders; .3gp: phones; .wmv: older Windows recordings. All demuxed by libavformat.
constexpr const char* kVideoExtensions[] = {".mp4", ".mkv", ".mov", ".avi", ".webm", ".mpg", ".mpeg", ".m4v", ".flv", ".ts", ".mts", ".m2ts", ".3gp", ".wmv"};

// ".mp4, .mkv, ... and .ts", for messages.
std::string video_extensions_text() {
  std::string text;
  const std::size_t n = std::size(kVideoExtensions);
  for (std::size_t i = 0; i < n; ++i) text += (i == 0 ? "" : i + 1 == n ? " and " : ", ") + std::string(kVideoExtensions[i]);
  return text;
}

}  // namespace

bool is_raw_video_file(const std::string& filename) {
  const auto dot = filename.rfind('.');
  if (dot == std::string::npos || is_hidden_file_name(filename)) return false;
  const std::string ext = to_lower_ascii(filename.substr(dot));
  return std::any_of(std::begin(kVideoExtensions), std::end(kVideoExtensions), [&](const char* e) { return ext == e; });
}

std::string raw_interval_id(const std::string& speaker, const std::string& filename) {
  const std::string key = speaker + "/" + filename;
  return "raw" + hash_bytes(key.data(), key.size()).substr(0, 16);
}

RawVideoListing list_raw_videos(const std::string& root) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw InputError(root, "is not a folder");
  RawVideoListing listing;
  std::set<std::string> refused_videos;  // <speaker>/<file> of videos found but not ingested
  // A video (or a speaker folder) found but not ingested: a failure of the batch, with why.
  const auto refuse = [&](const std::string& speaker, const fs::path& path, const std::string& message) {
    RawVideoOutcome o;
    o.speaker = speaker;
    o.video_path = path.string();
    if (std::error_code dir; !speaker.empty() && !fs::is_directory(path, dir)) {
      o.video_fn = path.lexically_relative(root).string();  // <speaker>/<file>, or deeper
      if (o.video_fn == speaker + "/" + path.filename().string()) o.interval_id = raw_interval_id(speaker, path.filename().string());
      refused_videos.insert(o.video_fn);
    }
    o.failures.push_back(OutcomeStatus::failure(OutcomeStatus::Kind::kInvalid, RawVideoSource::kName, path.string() + ": " + message));
    listing.refused.push_back(std::move(o));
  };
  const auto splits = read_splits(fs::path(root) / "splits.csv", listing.problems);
  std::vector<fs::path> speakers, loose;
  for (const auto& e : fs::directory_iterator(root, ec)) {
    if (is_hidden_file_name(e.path().filename().string())) continue;  // .Trashes, ._talk.mp4 (core/hidden_file.h)
    if (e.is_directory()) speakers.push_back(e.path());
    else if (e.is_regular_file() && is_raw_video_file(e.path().filename().string())) loose.push_back(e.path());
  }
  if (ec) throw InputError(root, "cannot be listed: " + ec.message());
  std::sort(loose.begin(), loose.end());
  for (const auto& v : loose)
    refuse("", v, "is in the raw folder itself, not in a speaker folder: not ingested; move it (and its keypoints) into " +
                      (fs::path(root) / "<speaker>").string() + "/");
  std::error_code probe;  // for is_directory of paths that need not exist (it sets ENOENT then)
  std::size_t speaker_folders_with_videos = 0;  // refused or not
  std::sort(speakers.begin(), speakers.end());
  for (const auto& dir : speakers) {
    const std::string speaker = dir.filename().string();
    if (!is_utf8(speaker)) {  // the speaker's name goes into checkpoints, banks and JSON
      refuse("", dir, "the folder's name is not UTF-8 text: rename it; its videos are not ingested");
      continue;
    }
    std::vector<fs::path> videos, not_videos, too_deep;
    fs::directory_iterator entries(dir, ec);
    if (ec) {
      refuse(speaker, dir, "cannot be listed: " + ec.message() + "; its videos are not ingested");
      ec.clear();
      continue;
    }
    for (const auto& e : entries) {
      if (is_hidden_file_name(e.path().filename().string())) continue;  // macOS' ._talk.mp4 beside talk.mp4
      if (e.is_symlink(probe) && !fs::exists(e.path(), probe) && is_raw_video_file(e.path().filename().string())) {
        refuse(speaker, e.path(), "is a soft link to " + fs::read_symlink(e.path(), probe).string() + ", which does not exist: not ingested");
        continue;
      }
      if (e.is_directory(probe)) {  // a video in a folder here is a level too deep, but for OpenPose's own folders
        const std::string folder = e.path().filename().string();
        if (folder.size() > 9 && folder.compare(folder.size() - 9, 9, "_openpose") == 0) continue;  // --write_video result.avi
        std::error_code sub_ec;
        for (const auto& inner : fs::directory_iterator(e.path(), sub_ec))
          if (inner.is_regular_file(probe) && is_raw_video_file(inner.path().filename().string())) too_deep.push_back(inner.path());
        continue;
      }
      if (!e.is_regular_file()) continue;
      if (is_raw_video_file(e.path().filename().string()) && !is_utf8(e.path().filename().string())) {
        refuse(speaker, e.path(), "the file's name is not UTF-8 text: rename it; not ingested");
        continue;
      }
      if (is_raw_video_file(e.path().filename().string()))
        videos.push_back(e.path());
      else if (fs::is_directory(dir / (e.path().stem().string() + "_openpose"), probe))
        not_videos.push_back(e.path());  // keypoints beside it: meant as a video
    }
    if (!videos.empty()) ++speaker_folders_with_videos;
    std::sort(videos.begin(), videos.end());
    std::sort(not_videos.begin(), not_videos.end());
    std::map<std::string, std::vector<fs::path>> videos_by_stem;
    for (const auto& v : videos) videos_by_stem[v.stem().string()].push_back(v);
    std::sort(too_deep.begin(), too_deep.end());
    // <stem>/ is the OpenPose folder of <stem>.mp4 when that video is here: its rendering is no video to ingest.
    std::erase_if(too_deep, [&](const fs::path& v) { return videos_by_stem.count(v.parent_path().filename().string()) != 0; });
    for (const auto& v : too_deep)
      refuse(speaker, v, "is in a folder inside the speaker folder " + dir.string() + ": not ingested; videos go directly in " +
                             (fs::path(root) / "<speaker>").string() + "/");
    for (const auto& f : not_videos)
      if (!videos_by_stem.count(f.stem().string()))  // talk.wav beside talk.mp4 is not the video
        refuse(speaker, f, "has OpenPose keypoints beside it but is no video file (" + f.extension().string() +
                               "): not ingested; the raw ingest reads " + video_extensions_text());
    for (const auto& [stem, same] : videos_by_stem) {
      if (same.size() < 2) continue;
      // talk.mp4 and talk.mkv would both read talk_openpose/ and talk.words.json: one recording
      // twice (a copy in another container) or two recordings with one set of keypoints.
      std::string names;
      for (const auto& v : same) names += (names.empty() ? "" : ", ") + v.filename().string();
      for (const auto& v : same)
        refuse(speaker, v, "shares its name with another video in " + dir.string() + " (" + names + "), so they would read the same " +
                               stem + "_openpose/ keypoints and " + stem +
                               ".words.* timings: none of them is ingested; keep one, or rename the others with their own keypoints");
    }
    std::erase_if(videos, [&](const fs::path& v) { return videos_by_stem[v.stem().string()].size() > 1; });
    for (const auto& v : videos) {
      RawVideoJob job;
      job.index = listing.jobs.size();
      job.speaker = speaker;
      job.video_path = v.string();
      const std::string name = v.filename().string();
      job.video_fn = speaker + "/" + name;
      job.interval_id = raw_interval_id(speaker, name);
      if (auto it = splits.find(job.video_fn); it != splits.end()) job.split = it->second.split;
      const std::string stem = v.stem().string();
      const fs::path base = dir / stem;
      job.openpose_dir = (base.string() + "_openpose");
      if (!fs::is_directory(job.openpose_dir, probe) && fs::is_directory(base, probe)) job.openpose_dir = base.string();
      job.word_timings_path = existing_file(base.string() + ".words.json");
      if (job.word_timings_path.empty()) job.word_timings_path = existing_file(base.string() + ".words.csv");
      job.bert_path = existing_file(base.string() + ".bert.npy");
      job.tokens_path = existing_file(base.string() + ".tokens.npy");
      job.word_pieces_path = existing_file(base.string() + ".word_pieces.csv");
      listing.jobs.push_back(std::move(job));
    }
  }
  if (speaker_folders_with_videos == 0 && !loose.empty())  // refused before a PATS folder is made beside it
    throw InputError(root, "holds its videos itself (" + loose.front().filename().string() + (loose.size() > 1 ? ", ..." : "") +
                               "), not in speaker folders: it looks like one speaker's folder; give the folder above it, whose "
                               "folders are the speakers (<root>/<speaker>/<video>.mp4)");
  if (listing.jobs.empty() && listing.refused.empty())
    throw InputError(root, "holds no video in a speaker folder (expected <root>/<speaker>/<video>.mp4 with the "
                           "OpenPose JSON folder <video>_openpose/ beside it)" +
                               (listing.problems.empty() ? std::string() : "; " + listing.problems.back()));
  note_unmatched_splits(fs::path(root) / "splits.csv", splits, listing.jobs, refused_videos, listing.problems);
  return listing;
}

std::optional<RawVideoJob> RawVideoSource::next() {
  if (next_ >= jobs_.size()) return std::nullopt;
  return jobs_[next_++];
}

}  // namespace zsm
