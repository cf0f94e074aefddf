#include "synth/counterfactual_floor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "storage/intervals_csv.h"
#include "storage/pats_h5.h"
#include "synth/synthetic_corpus.h"
#include "tests/support/temp_dir.h"

namespace zsm::synth {
namespace {
namespace fs = std::filesystem;

// A small corpus (3 speakers, 1 unseen), written once; tests that break a file work on a copy.
class CounterfactualFloorTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new zsm::testing::TempDir("zsm_floor_corpus");
    SynthCorpusOptions o;
    o.out_dir = (dir_->path() / "corpus").string();
    o.speakers = 3;
    o.unseen = 1;
    o.minutes_per_speaker = 0.2;
    o.seed = 6;
    o.audio_files = false;
    o.progress = false;
    generate_synthetic_corpus(o);
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path corpus() { return dir_->path() / "corpus"; }
  // A copy of the corpus to break.
  fs::path copy(const std::string& name) const {
    const fs::path to = dir_->path() / name;
    fs::remove_all(to);
    fs::copy(corpus(), to, fs::copy_options::recursive);
    return to;
  }
  static CounterfactualFloorOptions options(int draws = 16) {
    CounterfactualFloorOptions o;
    o.draws = draws;
    return o;
  }
  static std::vector<std::vector<std::string>> pairs_of(const fs::path& root) {
    std::ifstream in(root / kCounterfactualsFile);
    std::string line;
    std::getline(in, line);
    std::vector<std::vector<std::string>> rows;
    while (std::getline(in, line))
      if (!line.empty()) rows.push_back(split_csv_line(line));
    return rows;
  }
  static zsm::testing::TempDir* dir_;
};
zsm::testing::TempDir* CounterfactualFloorTest::dir_ = nullptr;

double l1_by_hand(const Array2D<double>& a, const Array2D<double>& b, const std::vector<int>& joints) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t t = 0; t < a.rows; ++t)
    for (int j : joints)
      for (int c : {j, 52 + j}) {
        sum += std::abs(a.at(t, static_cast<std::size_t>(c)) - b.at(t, static_cast<std::size_t>(c)));
        ++n;
      }
  return sum / static_cast<double>(n);
}

// Every pair of counterfactuals.csv is measured; its own draws give its counterfactual back; the
// median beats a single redraw; the source's L1 is evaluate's (over the cpu joints less 0, 7, 8, 9).
TEST_F(CounterfactualFloorTest, MeasuresEveryPairOfTheCorpus) {
  const CounterfactualFloor f = counterfactual_floor(corpus().string(), options());
  EXPECT_TRUE(f.failures.empty()) << f.failures.front();
  const auto rows = pairs_of(corpus());
  ASSERT_EQ(f.pairs.size(), rows.size());
  ASSERT_FALSE(rows.empty());
  std::size_t counted = 0;
  for (const auto& c : f.conditions) {
    EXPECT_TRUE(c.condition == "seen" || c.condition == "unseen") << c.condition;
    counted += c.pairs;
    EXPECT_LT(c.mean.floor_l1, c.mean.redraw_l1) << c.condition;
    EXPECT_GT(c.mean.floor_speed_ratio, 0.0);
    EXPECT_LT(c.mean.floor_speed_ratio, 1.0) << "the median moves less than the truth";
  }
  EXPECT_EQ(counted, rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const FloorPair& p = f.pairs[i];
    EXPECT_EQ(p.source_interval, rows[i][0]);
    EXPECT_EQ(p.target_speaker, rows[i][2]);
    EXPECT_LT(p.reproduction_l1, 0.01);
    const auto source = read_pats_interval((corpus() / "processed" / rows[i][1] / (rows[i][0] + ".h5")).string(), {"pose/normalize"});
    const auto truth = read_pats_interval((corpus() / rows[i][4]).string(), {"pose/normalize"});
    EXPECT_NEAR(p.figures.source_l1, l1_by_hand(*source.pose_normalize, *truth.pose_normalize, {1, 2, 3, 4, 5, 6, 10, 31}), 1e-9);
    EXPECT_EQ(p.frames, source.pose_normalize->rows);
  }
}

