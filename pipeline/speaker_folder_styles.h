#pragma once
// The style vectors of one speaker's segments read straight from a folder (speaker_folder.h),
// through a checkpoint's style encoder in batches: what `style add` enrols and what
// `synthesize --style-from` uses, so that both give the same style for the same folder.
#include <cstddef>
#include <string>
#include <vector>

#include "pipeline/speaker_folder.h"

namespace zsm {

class ZsmstmRunner;

struct SpeakerFolderStyles {
  SpeakerFolderSegments folder;              // its segments (and problems), as read
  std::vector<std::vector<float>> vectors;   // one per folder.segments, runner.style_dim() values each
};

// InputError naming the folder when no segment can be read (speaker_folder.h).
SpeakerFolderStyles speaker_folder_styles(const ZsmstmRunner& runner, const std::string& dir, const std::string& speaker,
                                          std::size_t hop, std::size_t batch = 32);

}  // namespace zsm
