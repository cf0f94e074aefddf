// A speaker's segments read straight from a folder (pipeline/speaker_folder.h), as `style add
// --from` and `synthesize --style-from` read them: a damaged key the model does not read is left
// out, as ingest leaves it out, and the interval still gives its segments.
#include "pipeline/speaker_folder.h"

#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <vector>

#include "storage/pats_h5.h"
#include "tests/support/pats_corpus_writer.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

TEST(SpeakerFolder, ADamagedKeyTheModelDoesNotReadLeavesTheIntervalsSegmentsIn) {
  testing::TempDir dir;
  const auto root = (dir / "corpus").string();
  const auto paths = testing::write_pats_corpus(root, {{"a1", "alice", "test", 100}, {"a2", "alice", "test", 100}});
  const ModelConfig config = ModelConfig::cpu();
  const SpeakerFolderSegments clean = read_speaker_folder_segments(root, "alice", config, 10);
  ASSERT_FALSE(clean.segments.empty());
  {  // text/tokens of a2 as floats with a fraction: no whole number, so it does not read
    H5::H5File file(paths[1], H5F_ACC_RDWR);
    ASSERT_GE(H5Ldelete(file.getId(), pats_key::kTextTokens, H5P_DEFAULT), 0);
    const std::vector<double> tokens(100, 2.5);
    const hsize_t dims[1] = {tokens.size()};
    file.createDataSet(pats_key::kTextTokens, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, dims))
        .write(tokens.data(), H5::PredType::NATIVE_DOUBLE);
  }
  const SpeakerFolderSegments damaged = read_speaker_folder_segments(root, "alice", config, 10);
  EXPECT_TRUE(damaged.problems.empty()) << damaged.problems.front();
  EXPECT_EQ(damaged.segments.size(), clean.segments.size());
  EXPECT_EQ(damaged.first_frames, clean.first_frames);
}

}  // namespace
}  // namespace zsm
