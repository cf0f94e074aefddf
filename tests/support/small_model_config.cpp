#include "tests/support/small_model_config.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "tests/support/temp_dir.h"

namespace zsm::testing {

void write_small_model_config(const std::string& path, int width, int train_hop, int epochs) {
  const auto source = std::filesystem::path(source_dir()) / "configs" / "cpu.json";
  std::ifstream in(source);
  if (!in) throw std::runtime_error("cannot read " + source.string());
  std::stringstream text;
  text << in.rdbuf();
  auto config = nlohmann::json::parse(text.str());
  config["name"] = "small";
  config["speech_dim"] = width;
  config["speech_layers"] = 1;
  config["speech_ff_dim"] = 2 * width;
  config["text_proj_dim"] = width / 2;
  config["style_lstm_layers"] = 1;
  config["style_lstm_hidden"] = width;
  config["d_model"] = width;
  config["decoder_ff_dim"] = 2 * width;
  config["dis_hidden"] = width;
  config["batch_size"] = 8;
  config["train_hop"] = train_hop;
  config["epochs"] = epochs;
  std::ofstream(path) << config.dump(2);
}

}  // namespace zsm::testing
