// The style bank and `synthesize` end to end with the real binary, on a small synthetic corpus and
// a small model trained in the test: a bank built from the catalog, one unseen speaker enrolled
// zero-shot from its folder, a whole interval synthesized in a bank style and in a folder's style,
// pairs, and every bad input the issue names (each a clear message, exit status 1 or 2, nothing
// written half).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "storage/intervals_csv.h"
#include "storage/pats_h5.h"
#include "storage/catalog.h"
#include "tests/support/small_model_config.h"
#include "tests/support/temp_dir.h"

namespace zsm::testing {
namespace {

namespace fs = std::filesystem;

class SynthesizeE2e : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("zsm_synthesize_e2e");
    write_small_model_config((dir() / "small.json").string());
    std::string out;
    ASSERT_EQ(zsm("-q synth-corpus --out " + corpus() +
                      " --speakers 3 --unseen 1 --minutes-per-speaker 0.4 --seed 6 --no-audio-files --threads 2",
                  &out),
              0)
        << out;
    ASSERT_EQ(zsm("-q ingest " + corpus() + " --db " + db(), &out), 0) << out;
    ASSERT_EQ(zsm("-q train --db " + db() + " --config " + (dir() / "small.json").string() + " --out " + model() + " --threads 1",
                  &out),
              0)
        << out;
    std::ifstream speakers(fs::path(corpus()) / "manifests" / "speakers.csv");
    std::string line;
    std::getline(speakers, line);  // speaker,condition
    while (std::getline(speakers, line)) {
      const auto comma = line.find(',');
      (line.substr(comma + 1) == "unseen" ? unseen_ : seen_).push_back(line.substr(0, comma));
    }
    ASSERT_EQ(seen_.size(), 2u);
    ASSERT_EQ(unseen_.size(), 1u);
    std::ifstream intervals(fs::path(corpus()) / "cmu_intervals_df.csv");
    std::getline(intervals, line);
    while (std::getline(intervals, line)) {
      const auto comma = line.find(',');
      const auto speaker = line.substr(comma + 1, line.find(',', comma + 1) - comma - 1);
      if (speaker == seen_[0] && source_.empty()) source_ = line.substr(0, comma);
    }
    ASSERT_FALSE(source_.empty());
    ASSERT_EQ(zsm("-q style build --db " + db() + " --model " + model() + " --bank " + bank() + " --speakers " + seen_[0] + "," +
                      seen_[1],
                  &out),
              0)
        << out;
    ASSERT_EQ(zsm("-q style add --bank " + bank() + " --model " + model() + " --speaker " + unseen_[0] + " --from " + corpus(), &out), 0)
        << out;
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path dir() { return dir_->path(); }
  static std::string corpus() { return (dir() / "corpus").string(); }
  static std::string db() { return (dir() / "catalog.db").string(); }
  static std::string model() { return (dir() / "small.zsm").string(); }
  static std::string bank() { return (dir() / "bank.db").string(); }
  static int zsm(const std::string& args, std::string* out) { return run_command(binary_path() + " " + args, out, true); }
  static std::string synth(const std::string& rest) {
    return "synthesize --db " + db() + " --model " + model() + " --threads 1 " + rest;
  }
  static TempDir* dir_;
  static std::vector<std::string> seen_, unseen_;
  static std::string source_;
};
TempDir* SynthesizeE2e::dir_ = nullptr;
std::vector<std::string> SynthesizeE2e::seen_, SynthesizeE2e::unseen_;
std::string SynthesizeE2e::source_;

TEST_F(SynthesizeE2e, WholeIntervalInAnUnseenSpeakersBankStyleIsAPatsFileNamingItsProvenance) {
  const std::string out_h5 = (dir() / "transfer.h5").string();
  std::string out;
  ASSERT_EQ(zsm(synth("--source " + source_ + " --style " + unseen_[0] + " --bank " + bank() + " --out " + out_h5 + " --json"), &out), 0)
      << out;
  const auto interval = read_pats_interval(out_h5);
  const auto source = read_pats_interval((fs::path(corpus()) / "processed" / seen_[0] / (source_ + ".h5")).string());
  ASSERT_TRUE(interval.pose_data && source.pose_data);
  EXPECT_EQ(interval.pose_data->rows, source.pose_data->rows);  // the whole interval
  EXPECT_EQ(interval.pose_data->cols, source.pose_data->cols);
  ASSERT_TRUE(interval.log_mel_400 && source.log_mel_400);
  EXPECT_EQ(interval.log_mel_400->values, source.log_mel_400->values);  // the source's audio keys copied
  EXPECT_EQ(interval.attributes.at("source_interval"), source_);
  EXPECT_EQ(interval.attributes.at("style_spec"), unseen_[0]);
  EXPECT_FALSE(interval.attributes.at("checkpoint").empty());
  // Not the source's own pose: its content, another style.
  EXPECT_NE(interval.pose_data->values, source.pose_data->values);
}

// -q works after the command too, as users put it at the end of a line they already have.
TEST_F(SynthesizeE2e, QuietAfterTheCommandSilencesItsInfoLines) {
  std::string out;
  ASSERT_EQ(zsm(synth("--source " + source_ + " --style " + unseen_[0] + " --bank " + bank() + " --out " + (dir() / "quiet.h5").string() +
                      " -q"),
                &out),
            0)
      << out;
  EXPECT_EQ(out.find("synthesize:"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir() / "quiet.h5"));
}

TEST_F(SynthesizeE2e, StyleFromAFolderIsTheEnrolledStyle) {
  // --style-from reads the folder as `style add` did: the same style vector, so the same output.
  const std::string from_bank = (dir() / "bank_style.h5").string(), from_folder = (dir() / "folder_style.h5").string();
  std::string out;
  ASSERT_EQ(zsm(synth("--source " + source_ + " --style " + unseen_[0] + " --bank " + bank() + " --out " + from_bank), &out), 0) << out;
  ASSERT_EQ(zsm(synth("--source " + source_ + " --style-from " + corpus() + " --style-speaker " + unseen_[0] + " --out " + from_folder),
                &out),
            0)
      << out;
  const auto a = read_pats_interval(from_bank), b = read_pats_interval(from_folder);
  ASSERT_TRUE(a.pose_data && b.pose_data);
  ASSERT_EQ(a.pose_data->values.size(), b.pose_data->values.size());
  for (std::size_t i = 0; i < a.pose_data->values.size(); ++i) ASSERT_NEAR(a.pose_data->values[i], b.pose_data->values[i], 1e-3) << i;
}

// A folder with a file that cannot be used: the style is the other files' mean (as `style add`
// enrols it), the output is written, and the file is named: exit 1, not a full success.
TEST_F(SynthesizeE2e, StyleFromAFolderWithABadFileSaysSoAndExitsOne) {
  const fs::path folder = dir() / "folder_with_bad";
  fs::remove_all(folder);
  fs::create_directories(folder / "processed" / unseen_[0]);
  std::ifstream csv_in(fs::path(corpus()) / "cmu_intervals_df.csv");
  std::ofstream csv_out(folder / "cmu_intervals_df.csv");
  std::string line, broken_id;
  std::getline(csv_in, line);
  csv_out << line << "\n";
  const auto header = split_csv_line(line);
  const auto col = [&](const char* name) { return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin()); };
  while (std::getline(csv_in, line)) {
    const auto f = split_csv_line(line);
    if (f.size() <= col("speaker") || f[col("speaker")] != unseen_[0]) continue;
    csv_out << line << "\n";
    const fs::path from = fs::path(corpus()) / "processed" / unseen_[0] / (f[col("interval_id")] + ".h5");
    const fs::path to = folder / "processed" / unseen_[0] / from.filename();
    if (broken_id.empty()) {
      broken_id = f[col("interval_id")];
      std::ofstream(to) << "not HDF5";
    } else {
      fs::copy_file(from, to);
    }
  }
  csv_out.close();
  ASSERT_FALSE(broken_id.empty());
  const std::string out_h5 = (dir() / "from_bad_folder.h5").string();
  std::string out;
  EXPECT_EQ(zsm(synth("--source " + source_ + " --style-from " + folder.string() + " --out " + out_h5 + " --json"), &out), 1) << out;
  EXPECT_TRUE(fs::exists(out_h5));
  EXPECT_NE(out.find(broken_id + ".h5"), std::string::npos) << out;
  EXPECT_NE(out.find("\"problems\":[\"--style-from: "), std::string::npos) << out;
  // The one output was written: the folder's bad file is no failed output.
  EXPECT_NE(out.find("synthesize: 1 written, 0 failed; the style is the mean of the rest of --style-from, 1 of its files could not be used"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("\"failed\":0"), std::string::npos) << out;
}

TEST_F(SynthesizeE2e, PairsWriteOneFilePerPairAndABadPairIsRecordedWhileTheRestGoOn) {
  const fs::path pairs = dir() / "pairs.csv";
  std::ofstream(pairs) << "source,style,style_scale\n"
                       << source_ << "," << unseen_[0] << ",1\n"
                       << source_ << "," << seen_[1] << "*0.5+" << unseen_[0] << "*0.5,1.5\n"
                       << "no_such_interval," << seen_[1] << ",1\n"
                       << source_ << ",,1\n"  // no style: a bad row, counted with the failed pairs
                       << source_ << "," << unseen_[0] << ",1\n"  // line 6: line 2 again
                       // line 7: another style whose file name is the mix's of line 3
                       << source_ << "," << seen_[1] << "_0.5_" << unseen_[0] << "_0.5,1.5\n";
  const fs::path outdir = dir() / "pairs_out";
  std::string out;
  EXPECT_EQ(run_command(binary_path() + " " + synth("--pairs " + pairs.string() + " --bank " + bank() + " --out " + outdir.string() + " --json"),
                        &out),
            1)
      << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["ok"], false);  // a boolean, as in every command's --json
  EXPECT_EQ(j["written"], 2);
  EXPECT_EQ(j["failed"], 4);
  EXPECT_NE(out.find("line 6 repeats an earlier pair"), std::string::npos) << out;
  EXPECT_NE(out.find("would write the file of line 3 (style " + seen_[1] + "*0.5+" + unseen_[0] + "*0.5)"), std::string::npos) << out;
  EXPECT_EQ(j["problems"].size(), 1u);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(outdir)) files += e.path().extension() == ".h5";
  EXPECT_EQ(files, 2u);

  // evaluate's layout (and a corpus' eval_pairs.csv) reads as it is: source_interval, target_speaker.
  const fs::path eval_pairs = dir() / "eval_layout_pairs.csv";
  std::ofstream(eval_pairs) << "source_interval,source_speaker,target_speaker,condition\n" << source_ << ",someone," << unseen_[0] << ",unseen\n";
  const fs::path eval_out = dir() / "eval_layout_out";
  out.clear();
  EXPECT_EQ(run_command(binary_path() + " -q " + synth("--pairs " + eval_pairs.string() + " --bank " + bank() + " --out " + eval_out.string()),
                        &out, true),
            0)
      << out;
  std::size_t eval_files = 0;
  for (const auto& e : fs::directory_iterator(eval_out)) eval_files += e.path().extension() == ".h5";
  EXPECT_EQ(eval_files, 1u) << out;
}

