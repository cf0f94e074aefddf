#include "synth/synthetic_corpus.h"

#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/error.h"
#include "pose/pose_normalization.h"
#include "storage/intervals_csv.h"
#include "storage/pats_h5.h"
#include "storage/pats_validation.h"
#include "synth/gesture_synthesis.h"
#include "synth/speaker_style.h"
#include "synth/spoken_interval.h"
#include "tests/support/temp_dir.h"

namespace zsm::synth {
namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) rows.push_back(split_csv_line(line));
  return rows;
}

SynthCorpusOptions small_options(const std::string& out, std::uint64_t seed = 4) {
  SynthCorpusOptions o;
  o.out_dir = out;
  o.speakers = 3;
  o.unseen = 1;
  o.minutes_per_speaker = 0.2;  // the minimum of 3 intervals per speaker
  o.seed = seed;
  o.progress = false;
  return o;
}

class SyntheticCorpus : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new zsm::testing::TempDir("zsm_synth_corpus");
    report_ = new SynthCorpusReport(generate_synthetic_corpus(small_options(dir_->str())));
  }
  static void TearDownTestSuite() {
    delete report_;
    delete dir_;
  }
  static zsm::testing::TempDir* dir_;
  static SynthCorpusReport* report_;
};
zsm::testing::TempDir* SyntheticCorpus::dir_ = nullptr;
SynthCorpusReport* SyntheticCorpus::report_ = nullptr;

TEST_F(SyntheticCorpus, PatsLayoutThatValidates) {
  const IntervalsCsv csv = read_intervals_csv((dir_->path() / "cmu_intervals_df.csv").string());
  EXPECT_TRUE(csv.bad_rows.empty());
  ASSERT_EQ(csv.rows.size(), report_->intervals);
  ASSERT_GE(csv.rows.size(), 9u);
  for (const IntervalRow& row : csv.rows) {
    EXPECT_EQ(row.interval_id.size(), 6u);
    EXPECT_EQ(row.interval_id.find_first_not_of("0123456789"), std::string::npos);
    const fs::path h5 = dir_->path() / "processed" / row.speaker / (row.interval_id + ".h5");
    ASSERT_TRUE(fs::exists(h5)) << h5;
    EXPECT_TRUE(fs::exists(dir_->path() / "raw" / (row.speaker + "_cropped") / (row.interval_id + ".mp3")));
    const PatsInterval iv = read_pats_interval(h5.string());
    const PatsValidation v = validate_pats_interval(iv, row.end_time - row.start_time);
    EXPECT_TRUE(v.ok()) << h5 << ": " << v.reason();
    EXPECT_TRUE(v.notes.empty()) << h5 << " lacks a key: " << v.notes.front();  // every PATS key
    EXPECT_NE(iv.attributes.at("text/w2v:note").find("not word2vec"), std::string::npos);
    const double seconds = static_cast<double>(iv.frames()) / 15.0;
    EXPECT_GE(seconds, 7.9);
    EXPECT_LE(seconds, 14.0);
    ASSERT_TRUE(iv.silence.has_value());
    EXPECT_EQ(iv.silence->size(), 2 * iv.frames());
    EXPECT_NE(iv.attributes.at("text/bert:note").find("not BERT"), std::string::npos);
    // pose/normalize is normalize_pats_pose of pose/data.
    EXPECT_EQ(normalize_pats_pose(*iv.pose_data).values, iv.pose_normalize->values);
  }
}

TEST_F(SyntheticCorpus, EverySpeakerHasEverySplit) {
  const IntervalsCsv csv = read_intervals_csv((dir_->path() / "cmu_intervals_df.csv").string());
  std::map<std::string, std::set<std::string>> splits;
  for (const auto& r : csv.rows) splits[r.speaker].insert(r.split);
  ASSERT_EQ(splits.size(), 3u);
  for (const auto& [speaker, s] : splits) EXPECT_EQ(s, (std::set<std::string>{"train", "dev", "test"})) << speaker;
}

