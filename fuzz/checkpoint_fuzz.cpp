// ZS-MSTM checkpoint header (model/checkpoint_info.h), torch-free: the whole file through
// read_checkpoint_info (magic, version, lengths, hashes, metadata), and the input as metadata JSON
// through parse_checkpoint_metadata (which a mutated file rarely reaches past its hashes), and as a
// --config file through model_config_from_json (the config inside the metadata is one).
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "fuzz/fuzz_common.h"
#include "model/checkpoint_info.h"
#include "model/model_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = zsm_fuzz::write_scratch(".zsmstm", data, size);
  try {
    (void)zsm::read_checkpoint_info(path);
  } catch (const zsm::Error&) {
  }
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    zsm::CheckpointInfo info;
    zsm::parse_checkpoint_metadata(text, "fuzz.zsmstm", info);
  } catch (const zsm::Error&) {
  }
  try {
    (void)zsm::model_config_from_json(text, "fuzz.json");
  } catch (const zsm::Error&) {
  }
  return 0;
}
