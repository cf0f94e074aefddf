#pragma once
// Structural checks of the ZS-MSTM modules through a torch-free interface (tests and benches do not
// include torch headers): output shapes on random inputs, the style statistics, and how far the
// generator's output at each frame moves when its input at one frame changes.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "model/model_config.h"
#include "model/style_modalities.h"

namespace zsm {

// "speech_frames", "speech_cls", "h_content", "h_style", "poses", "discriminator" -> shape.
std::map<std::string, std::vector<std::int64_t>> module_output_shapes(const ModelConfig& config, StyleModalities modalities,
                                                                      std::int64_t batch);

// The style_pose_statistics part of h_style for one segment of poses (frames x pose_dim, row by
// row), from a freshly initialised model: empty when the config has none.
std::vector<float> style_statistics_of(const ModelConfig& config, StyleModalities modalities, const std::vector<float>& pose);

// The generator's first output frame for `h_style` (style_dim values) with its last Linear
// zeroed: what it adds to its prediction whatever the content (the style's mean pose with
// style_pose_statistics, else 0).
std::vector<float> generator_output_without_its_out_layer(const ModelConfig& config, const std::vector<float>& h_style);

// The generator's poses (frames x pose_dim, row by row) for random inputs, weights and inputs
// drawn from `seed`: configs that differ only in output_smoothing give the same weights and inputs.
std::vector<float> generator_poses(const ModelConfig& config, std::uint64_t seed = 1);

// Per output frame, the largest |change| of the generator's output when its input (h_content) at
// `frame` only is perturbed.
std::vector<double> generator_change_per_frame(const ModelConfig& config, int frame, std::uint64_t seed = 1);

}  // namespace zsm
