#pragma once
// The segments of one speaker read straight from a folder, for zero-shot use (`style add --from`,
// `synthesize --style-from`): nothing is catalogued and nothing is trained.
//
// CONTRACT: the declaration below is what `style add` and `synthesize --style-from` are written
// against; the implementation may add to it, not change it.
#include <cstddef>
#include <string>
#include <vector>

#include "model/interval_features.h"
#include "model/model_config.h"

namespace zsm {

struct SpeakerFolderSegments {
  std::string speaker;
  std::vector<IntervalFeatures> segments;  // config.segment_frames each, raw (un-normalised) features,
                                           // cut exactly as `ingest` + `style build` cut them
  std::vector<std::size_t> first_frames;   // of each segment in its interval (parallel to segments)
  std::vector<std::string> problems;       // files that could not be used, with their reasons
  // Segments of usable intervals left out because text/bert ends before them (the style encoder
  // reads text), and how many intervals lost some that way: as `style build` leaves them out.
  std::size_t segments_without_text = 0, intervals_with_short_text = 0;
};

// `dir` is a PATS-layout folder (cmu_intervals_df.csv + processed/<speaker>/...: the speaker's
// intervals there, every split) or a raw speaker folder (<dir>/<speaker>/videos + OpenPose JSON, or
// <dir> itself holding the videos), which is first converted with raw ingest into a temporary PATS
// folder. `speaker` empty: the folder must hold exactly one speaker. InputError naming the folder
// when no segment can be read.
SpeakerFolderSegments read_speaker_folder_segments(const std::string& dir, const std::string& speaker,
                                                   const ModelConfig& config, std::size_t hop);

}  // namespace zsm
