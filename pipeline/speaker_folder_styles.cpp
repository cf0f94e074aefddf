#include "pipeline/speaker_folder_styles.h"

#include <algorithm>

#include "model/zsmstm_runner.h"

namespace zsm {

SpeakerFolderStyles speaker_folder_styles(const ZsmstmRunner& runner, const std::string& dir, const std::string& speaker,
                                          std::size_t hop, std::size_t batch) {
  SpeakerFolderStyles out;
  out.folder = read_speaker_folder_segments(dir, speaker, runner.info().config, hop);
  const auto& segments = out.folder.segments;
  batch = std::max<std::size_t>(1, batch);
  out.vectors.reserve(segments.size());
  for (std::size_t begin = 0; begin < segments.size(); begin += batch) {
    const std::size_t end = std::min(segments.size(), begin + batch);
    const std::vector<IntervalFeatures> part(segments.begin() + static_cast<std::ptrdiff_t>(begin),
                                             segments.begin() + static_cast<std::ptrdiff_t>(end));
    for (auto& s : runner.segment_styles(part)) out.vectors.push_back(std::move(s));
  }
  return out;
}

}  // namespace zsm
