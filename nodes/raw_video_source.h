#pragma once
// Source of the raw ingest graph: the videos of a raw speaker folder (<root>/<speaker>/<video>,
// see nodes/raw_video_job.h for the files beside each video), in speaker, file name order, each
// with its interval id and split.
//
// Splits come from an optional <root>/splits.csv with a header naming the columns video (the
// video's path relative to the root, "<speaker>/<file name>") and dataset (or split): train, dev
// or test. Videos it does not list are train.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "nodes/raw_video_job.h"
#include "nodes/raw_video_outcome.h"

namespace zsm {

// File extensions taken as videos (any case, with the dot); never a hidden file's name
// (core/hidden_file.h: macOS' ._talk.mp4 is no video).
bool is_raw_video_file(const std::string& filename);

// Deterministic PATS-style interval id of a raw video: "raw" + the first 16 hex digits of the
// XXH3-128 hash of "<speaker>/<file name>". The same video always gets the same id.
std::string raw_interval_id(const std::string& speaker, const std::string& filename);

struct RawVideoListing {
  std::vector<RawVideoJob> jobs;
  // Videos (or speaker folders) found but not ingested, each failed by this node with why: a soft
  // link to nothing, a file with keypoints beside it that is no video, two videos with one stem, a
  // folder that cannot be listed or whose name is not UTF-8.
  std::vector<RawVideoOutcome> refused;
  std::vector<std::string> problems;  // warnings, the videos are ingested: "<root>/splits.csv:3: unknown split 'val'" etc.
};

// Throws InputError when `root` is not a folder or holds no video in any speaker folder, or when its
// splits.csv does not name both columns (video, dataset).
RawVideoListing list_raw_videos(const std::string& root);

// Flow-graph node "raw_video_source": hands out the listing's jobs one by one.
class RawVideoSource {
 public:
  static constexpr const char* kName = "raw_video_source";
  explicit RawVideoSource(std::vector<RawVideoJob> jobs) : jobs_(std::move(jobs)) {}
  std::optional<RawVideoJob> next();
  std::size_t size() const { return jobs_.size(); }

 private:
  std::vector<RawVideoJob> jobs_;
  std::size_t next_ = 0;
};

}  // namespace zsm