// --shard: every pair is written by exactly one of the shards, and together they write what one
// run writes (each pair's shard is that of its output file's name).
TEST_F(SynthesizeE2e, PairsShardsWriteEachPairOnceAndTogetherWhatOneRunWrites) {
  const fs::path pairs = dir() / "shard_pairs.csv";
  {
    std::ofstream csv(pairs);
    csv << "source,style,style_scale\n";
    for (const char* scale : {"0.5", "1", "1.5", "2"})
      for (const auto& style : {unseen_[0], seen_[1]}) csv << source_ << "," << style << "," << scale << "\n";
  }
  const auto written = [](const fs::path& folder) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(folder)) names.insert(e.path().filename().string());
    return names;
  };
  std::string out;
  ASSERT_EQ(run_command(binary_path() + " -q " + synth("--pairs " + pairs.string() + " --bank " + bank() + " --out " +
                                                         (dir() / "whole").string()),
                        &out),
            0)
      << out;
  std::size_t sum = 0;
  for (int i = 0; i < 3; ++i) {
    const fs::path folder = dir() / ("shard" + std::to_string(i));
    out.clear();
    ASSERT_EQ(run_command(binary_path() + " -q " + synth("--pairs " + pairs.string() + " --bank " + bank() + " --out " +
                                                           folder.string() + " --shard " + std::to_string(i) + "/3 --json"),
                          &out),
              0)
        << out;
    const auto names = written(folder);
    sum += names.size();
    for (const auto& name : names) {
      EXPECT_TRUE(written(dir() / "whole").count(name)) << name;
      for (int k = 0; k < i; ++k) EXPECT_FALSE(written(dir() / ("shard" + std::to_string(k))).count(name)) << name;
    }
  }
  EXPECT_EQ(sum, 8u);
  EXPECT_EQ(written(dir() / "whole").size(), 8u);
  EXPECT_EQ(run_command(binary_path() + " " + synth("--source " + source_ + " --style " + unseen_[0] + " --bank " + bank() +
                                                    " --out " + (dir() / "x.h5").string() + " --shard 0/2"),
                        &out, true),
            2);
}

