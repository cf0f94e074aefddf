// Writes a checkpoint whose metadata claims another config than its weights were trained with (a
// hand-edited or mixed-up file that still passes the checksum), for the e2e tests of what the
// commands say about it:  zsm_checkpoint_config_swap IN.zsm OUT.zsm CONFIG_KEY INTEGER
#include <cstdio>
#include <exception>
#include <string>

#include <nlohmann/json.hpp>

#include "model/checkpoint_info.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s IN.zsm OUT.zsm CONFIG_KEY INTEGER\n", argv[0]);
    return 2;
  }
  try {
    const zsm::CheckpointFile file = zsm::read_checkpoint_file(argv[1]);
    auto meta = nlohmann::json::parse(file.metadata_json);
    meta.at("config")[argv[3]] = std::stoi(argv[4]);
    zsm::write_checkpoint_file(argv[2], meta.dump(), file.weights, file.optimizer_state);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
