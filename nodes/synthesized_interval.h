#pragma once
// The file `synthesize` writes (PATS layout, storage/pats_h5): the source interval's audio and text
// keys as they are, and a new pose:
//   pose/normalize (T, 104)  the generated joints (pose/normalize units); the neck (joint 0) is the
//                            source's own absolute neck of each frame; the joints the model does not
//                            predict are at the source interval's mean pose, attached to their
//                            nearest generated ancestor (pose/generated_pose_completion.h)
//   pose/data (T, 104)       the same in the SOURCE's pixel frame: the source's neck, the other
//                            joints scaled back by the source frame's own shoulder factor
//                            (pose/pose_normalization.h pats_normalized_to_source_pixels)
//   audio/log_mel_400, audio/log_mel_512, audio/silence, text/bert, text/tokens, text/w2v: copied
//   root attributes: generator, source_interval, source_speaker, source_path, style_spec,
//                    style_scale, checkpoint (content hash), checkpoint_config, windowing, frames,
//                    source_frames, rest_pose, note (when the text covers fewer frames than the pose)
// No pose/confidence: nothing was detected.
#include <cstddef>
#include <string>
#include <vector>

#include "core/array2d.h"
#include "core/pats_interval.h"

namespace zsm {

struct SynthesisProvenance {
  std::string source_interval, source_speaker, source_path;
  std::string style_spec;
  double style_scale = 1.0;
  std::string checkpoint_hash, checkpoint_config;
  std::string windowing;  // "segment 64, warm-up 16, cross-fade 16, hop 32"
  std::string note;
};

inline constexpr const char* kSynthesisGenerator = "zsm-pipeline synthesize";
inline constexpr const char* kSynthesisRestPose =
    "joints not generated: the source interval's mean pose/normalize, attached to the nearest generated ancestor; neck: the source's";

// `generated`: (T, 2 * joints.size()) from the model, T <= the source's pose frames. The source must
// hold pose/data and pose/normalize (zsm::Error otherwise).
PatsInterval make_synthesized_interval(const PatsInterval& source, const Array2D<float>& generated, const std::vector<int>& joints,
                                       const SynthesisProvenance& provenance);

// "0.7" style formatting of a scale for attributes and file names (shortest round-trip text).
std::string format_style_scale(double scale);

// The file `synthesize --pairs` writes a pair to in its --out folder: <source>__<style>[__x<scale>].h5,
// where every ASCII character but letters, digits, - . and _ (a mix's * and +, a vector's #, a
// path's /) is _. UTF-8 letters stay (王伟, Zoë), so names in other scripts stay apart.
std::string synthesis_pair_file_name(const std::string& source, const std::string& style, double scale);

}  // namespace zsm
