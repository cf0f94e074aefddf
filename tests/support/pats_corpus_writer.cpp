#include "tests/support/pats_corpus_writer.h"

#include <H5Cpp.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#include "storage/pats_h5.h"

namespace zsm::testing {

PatsInterval make_pats_interval(std::size_t frames, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  PatsInterval iv;
  const double seconds = static_cast<double>(frames) / kPatsFps;
  Array2D<double> data(frames, kPatsPoseColumns), norm(frames, kPatsPoseColumns), conf(frames, kPatsPoseColumns, 0.9);
  for (std::size_t t = 0; t < frames; ++t) {
    data.at(t, 0) = 640 + noise(rng);
    data.at(t, kPatsJoints) = 200 + noise(rng);
    for (int j = 1; j < kPatsJoints; ++j) {
      data.at(t, static_cast<std::size_t>(j)) = 20.0 * std::sin(0.1 * static_cast<double>(t) + j) + noise(rng);
      data.at(t, static_cast<std::size_t>(kPatsJoints + j)) = 30.0 * std::cos(0.1 * static_cast<double>(t) + j) + noise(rng);
    }
    for (int c = 0; c < kPatsPoseColumns; ++c)
      norm.at(t, static_cast<std::size_t>(c)) = (c == 0 || c == kPatsJoints) ? data.at(t, static_cast<std::size_t>(c))
                                                                              : 1.5 * data.at(t, static_cast<std::size_t>(c));
  }
  iv.pose_data = std::move(data);
  iv.pose_normalize = std::move(norm);
  iv.pose_confidence = std::move(conf);
  const auto mel_rows = static_cast<std::size_t>(std::lround(seconds * 100.0));
  const auto mel512_rows = static_cast<std::size_t>(std::lround(seconds * 44100.0 / 512.0));
  Array2D<float> m400(mel_rows, kLogMel400Bins), m512(mel512_rows, kLogMel512Bins);
  for (auto& v : m400.values) v = static_cast<float>(noise(rng) - 5.0);
  for (auto& v : m512.values) v = static_cast<float>(noise(rng) - 8.0);
  iv.log_mel_400 = std::move(m400);
  iv.log_mel_512 = std::move(m512);
  iv.silence = std::vector<std::int64_t>(2 * frames, 0);
  Array2D<float> bert(frames, kBertDim);
  for (auto& v : bert.values) v = static_cast<float>(0.1 * noise(rng));
  iv.text_bert = std::move(bert);
  std::vector<std::int64_t> tokens(frames);
  for (std::size_t t = 0; t < frames; ++t) tokens[t] = 1000 + static_cast<std::int64_t>(t / 5);
  iv.text_tokens = std::move(tokens);
  iv.attributes["generator"] = "zsm-pipeline tests";
  return iv;
}

std::string pats_interval_path(const std::string& root, const std::string& speaker, const std::string& id) {
  return (std::filesystem::path(root) / "processed" / speaker / (id + ".h5")).string();
}

std::vector<std::string> write_pats_corpus(const std::string& root, const std::vector<CorpusInterval>& intervals) {
  std::vector<IntervalRow> rows;
  std::vector<std::string> paths;
  double t0 = 0;
  std::uint32_t seed = 1;
  for (const auto& ci : intervals) {
    IntervalRow row;
    row.interval_id = ci.interval_id;
    row.speaker = ci.speaker;
    row.split = ci.split;
    row.start_time = t0;
    row.end_time = t0 + static_cast<double>(ci.frames) / kPatsFps;
    row.video_fn = ci.interval_id + ".mp4";
    t0 = row.end_time + 1.0;
    rows.push_back(row);
    const auto path = pats_interval_path(root, ci.speaker, ci.interval_id);
    write_pats_interval(path, make_pats_interval(ci.frames, seed++));
    paths.push_back(path);
  }
  std::filesystem::create_directories(root);
  write_intervals_csv((std::filesystem::path(root) / "cmu_intervals_df.csv").string(), rows);
  return paths;
}

void write_missing_intervals(const std::string& root, const std::vector<std::string>& ids) {
  H5::H5File file((std::filesystem::path(root) / "missing_intervals.h5").string(), H5F_ACC_TRUNC);
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  const hsize_t dims[1] = {ids.size()};
  H5::DataSet ds = file.createDataSet("intervals", type, H5::DataSpace(1, dims));
  std::vector<const char*> ptrs;
  for (const auto& id : ids) ptrs.push_back(id.c_str());
  if (!ptrs.empty()) ds.write(ptrs.data(), type);
}

void write_mixed_pats_corpus(const std::string& root) {
  namespace fs = std::filesystem;
  std::vector<CorpusInterval> rows;
  for (int i = 0; i < 8; ++i) {
    std::string id = "g";
    id += std::to_string(i);  // not "g" + ...: GCC 12 reports a false -Wrestrict there
    rows.push_back({id, i < 3 ? "oliver" : (i < 6 ? "bee" : "seth"), i % 4 ? "train" : "dev",
                    static_cast<std::size_t>(70 + 10 * i)});
  }
  rows.push_back({"nan", "seth", "train", 80});
  rows.push_back({"truncated", "seth", "train", 80});
  rows.push_back({"gone", "seth", "train", 80});
  rows.push_back({"skipme", "seth", "train", 80});
  write_pats_corpus(root, rows);
  auto bee = make_pats_interval(100, 50);
  bee.text_bert.reset();
  write_pats_interval(pats_interval_path(root, "bee", "g3"), bee);
  auto nan = make_pats_interval(80, 51);
  nan.log_mel_400->at(5, 5) = std::numeric_limits<float>::quiet_NaN();
  write_pats_interval(pats_interval_path(root, "seth", "nan"), nan);
  fs::resize_file(pats_interval_path(root, "seth", "truncated"), 2000);
  fs::remove(pats_interval_path(root, "seth", "gone"));
  write_pats_interval(pats_interval_path(root, "seth", "orphan"), make_pats_interval(80, 52));
  write_missing_intervals(root, {"skipme"});
}
}  // namespace zsm::testing
