#pragma once
// The shipped configs/cpu.json made small (what a user would do to try the model quickly), for
// tests that train a model with the real binary: `width` sets the transformer width (d_model,
// speech_dim, the style LSTM); the feed-forward sizes are twice it.
#include <string>

namespace zsm::testing {

// Writes the config as JSON to `path`. `train_hop` is the frames between training windows.
void write_small_model_config(const std::string& path, int width = 16, int train_hop = 64, int epochs = 1);

}  // namespace zsm::testing