TEST_F(SyntheticCorpus, ManifestsNameSpeakersStylesAndPairs) {
  const auto speakers = read_csv(dir_->path() / kSpeakersManifest);
  ASSERT_EQ(speakers.size(), 4u);
  EXPECT_EQ(speakers[0], (std::vector<std::string>{"speaker", "condition"}));
  std::map<std::string, std::string> condition;
  for (std::size_t i = 1; i < speakers.size(); ++i) condition[speakers[i][0]] = speakers[i][1];
  EXPECT_EQ(std::count_if(condition.begin(), condition.end(), [](const auto& kv) { return kv.second == "unseen"; }), 1);
  const auto styles = read_csv(dir_->path() / kStyleParamsFile);
  ASSERT_EQ(styles.size(), 4u);
  EXPECT_EQ(styles[0][0], "speaker");
  EXPECT_GT(styles[0].size(), 15u);

  const IntervalsCsv csv = read_intervals_csv((dir_->path() / "cmu_intervals_df.csv").string());
  std::map<std::string, IntervalRow> by_id;
  for (const auto& r : csv.rows) by_id[r.interval_id] = r;
  const auto pairs = read_csv(dir_->path() / kCounterfactualsFile);
  ASSERT_GE(pairs.size(), 3u);
  EXPECT_EQ(pairs[0], (std::vector<std::string>{"source_interval", "source_speaker", "target_speaker", "condition", "file"}));
  std::set<std::string> conditions;
  for (std::size_t i = 1; i < pairs.size(); ++i) {
    const auto& p = pairs[i];
    const IntervalRow& src = by_id.at(p[0]);
    EXPECT_EQ(src.speaker, p[1]);
    EXPECT_EQ(src.split, "test");
    EXPECT_EQ(condition.at(p[1]), "seen");
    EXPECT_NE(p[1], p[2]);
    EXPECT_EQ(condition.at(p[2]), p[3]);
    conditions.insert(p[3]);
    const PatsInterval cf = read_pats_interval((dir_->path() / p[4]).string());
    const PatsFileInfo source = probe_pats_file((dir_->path() / "processed" / src.speaker / (src.interval_id + ".h5")).string());
    EXPECT_EQ(cf.frames(), source.datasets.at("pose/data")[0]);
    ASSERT_TRUE(cf.pose_normalize.has_value());
  }
  EXPECT_EQ(conditions, (std::set<std::string>{"seen", "unseen"}));
  EXPECT_EQ(slurp(dir_->path() / kEvalPairsManifest), slurp(dir_->path() / kCounterfactualsFile));
  EXPECT_EQ(report_->counterfactuals, pairs.size() - 1);
}

TEST_F(SyntheticCorpus, WordTimingsFollowTheTranscripts) {
  const auto words = read_csv(dir_->path() / kWordTimingsManifest);
  const auto transcripts = read_csv(dir_->path() / kTranscriptsManifest);
  ASSERT_EQ(words[0], (std::vector<std::string>{"interval_id", "speaker", "word", "start", "end", "word_class", "stressed", "energy"}));
  ASSERT_EQ(transcripts.size(), report_->intervals + 1);
  // The words of the first interval, in order, spell its transcript (case and periods aside).
  std::string spelled;
  double last_start = -1;
  for (std::size_t i = 1; i < words.size() && words[i][0] == transcripts[1][0]; ++i) {
    spelled += (spelled.empty() ? "" : " ") + words[i][2];
    EXPECT_GE(std::stod(words[i][3]), last_start);
    EXPECT_GT(std::stod(words[i][4]), std::stod(words[i][3]));
    last_start = std::stod(words[i][3]);
  }
  std::string plain;
  for (char c : transcripts[1][2])
    if (c != '.') plain += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::string lowered;
  for (char c : spelled) lowered += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  EXPECT_EQ(lowered, plain);
}

TEST(SyntheticCorpusOptions, BadOptionsSayWhatToDo) {
  SynthCorpusOptions o;
  o.out_dir = "/tmp/unused";
  o.speakers = 3;
  o.unseen = 2;
  try {
    generate_synthetic_corpus(o);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--unseen"), std::string::npos);
  }
  o.out_dir.clear();
  EXPECT_THROW(generate_synthetic_corpus(o), Error);
}

}  // namespace
}  // namespace zsm::synth
