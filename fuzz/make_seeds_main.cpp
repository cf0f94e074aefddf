// Writes seed inputs for the fuzz targets with the project's own writers: an intervals CSV, a
// word-timings CSV, .npy files, a checkpoint (with metadata that parses) and PATS interval HDF5
// files (every key, as write_pats_interval writes them; one chunked and compressed, as h5py writes
// with compression, so that the probe's HDF5 read path is seeded too; one with float tokens), and
// pairs files as the three commands take them.
// Usage: zsm_fuzz_make_seeds OUT_DIR (makes OUT_DIR/<target>/...).
#include <H5Cpp.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "media/npy.h"
#include "model/checkpoint_info.h"
#include "model/model_config.h"
#include "model/style_modalities.h"
#include "storage/intervals_csv.h"
#include "storage/pats_h5.h"

namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_file(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

// The writer's float32 file with another dtype and shape in its header (same header length, so
// numpy's 64-byte alignment stays), and data of that size.
void write_npy_variant(const fs::path& p, const std::string& float_file, const std::string& descr,
                       const std::string& shape, std::size_t data_bytes) {
  std::string header = float_file.substr(0, 10 + (static_cast<unsigned char>(float_file[8]) |
                                                  (static_cast<unsigned char>(float_file[9]) << 8)));
  const std::string dict = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
  std::string padded = dict + std::string(header.size() - 10 - dict.size() - 1, ' ') + "\n";
  header.replace(10, padded.size(), padded);
  std::string data(data_bytes, '\0');
  for (std::size_t i = 0; i < data_bytes; ++i) data[i] = static_cast<char>(i % 7);
  write_file(p, header + data);
}

template <typename T>
zsm::Array2D<T> ramp(std::size_t rows, std::size_t cols) {
  zsm::Array2D<T> a(rows, cols);
  for (std::size_t i = 0; i < a.values.size(); ++i) a.values[i] = static_cast<T>(i % 17) * static_cast<T>(0.25);
  return a;
}

// pose/data (2, 104) as float32, chunked and deflate-compressed, and text/tokens as int32.
void write_chunked_pats(const fs::path& p) {
  H5::H5File file(p.string(), H5F_ACC_TRUNC);
  H5::Group pose = file.createGroup("pose");
  const hsize_t dims[2] = {2, zsm::kPatsPoseColumns};
  const hsize_t chunk[2] = {1, zsm::kPatsPoseColumns};
  H5::DSetCreatPropList props;
  props.setChunk(2, chunk);
  props.setDeflate(6);
  const auto values = ramp<float>(2, zsm::kPatsPoseColumns);
  H5::DataSet ds = file.createDataSet("pose/data", H5::PredType::NATIVE_FLOAT, H5::DataSpace(2, dims), props);
  ds.write(values.values.data(), H5::PredType::NATIVE_FLOAT);
  H5::Group text = file.createGroup("text");
  const hsize_t n[1] = {3};
  const std::int32_t tokens[3] = {101, 7592, 102};
  file.createDataSet("text/tokens", H5::PredType::NATIVE_INT32, H5::DataSpace(1, n))
      .write(tokens, H5::PredType::NATIVE_INT32);
}

// text/tokens as float64 (as h5py writes a float array), with a fraction in it: the probe's
// whole-number path.
void write_float_tokens_pats(const fs::path& p) {
  H5::H5File file(p.string(), H5F_ACC_TRUNC);
  H5::Group text = file.createGroup("text");
  const hsize_t n[1] = {3};
  const double tokens[3] = {101, 7592.5, 102};
  file.createDataSet("text/tokens", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, n)).write(tokens, H5::PredType::NATIVE_DOUBLE);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: zsm_fuzz_make_seeds OUT_DIR\n";
    return 2;
  }
  const fs::path out = argv[1];
  for (const char* d : {"intervals_csv", "pairs_csv", "word_timings_csv", "npy", "checkpoint", "pats_image"})
    fs::create_directories(out / d);

  std::vector<zsm::IntervalRow> rows(2);
  rows[0] = {"iv-0001", "oliver", 12.5, 20.25, "https://www.youtube.com/watch?v=x", "x.mp4", "train", 0};
  rows[1] = {"iv-0002", "al,mo \"q\"", 0, 3, "", "y.mkv", "dev", 0};
  zsm::write_intervals_csv((out / "intervals_csv" / "writer.csv").string(), rows);
  // As pandas writes cmu_intervals_df.csv: an unnamed index column first.
  write_file(out / "intervals_csv" / "pandas.csv",
             ",dataset,delta_time,end_time,interval_id,speaker,start_time,video_fn,video_link\n"
             "0,train,0 days 00:00:07.750000,0 days 00:00:20.250000,iv-1,oliver,0 days 00:00:12.500000,x.mp4,\n"
             "1,test,7.5,1:02:03.5,iv-2,bee,61.25,y.mp4,https://x\n");

  // The three commands' pairs files: a corpus' eval_pairs.csv, synthesize's, a study's, headerless.
  write_file(out / "pairs_csv" / "eval_pairs.csv",
             "source_interval,source_speaker,target_speaker,condition,file\n"
             "102003,syn_nimble,syn_ivory,seen,counterfactuals/102003__syn_ivory.h5\n");
  write_file(out / "pairs_csv" / "synthesize.csv", ",Source,STYLE,style_scale\n0,42.0,ann*0.5+bob*0.5,1.5\n1,43,#7,\n");
  write_file(out / "pairs_csv" / "study.csv", "reference,style,source\r\n77,seth,42\r\n\"7\n8\",x,9\r\n");
  write_file(out / "pairs_csv" / "headerless.csv", "# by hand\n\n42,ann\n43,bob,unseen\n44,cy,seen,extra\n");

  write_file(out / "word_timings_csv" / "words.csv", "word,start,end\nhello,0.10,0.42\nworld,0.50,0.93\n");
  write_file(out / "word_timings_csv" / "reordered.csv", "end,confidence,word,start\r\n1.5,0.9,\"a, b\",1.0\r\n");

  zsm::write_npy_float32((out / "npy" / "float32_3x4.npy").string(), ramp<float>(3, 4));
  zsm::write_npy_float32((out / "npy" / "float32_0x1.npy").string(), zsm::Array2D<float>(0, 1));
  const std::string f32 = read_file(out / "npy" / "float32_3x4.npy");
  write_npy_variant(out / "npy" / "float64_2x3.npy", f32, "<f8", "(2, 3)", 48);
  write_npy_variant(out / "npy" / "int64_5.npy", f32, "<i8", "(5,)", 40);
  write_npy_variant(out / "npy" / "int32_4.npy", f32, "<i4", "(4,)", 16);
  write_npy_variant(out / "npy" / "float32_scalar.npy", f32, "<f4", "()", 4);

  const zsm::ModelConfig config = zsm::ModelConfig::cpu();
  const std::string metadata = std::string("{\"config\":") + zsm::model_config_to_json(config) +
                               ",\"style_modalities\":\"" +
                               zsm::style_modalities_to_string(zsm::parse_style_modalities("text,pose")) +
                               "\",\"normalization\":{\"text_mean\":[0],\"text_std\":[1],\"mel_mean\":[0],"
                               "\"mel_std\":[1],\"pose_mean\":[0,0],\"pose_std\":[1,1]},"
                               "\"training_state\":{\"steps\":3,\"epochs\":1}}";
  zsm::write_checkpoint_file((out / "checkpoint" / "tiny.zsmstm").string(), metadata, "weights", "adam");
  write_file(out / "checkpoint" / "metadata.json", metadata);
  write_file(out / "checkpoint" / "config.json", zsm::model_config_to_json(zsm::ModelConfig::paper()));

  zsm::PatsInterval interval;
  interval.pose_data = ramp<double>(2, zsm::kPatsPoseColumns);
  interval.pose_normalize = ramp<double>(2, zsm::kPatsPoseColumns);
  interval.pose_confidence = ramp<double>(2, zsm::kPatsPoseColumns);
  interval.log_mel_400 = ramp<float>(3, zsm::kLogMel400Bins);
  interval.log_mel_512 = ramp<float>(2, zsm::kLogMel512Bins);
  interval.silence = std::vector<std::int64_t>{0, 1, 1};
  interval.text_bert = ramp<float>(1, zsm::kBertDim);
  interval.text_tokens = std::vector<std::int64_t>{101, 102};
  interval.text_w2v = ramp<double>(1, 300);
  interval.attributes["generator"] = "zsm_fuzz_make_seeds";
  zsm::write_pats_interval((out / "pats_image" / "all_keys.h5").string(), interval);
  zsm::PatsInterval pose_only;
  pose_only.pose_data = ramp<double>(2, zsm::kPatsPoseColumns);
  pose_only.pose_normalize = zsm::Array2D<double>(0, zsm::kPatsPoseColumns);
  zsm::write_pats_interval((out / "pats_image" / "pose_only.h5").string(), pose_only);
  write_chunked_pats(out / "pats_image" / "chunked_deflate.h5");
  write_float_tokens_pats(out / "pats_image" / "float_tokens.h5");
  return 0;
}
