// Writes seed inputs for the fuzz targets with the project's own writers: an intervals CSV, a
// word-timings CSV, .npy files, a checkpoint (with metadata that parses) and a small PATS interval
// HDF5 file. Usage: zsm_fuzz_make_seeds OUT_DIR (makes OUT_DIR/<target>/...).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "media/npy.h"
#include "model/checkpoint_info.h"
#include "model/model_config.h"
#include "model/style_modalities.h"
#include "storage/intervals_csv.h"
#include "storage/pats_h5.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: zsm_fuzz_make_seeds OUT_DIR\n";
    return 2;
  }
  const fs::path out = argv[1];
  for (const char* d : {"intervals_csv", "word_timings_csv", "npy", "checkpoint", "pats_image"})
    fs::create_directories(out / d);

  std::vector<zsm::IntervalRow> rows(2);
  rows[0] = {"iv-0001", "oliver", 12.5, 20.25, "https://www.youtube.com/watch?v=x", "x.mp4", "train", 0};
  rows[1] = {"iv-0002", "al,mo \"q\"", 0, 3, "", "y.mkv", "dev", 0};
  zsm::write_intervals_csv((out / "intervals_csv" / "writer.csv").string(), rows);

  std::ofstream((out / "word_timings_csv" / "words.csv").string())
      << "word,start,end\nhello,0.10,0.42\nworld,0.50,0.93\n";
  std::ofstream((out / "word_timings_csv" / "reordered.csv").string())
      << "end,confidence,word,start\n1.5,0.9,\"a, b\",1.0\n";

  zsm::Array2D<float> a(3, 4);
  for (std::size_t i = 0; i < a.values.size(); ++i) a.values[i] = static_cast<float>(i) * 0.5f;
  zsm::write_npy_float32((out / "npy" / "float32_3x4.npy").string(), a);
  zsm::write_npy_float32((out / "npy" / "float32_0x1.npy").string(), zsm::Array2D<float>(0, 1));

  const zsm::ModelConfig config;
  const std::string metadata = std::string("{\"config\":") + zsm::model_config_to_json(config) +
                               ",\"style_modalities\":\"" +
                               zsm::style_modalities_to_string(zsm::parse_style_modalities("pose")) +
                               "\",\"normalization\":{\"text_mean\":[0],\"text_std\":[1],\"mel_mean\":[0],"
                               "\"mel_std\":[1],\"pose_mean\":[0,0],\"pose_std\":[1,1]},"
                               "\"training_state\":{\"steps\":3,\"epochs\":1}}";
  zsm::write_checkpoint_file((out / "checkpoint" / "tiny.zsmstm").string(), metadata, "weights", "adam");
  std::ofstream((out / "checkpoint" / "metadata.json").string()) << metadata;

  zsm::PatsInterval interval;
  interval.pose_data = zsm::Array2D<double>(2, zsm::kPatsPoseColumns, 1.5);
  interval.pose_normalize = zsm::Array2D<double>(2, zsm::kPatsPoseColumns, 0.25);
  zsm::write_pats_interval((out / "pats_image" / "tiny.h5").string(), interval);
  return 0;
}