// A counterfactual that is not the generator's (moved by 5 px) is reported with its file, and
// the other pairs are still measured.
TEST_F(CounterfactualFloorTest, AGroundTruthTheGeneratorDidNotWriteIsReportedAndTheRestGoOn) {
  const fs::path root = copy("edited");
  const auto rows = pairs_of(root);
  const std::string edited = (root / rows[0][4]).string();
  PatsInterval iv = read_pats_interval(edited);
  for (double& v : iv.pose_normalize->values) v += 5.0;
  write_pats_interval(edited, iv);
  const CounterfactualFloor f = counterfactual_floor(root.string(), options(4));
  ASSERT_EQ(f.failures.size(), 1u);
  EXPECT_NE(f.failures[0].find(edited), std::string::npos) << f.failures[0];
  EXPECT_NE(f.failures[0].find("do not reproduce"), std::string::npos) << f.failures[0];
  EXPECT_EQ(f.pairs.size(), rows.size() - 1);
}

// A source with a NaN, or one that is gone, fails its own pairs, named with the file; the rest are
// measured.
TEST_F(CounterfactualFloorTest, ABadSourceFailsItsOwnPairsOnly) {
  const fs::path root = copy("bad_source");
  const auto rows = pairs_of(root);
  const std::string nan_source = (root / "processed" / rows[0][1] / (rows[0][0] + ".h5")).string();
  PatsInterval iv = read_pats_interval(nan_source);
  iv.pose_normalize->at(3, 4) = std::nan("");
  write_pats_interval(nan_source, iv);
  std::size_t broken = 0, gone = 0;
  std::string gone_source;
  for (const auto& r : rows) {
    const std::string source = (root / "processed" / r[1] / (r[0] + ".h5")).string();
    if (source == nan_source) {
      ++broken;
    } else if (gone_source.empty() || source == gone_source) {
      gone_source = source;
      ++gone;
    }
  }
  ASSERT_GT(gone, 0u) << "the corpus has pairs of one source only";
  fs::remove(gone_source);
  const CounterfactualFloor f = counterfactual_floor(root.string(), options(2));
  ASSERT_EQ(f.failures.size(), broken + gone);
  EXPECT_EQ(f.pairs.size(), rows.size() - broken - gone);
  std::size_t named_nan = 0, named_gone = 0;
  for (const auto& m : f.failures) {
    named_nan += m.find(nan_source) != std::string::npos && m.find("non-finite") != std::string::npos;
    named_gone += m.find(gone_source) != std::string::npos;
  }
  EXPECT_EQ(named_nan, broken) << f.failures.front();
  EXPECT_EQ(named_gone, gone) << f.failures.back();
}

// A missing manifest stops the run with the file named; speakers that are not the corpus seed's
// fail every pair, each naming style_params.csv.
TEST_F(CounterfactualFloorTest, WrongManifestsNameTheirFile) {
  {
    const fs::path root = copy("no_words");
    fs::remove(root / kWordTimingsManifest);
    try {
      counterfactual_floor(root.string(), options(2));
      ADD_FAILURE() << "no error without " << kWordTimingsManifest;
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), (root / kWordTimingsManifest).string());
    }
  }
  {
    const fs::path root = copy("renamed");
    std::ifstream in(root / kStyleParamsFile);
    std::stringstream text;
    text << in.rdbuf();
    in.close();
    std::string s = text.str();
    s.insert(s.find('\n') + 1, "x");  // the first speaker's name no longer matches the seed's
    std::ofstream(root / kStyleParamsFile) << s;
    const CounterfactualFloor f = counterfactual_floor(root.string(), options(2));
    EXPECT_TRUE(f.pairs.empty());
    ASSERT_EQ(f.failures.size(), pairs_of(root).size());
    for (const auto& m : f.failures) EXPECT_NE(m.find((root / kStyleParamsFile).string()), std::string::npos) << m;
  }
  EXPECT_THROW(counterfactual_floor((dir_->path() / "nowhere").string(), options(2)), InputError);
}

}  // namespace
}  // namespace zsm::synth
