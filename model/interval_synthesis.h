#pragma once
// Whole-interval synthesis: the content (text/bert and log-mel rows, never the pose) of an interval
// of any length gestured in one style vector, from a model that works on windows of exactly
// config.segment_frames (S = 64) frames. Torch-free: runs on ZsmstmRunner::generate_batch.
//
// Windowing (why): the generator's decoder is causal, so the first frames of a window are
// predicted with little pose context (and the content encoder, which attends both ways, has no
// future past a window's end). Windows of S frames start every hop = S - warmup - crossfade frames
// (64: warmup 16, crossfade 16, hop 32), the last one aligned to the end of the interval. Every
// window but the first gives no weight to its first `warmup` frames, then fades in over `crossfade`
// frames with a raised cosine while the window before fades out over its last `crossfade` frames
// with the complementary weight (every window but the last). Each output frame is the weighted
// mean of the windows covering it; at the regular hop the weights sum to 1 exactly, at the last
// (end-aligned) window they are normalised. A frame is therefore never taken from the first
// `warmup` frames of a later window, and the seams are C1-smooth blends instead of jumps.
//
// Intervals shorter than S: the inputs are padded to S by repeating the last frame (its text row
// and mel window: the last sound and word held, which keeps the inputs inside the training
// distribution, unlike zeros), and the output is cut back to the interval's frames.
#include <cstddef>
#include <vector>

#include "model/interval_features.h"
#include "core/array2d.h"

namespace zsm {

class ZsmstmRunner;

struct SynthesisWindowing {
  std::size_t segment = 64;   // S: the model's window (config.segment_frames)
  std::size_t warmup = 16;    // frames of a later window given no weight
  std::size_t crossfade = 16; // frames over which two windows blend
  std::size_t hop() const { return segment - warmup - crossfade; }
  // Throws zsm::Error unless 1 <= crossfade <= hop and warmup + 2 * crossfade <= segment.
  void validate() const;
};

// S / 4 warm-up and S / 4 cross-fade (hop S / 2): 16, 16 and 32 for S = 64.
SynthesisWindowing default_windowing(std::size_t segment);

// First frames of the windows covering `frames` frames: 0, hop, 2 hop, ... and a last one at
// frames - S (when it is not already a start). {0} when frames <= S. Empty when frames == 0.
std::vector<std::size_t> synthesis_window_starts(std::size_t frames, const SynthesisWindowing& w);

// Weight of frame i (0 <= i < S) of window k of n (see above).
double synthesis_window_weight(std::size_t i, std::size_t k, std::size_t n, const SynthesisWindowing& w);

// Blends window outputs (S rows each, equal columns) placed at `starts` into `frames` rows.
// With one window of S rows and frames < S, returns its first `frames` rows.
Array2D<float> blend_synthesis_windows(const std::vector<Array2D<float>>& windows, const std::vector<std::size_t>& starts,
                                       std::size_t frames, const SynthesisWindowing& w);

// The model inputs of window [first, first + S) of `content`: text and mel rows (past the end, the
// last frame repeated); the pose is zeros of the right shape (the model never reads it).
IntervalFeatures synthesis_window_input(const IntervalFeatures& content, std::size_t first, std::size_t segment,
                                        std::size_t pose_dim);

// One synthesis request: `content.frames()` frames (min of its text and mel rows are used), in
// `style` (runner.style_dim() values).
struct SynthesisRequest {
  const IntervalFeatures* content = nullptr;
  const std::vector<float>* style = nullptr;
};

// Poses (frames, 2J) in pose/normalize units, one per request, in order. All windows of all
// requests go through generate_batch in batches of at most `max_batch` windows. Throws zsm::Error
// for an empty content or a style of the wrong size.
std::vector<Array2D<float>> synthesize_intervals(const ZsmstmRunner& runner, const std::vector<SynthesisRequest>& requests,
                                                 std::size_t max_batch = 32);
// The same with another windowing (its segment must be the model's).
std::vector<Array2D<float>> synthesize_intervals(const ZsmstmRunner& runner, const std::vector<SynthesisRequest>& requests,
                                                 const SynthesisWindowing& windowing, std::size_t max_batch = 32);
Array2D<float> synthesize_interval(const ZsmstmRunner& runner, const IntervalFeatures& content, const std::vector<float>& style,
                                   std::size_t max_batch = 32);

}  // namespace zsm