TEST_F(SynthesizeE2e, BadInputsSayWhatAndWriteNothing) {
  const std::string out_h5 = (dir() / "never.h5").string();
  std::string out;
  // An unknown speaker.
  EXPECT_EQ(zsm(synth("--source " + source_ + " --style nobody --bank " + bank() + " --out " + out_h5), &out), 1) << out;
  EXPECT_NE(out.find("nobody"), std::string::npos) << out;
  // --out of the other mode: a folder for one pair, a file for --pairs. Usage errors, before inference.
  out.clear();
  EXPECT_EQ(zsm(synth("--source " + source_ + " --style " + unseen_[0] + " --bank " + bank() + " --out " + dir().string()), &out), 2) << out;
  EXPECT_NE(out.find(dir().string() + " is a folder: with --source, --out is the .h5 file to write"), std::string::npos) << out;
  // An mp4 name for the HDF5 it writes: a usage error (render makes the mp4), nothing written.
  EXPECT_EQ(zsm(synth("--source " + source_ + " --style " + unseen_[0] + " --bank " + bank() + " --out " + (dir() / "x.mp4").string()), &out),
            2)
      << out;
  EXPECT_NE(out.find("name it .h5"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir() / "x.mp4"));
  const fs::path pairs = dir() / "bad-out-pairs.csv";
  std::ofstream(pairs) << "source,style\n" << source_ << "," << unseen_[0] << "\n";
  const std::string a_file = (dir() / "a-file.txt").string();
  std::ofstream(a_file) << "a file";
  out.clear();
  EXPECT_EQ(zsm(synth("--pairs " + pairs.string() + " --bank " + bank() + " --out " + a_file), &out), 2) << out;
  EXPECT_NE(out.find(a_file + " is a file: with --pairs, --out is a folder"), std::string::npos) << out;
  EXPECT_EQ(out.find("synthesize: model"), std::string::npos) << out;  // refused before the model is loaded
  // Another file where the catalogued source was (copied over it since the ingest): refused, not
  // synthesized and labelled as the catalogued interval. A copy of the corpus, by --corpus-root.
  {
    const fs::path copy = dir() / "swapped_corpus";
    fs::copy(corpus(), copy, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    const Catalog catalog = Catalog::open_read_only(db());
    std::string source_file, other_file;
    std::size_t source_frames = 0;
    for (const auto& iv : catalog.intervals())
      if (iv.interval_id == source_) {
        source_file = iv.path;
        source_frames = iv.frames;
      }
    for (const auto& iv : catalog.intervals())
      if (iv.frames != source_frames && other_file.empty()) other_file = iv.path;
    ASSERT_FALSE(other_file.empty());
    fs::copy_file(copy / other_file, copy / source_file, fs::copy_options::overwrite_existing);
    out.clear();
    EXPECT_EQ(zsm(synth("--source " + source_ + " --style " + unseen_[0] + " --bank " + bank() + " --out " + out_h5 + " --corpus-root " +
                        copy.string()),
                  &out),
              1)
        << out;
    EXPECT_NE(out.find("pose frames, the catalog " + std::to_string(source_frames) + " for interval " + source_ +
                       ": the file changed since it was catalogued"),
              std::string::npos)
        << out;
    EXPECT_FALSE(fs::exists(out_h5));
  }
  // A source not in the catalog.
  out.clear();
  EXPECT_EQ(zsm(synth("--source 999999999 --style " + unseen_[0] + " --bank " + bank() + " --out " + out_h5), &out), 1) << out;
  EXPECT_NE(out.find("999999999"), std::string::npos) << out;
  // An empty bank: every speaker removed from a copy.
  const std::string empty_bank = (dir() / "empty.bank").string();
  fs::copy_file(bank(), empty_bank, fs::copy_options::overwrite_existing);
  for (const auto& name : {seen_[0], seen_[1], unseen_[0]})
    ASSERT_EQ(zsm("-q style remove " + name + " --bank " + empty_bank, &out), 0) << out;
  out.clear();
  EXPECT_EQ(zsm(synth("--source " + source_ + " --style " + unseen_[0] + " --bank " + empty_bank + " --out " + out_h5), &out), 1) << out;
  EXPECT_NE(out.find(empty_bank), std::string::npos) << out;
  // A truncated checkpoint, and a file that is no checkpoint at all.
  const fs::path truncated = dir() / "truncated.zsm";
  fs::copy_file(model(), truncated, fs::copy_options::overwrite_existing);
  fs::resize_file(truncated, fs::file_size(truncated) / 2);
  out.clear();
  EXPECT_EQ(run_command(binary_path() + " synthesize --db " + db() + " --model " + truncated.string() + " --source " + source_ +
                            " --style " + unseen_[0] + " --bank " + bank() + " --out " + out_h5,
                        &out, true),
            1)
      << out;
  EXPECT_NE(out.find(truncated.string()), std::string::npos) << out;
  const fs::path garbage = dir() / "garbage.zsm";
  std::ofstream(garbage) << "not a checkpoint";
  out.clear();
  EXPECT_EQ(run_command(binary_path() + " synthesize --db " + db() + " --model " + garbage.string() + " --source " + source_ +
                            " --style " + unseen_[0] + " --bank " + bank() + " --out " + out_h5,
                        &out, true),
            1)
      << out;
  EXPECT_NE(out.find(garbage.string()), std::string::npos) << out;
  // Weights that do not fit the config the file claims (it passes the checksum).
  const fs::path mixed = dir() / "mixed.zsm";
  ASSERT_EQ(run_command(std::string(ZSM_CHECKPOINT_CONFIG_SWAP) + " " + model() + " " + mixed.string() + " d_model 48", &out, true),
            0)
      << out;
  out.clear();
  EXPECT_EQ(run_command(binary_path() + " synthesize --db " + db() + " --model " + mixed.string() + " --source " + source_ +
                            " --style " + unseen_[0] + " --bank " + bank() + " --out " + out_h5,
                        &out, true),
            1)
      << out;
  EXPECT_NE(out.find(mixed.string()), std::string::npos) << out;
  EXPECT_NE(out.find("do not fit"), std::string::npos) << out;
  // A model other than the bank's: refused, naming both.
  const std::string other = (dir() / "other.zsm").string();
  ASSERT_EQ(zsm("-q train --db " + db() + " --config " + (dir() / "small.json").string() + " --out " + other + " --threads 1 --seed 9", &out),
            0)
      << out;
  out.clear();
  EXPECT_EQ(run_command(binary_path() + " synthesize --db " + db() + " --model " + other + " --source " + source_ + " --style " +
                            unseen_[0] + " --bank " + bank() + " --out " + out_h5,
                        &out, true),
            1)
      << out;
  EXPECT_NE(out.find("style build"), std::string::npos) << out;
  // --out naming a file the command reads: the bank, or the source interval's own file. Both are
  // refused and left as they were.
  const std::string source_file = (fs::path(corpus()) / "processed" / seen_[0] / (source_ + ".h5")).string();
  const auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string bank_before = bytes(bank()), source_before = bytes(source_file);
  out.clear();
  EXPECT_EQ(zsm(synth("--source " + source_ + " --style " + unseen_[0] + " --bank " + bank() + " --out " + bank()), &out), 1) << out;
  EXPECT_NE(out.find("is also the style bank this command reads"), std::string::npos) << out;
  out.clear();
  EXPECT_EQ(zsm(synth("--source " + source_ + " --style " + unseen_[0] + " --bank " + bank() + " --out " + source_file), &out), 1) << out;
  EXPECT_NE(out.find("is the source interval's own file"), std::string::npos) << out;
  EXPECT_EQ(bytes(bank()), bank_before);
  EXPECT_EQ(bytes(source_file), source_before);
  // A style scaled past what the generator's arithmetic holds: no file of NaN poses.
  out.clear();
  EXPECT_EQ(zsm(synth("--source " + source_ + " --style " + unseen_[0] + " --style-scale 1e30 --bank " + bank() + " --out " + out_h5), &out), 1)
      << out;
  EXPECT_NE(out.find("NaN or infinite"), std::string::npos) << out;
  // Usage errors: no style at all, both --style and --style-from.
  EXPECT_EQ(zsm(synth("--source " + source_ + " --out " + out_h5), &out), 2) << out;
  EXPECT_EQ(zsm(synth("--source " + source_ + " --style a --style-from " + corpus() + " --bank " + bank() + " --out " + out_h5), &out), 2)
      << out;
  EXPECT_FALSE(fs::exists(out_h5));
  for (const auto& e : fs::directory_iterator(dir())) EXPECT_EQ(e.path().string().find("never.h5."), std::string::npos) << e.path();
}

}  // namespace
}  // namespace zsm::testing
