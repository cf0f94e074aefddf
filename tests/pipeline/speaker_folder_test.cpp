// A speaker's segments read straight from a folder (pipeline/speaker_folder.h), as `style add
// --from` and `synthesize --style-from` read them: a damaged key the model does not read is left
// out, as ingest leaves it out, and the interval still gives its segments.
#include "pipeline/speaker_folder.h"

#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "storage/pats_h5.h"
#include "tests/support/raw_speaker_folder.h"
#include "tests/support/pats_corpus_writer.h"
#include "tests/support/input_error_message.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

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

// text/bert shorter than the pose (PATS files may hold fewer text rows): the segments past the
// text are left out, as `style build` leaves them out, and counted, not dropped unsaid.
TEST(SpeakerFolder, SegmentsPastTheTextAreCountedAsLeftOut) {
  testing::TempDir dir;
  const auto root = (dir / "corpus").string();
  const auto paths = testing::write_pats_corpus(root, {{"a1", "alice", "test", 100}, {"a2", "alice", "test", 100}});
  const ModelConfig config = ModelConfig::cpu();
  const SpeakerFolderSegments full = read_speaker_folder_segments(root, "alice", config, 10);
  EXPECT_EQ(full.segments_without_text, 0u);
  PatsInterval a2 = read_pats_interval(paths[1]);
  Array2D<float> text(70, a2.text_bert->cols);
  std::copy(a2.text_bert->values.begin(), a2.text_bert->values.begin() + static_cast<std::ptrdiff_t>(text.values.size()),
            text.values.begin());
  a2.text_bert = std::move(text);
  a2.text_tokens->resize(70);
  write_pats_interval(paths[1], a2);
  const SpeakerFolderSegments cut = read_speaker_folder_segments(root, "alice", config, 10);
  // 100 frames at hop 10: starts 0, 10, 20, 30; with 70 text rows only 0 keeps its 64 frames.
  EXPECT_EQ(cut.segments_without_text, 3u);
  EXPECT_EQ(cut.intervals_with_short_text, 1u);
  EXPECT_EQ(cut.segments.size() + 3, full.segments.size());
  EXPECT_TRUE(cut.problems.empty()) << cut.problems.front();
}

using testing::input_error_message;

// A raw folder is read through a temporary root: only the speaker named is read, and messages
// name the user's files, never the temporary ones.
TEST(SpeakerFolder, ARawFolderReadsOnlyTheSpeakerNamedAndItsMessagesNameTheUsersFiles) {
  testing::TempDir dir;
  const auto root = dir / "raw";
  testing::add_signer_video(root, "signer", "clip");
  fs::create_directories(root / "zoe");
  fs::copy_file(testing::fixtures_dir() + "/video/signer-720p-9f.mp4", root / "zoe" / "talk.mp4");  // no keypoints
  const ModelConfig config = ModelConfig::cpu();
  ::testing::internal::CaptureStderr();  // the raw ingest's log lines too
  const std::string named = input_error_message([&] { read_speaker_folder_segments(root.string(), "zoe", config, 10); });
  const std::string logged = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(logged.find("raw ingest: 1 video in " + root.string() + " -> a temporary PATS folder"), std::string::npos) << logged;
  EXPECT_EQ(logged.find("zsm_speaker_folder"), std::string::npos) << logged;
  EXPECT_NE(named.find((root / "zoe" / "talk.mp4").string()), std::string::npos) << named;
  EXPECT_NE(named.find("OpenPose JSON folder does not exist"), std::string::npos) << named;
  EXPECT_EQ(named.find("zsm_speaker_folder"), std::string::npos) << named;
  EXPECT_EQ(named.find("signer"), std::string::npos) << named;  // the other speaker is not read
  ::testing::internal::CaptureStderr();
  const std::string itself = input_error_message([&] { read_speaker_folder_segments((root / "zoe").string(), "", config, 10); });
  const std::string logged_itself = ::testing::internal::GetCapturedStderr();
  // The folder given holds the videos: it is the one named, not its parent.
  EXPECT_NE(logged_itself.find("raw ingest: 1 video in " + (root / "zoe").string() + " -> a temporary PATS folder"), std::string::npos)
      << logged_itself;
  EXPECT_NE(itself.find((root / "zoe" / "talk.mp4").string()), std::string::npos) << itself;
  EXPECT_EQ(itself.find("zsm_speaker_folder"), std::string::npos) << itself;
  // The signer's interval is converted but too short for a segment: said of the video, not the temporary file.
  const std::string short_one = input_error_message([&] { read_speaker_folder_segments(root.string(), "signer", config, 10); });
  EXPECT_EQ(short_one.find("zsm_speaker_folder"), std::string::npos) << short_one;
  EXPECT_NE(short_one.find((root / "signer" / "clip.mp4").string()), std::string::npos) << short_one;

  fs::create_directories(root / ".Trashes" / "501");  // a macOS volume's, no speaker folder
  fs::copy_file(testing::fixtures_dir() + "/video/signer-720p-9f.mp4", root / ".Trashes" / "501" / "old.mp4");
  EXPECT_EQ(input_error_message([&] { read_speaker_folder_segments(root.string(), "nobody", config, 10); }),
            root.string() + ": has no speaker folder nobody (it holds signer, zoe)");
  // No speaker named in a root of several: refused before any video is converted.
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(input_error_message([&] { read_speaker_folder_segments(root.string(), "", config, 10); }),
            root.string() + ": holds 2 speaker folders (signer, zoe); name the one to use (style add --speaker NAME; synthesize "
                            "--style-speaker NAME)");
  const std::string unnamed_log = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(unnamed_log.find("raw ingest"), std::string::npos) << unnamed_log;
  // A speaker folder named with a leading dot would be skipped as hidden: said, not "no video".
  fs::rename(root / "zoe", root / ".zoe");
  EXPECT_NE(input_error_message([&] { read_speaker_folder_segments((root / ".zoe").string(), "", config, 10); })
                .find("the speaker folder's name \".zoe\" starts with a dot"),
            std::string::npos);
  for (const char* bad : {"a/b", "..", "."})
    EXPECT_NE(input_error_message([&] { read_speaker_folder_segments(root.string(), bad, config, 10); }).find("is not a speaker folder's name"),
              std::string::npos)
        << bad;
}

}  // namespace
}  // namespace zsm
