#pragma once
// Raw speaker folders -> a PATS-layout folder, as a oneTBB flow graph:
//
//   raw_video_source (input_node: nodes/raw_video_source, <root>/<speaker>/<video>)
//     -> in_flight_limit (limiter_node: at most kRawInFlightPerJob * jobs videos in the graph;
//        the writer's completions decrement it)
//     -> broadcast to, each with concurrency `jobs`:
//          raw_audio_mel (decode audio, PATS log-mels)     nodes/raw_audio_node
//          raw_pose      (OpenPose JSON -> 15 fps PATS pose) nodes/raw_pose_node
//          raw_text      (word timings, word pieces)         nodes/raw_text_node
//     -> join (key_matching on the job index, with the job itself)
//     -> raw_interval_assembly (concurrency `jobs`)          nodes/raw_interval_assembly_node
//     -> raw_interval_writer (serial: HDF5)                  nodes/raw_interval_writer_node
//
// Writes <pats_out>/processed/<speaker>/<interval_id>.h5 for every video that could be read, and
// <pats_out>/cmu_intervals_df.csv listing exactly those (start 0, end T / 15 s, video_fn
// "<speaker>/<file>", dataset from <root>/splits.csv, default train). Every problem with a video is
// recorded in the report with its file and reason, and the batch goes on.
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/error.h"
#include "nodes/raw_video_outcome.h"

namespace zsm {

// A --pats-out (or default PATS folder) the raw ingest may not write: another raw folder's, a
// corpus of its own, the raw folder itself. Nothing was written there.
class PatsOutRefused : public InputError {
 public:
  using InputError::InputError;
};

struct RawIngestOptions {
  std::string raw_root;  // <root>/<speaker>/<video> + OpenPose folders (nodes/raw_video_job.h)
  std::string pats_out;  // PATS folder written: cmu_intervals_df.csv, processed/; empty = default_raw_pats_out
  std::size_t jobs = 0;  // concurrency of the decode/pose/text nodes (and TBB threads); 0 = all cores
  double max_gap_seconds = 0.5;  // detection gaps up to this long are filled by interpolation
  double max_unreadable_share = 0.1;  // unreadable OpenPose JSON frames (read as gaps) tolerated per video
  bool progress = true;          // progress bar (tty) or log lines on stderr
  bool write_speech = true;      // each interval's speech as raw/<speaker>_cropped/<id>.m4a (for `study`)
  // Called with the PATS folder once the raw folder is listed, before anything is written: a
  // caller's check that throws stops the run there (ingest checks its catalog).
  std::function<void(const std::string& pats_out)> before_writing;
  // (from, to): log lines say `to` where a path holds `from`, for a caller that reads the user's
  // folder through a temporary root (pipeline/speaker_folder). The report keeps the real paths.
  std::vector<std::pair<std::string, std::string>> shown_as;
};

inline constexpr std::size_t kRawInFlightPerJob = 2;

struct RawIngestReport {
  std::vector<RawVideoOutcome> videos;  // in listing order (speaker, file name)
  std::vector<std::string> problems;    // about the folder itself (splits.csv rows)
  std::size_t videos_ok = 0, videos_failed = 0;
  std::size_t frames_filled = 0;        // over all videos
  std::size_t unreadable_frames = 0;    // OpenPose JSON files read as no detection, over all videos
  std::string pats_out;                 // the PATS folder written
  std::string intervals_csv;            // path of the written cmu_intervals_df.csv
  std::size_t jobs = 0;
  double seconds = 0;
};

// Default PATS output folder for a raw root: "<parent of root>/<root name>_pats".
std::string default_raw_pats_out(const std::string& raw_root);

// Throws InputError when `raw_root` is not a folder or holds no video, or the output folder cannot
// be written; problems with single videos are recorded in the report instead.
RawIngestReport run_raw_ingest(const RawIngestOptions& options);

// The report as JSON: {pats_out, videos_ok, videos_failed, frames_filled, problems, seconds,
// videos: [{video, interval_id, split, ok, reason, h5, frames, source_frames, frames_without_speaker,
// frames_filled, unreadable_frames: [...], undecodable_frames, absent: [...], notes: [...]}]}.
nlohmann::json raw_ingest_report_json(const RawIngestReport& report);

}  // namespace zsm
