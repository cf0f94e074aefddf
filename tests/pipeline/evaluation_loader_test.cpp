// The counterfactuals index evaluate joins its pairs with (pipeline/evaluation_loader.h): read by
// column name, ids as the pairs files read them, files relative to the corpus root.
#include "pipeline/evaluation_loader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

TEST(GroundTruthIndex, ReadsPandasExportsAsThePairsAreRead) {
  testing::TempDir dir;
  const std::string csv = (dir / "counterfactuals.csv").string();
  std::ofstream(csv) << ",source_interval,source_speaker,target_speaker,condition,file\n"
                        "0,100001.0,ann, bob ,seen,counterfactuals/100001__bob.h5\n"
                        "1,100002,ann,cy,unseen,/abs/100002__cy.h5\n";
  const auto index = read_ground_truth_index(csv, "/corpus");
  ASSERT_EQ(index.size(), 2u);
  EXPECT_EQ(index.at({"100001", "bob"}), "/corpus/counterfactuals/100001__bob.h5");
  EXPECT_EQ(index.at({"100002", "cy"}), "/abs/100002__cy.h5");
  EXPECT_TRUE(read_ground_truth_index((dir / "none.csv").string(), "/corpus").empty());  // a real corpus has none
  std::ofstream(csv) << "source_interval,target_speaker\n1,a\n";
  EXPECT_THROW(read_ground_truth_index(csv, "/corpus"), InputError);
  // A row without its file would leave its pair without ground truth, unsaid: refused with its line.
  std::ofstream(csv) << "source_interval,target_speaker,file\n1,a,x.h5\n2,b,\n";
  try {
    read_ground_truth_index(csv, "/corpus");
    ADD_FAILURE() << "a row without a file accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.what(), csv + ": line 3: needs a source_interval, a target_speaker and a file");
  }
  std::filesystem::create_directories(dir / "a_folder.csv");
  EXPECT_THROW(read_ground_truth_index((dir / "a_folder.csv").string(), "/corpus"), InputError);
}

}  // namespace
}  // namespace zsm
