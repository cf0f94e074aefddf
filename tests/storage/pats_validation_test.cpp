#include "storage/pats_validation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/support/pats_corpus_writer.h"

namespace zsm {
namespace {

using ::zsm::testing::make_pats_interval;

bool mentions(const PatsValidation& v, const std::string& text) { return v.reason().find(text) != std::string::npos; }
std::string joined(const std::vector<std::string>& notes) {
  std::string out;
  for (const auto& n : notes) out += n + " | ";
  return out;
}
bool notes_mention(const PatsValidation& v, const std::string& text) { return joined(v.notes).find(text) != std::string::npos; }

TEST(PatsValidation, AcceptsAConsistentInterval) {
  const auto v = validate_pats_interval(make_pats_interval(200, 1), 200 / 15.0);
  EXPECT_TRUE(v.ok()) << v.reason();
  EXPECT_EQ(v.frames, 200u);
  EXPECT_TRUE(v.has_pose && v.has_log_mel_400 && v.has_log_mel_512 && v.has_bert && v.has_tokens);
  EXPECT_EQ(v.notes, (std::vector<std::string>{"missing key text/w2v"}));
}

TEST(PatsValidation, MissingOptionalKeyIsANoteNotAFailure) {
  auto iv = make_pats_interval(100, 2);
  iv.text_bert.reset();
  const auto v = validate_pats_interval(iv);
  EXPECT_TRUE(v.ok()) << v.reason();
  EXPECT_FALSE(v.has_bert);
  EXPECT_NE(std::find(v.notes.begin(), v.notes.end(), "missing key text/bert"), v.notes.end());
}

TEST(PatsValidation, MissingRequiredKeyFails) {
  for (const char* key : {pats_key::kPoseData, pats_key::kPoseNormalize, pats_key::kLogMel400}) {
    auto iv = make_pats_interval(100, 3);
    if (std::string(key) == pats_key::kPoseData) iv.pose_data.reset();
    if (std::string(key) == pats_key::kPoseNormalize) iv.pose_normalize.reset();
    if (std::string(key) == pats_key::kLogMel400) iv.log_mel_400.reset();
    const auto v = validate_pats_interval(iv);
    EXPECT_FALSE(v.ok());
    EXPECT_TRUE(mentions(v, std::string("missing key ") + key)) << v.reason();
  }
}

// The raw ingest writes a video without audio as a file without audio/log_mel_400 and says why in
// its attributes: the failure repeats the why and names the video, not only the h5 file.
TEST(PatsValidation, AMissingKeysFailureSaysWhyWhenTheFileDoes) {
  auto iv = make_pats_interval(100, 3);
  iv.log_mel_400.reset();
  iv.attributes["audio/log_mel_400:absent"] = "the video has no audio stream";
  iv.attributes["source_video"] = "signer/clip.mp4";
  EXPECT_EQ(validate_pats_interval(iv).reason(),
            "missing key audio/log_mel_400 (absent: the video has no audio stream, in video signer/clip.mp4)");
  iv.log_mel_400 = make_pats_interval(100, 3).log_mel_400;  // optional keys' notes say why too
  iv.text_bert.reset();
  iv.attributes["text/bert:absent"] = "no word timings";
  const auto with_audio = validate_pats_interval(iv);
  EXPECT_TRUE(with_audio.ok()) << with_audio.reason();
  EXPECT_NE(joined(with_audio.notes).find("missing key text/bert (absent: no word timings, in video signer/clip.mp4)"), std::string::npos)
      << joined(with_audio.notes);
}

TEST(PatsValidation, NonFiniteValuesFailWithTheirPlace) {
  auto iv = make_pats_interval(100, 4);
  iv.pose_normalize->at(10, 5) = std::numeric_limits<double>::quiet_NaN();
  iv.log_mel_400->at(3, 1) = std::numeric_limits<float>::infinity();
  const auto v = validate_pats_interval(iv);
  EXPECT_FALSE(v.ok());
  EXPECT_TRUE(mentions(v, "pose/normalize has 1 NaN or infinite value (first at row 10, column 5)")) << v.reason();
  EXPECT_TRUE(mentions(v, "audio/log_mel_400 has 1 NaN")) << v.reason();
}

// In a key the model never reads, values it could not use leave that key out, with the reason;
// in text/bert, which it reads, they fail the interval as in the required keys.
TEST(PatsValidation, NonFiniteValuesInAKeyTheModelIgnoresLeaveTheKeyOut) {
  auto iv = make_pats_interval(100, 4);
  iv.log_mel_512->at(2, 7) = std::numeric_limits<float>::quiet_NaN();
  iv.pose_confidence->at(4, 0) = 1e39;
  const auto v = validate_pats_interval(iv);
  EXPECT_TRUE(v.ok()) << v.reason();
  EXPECT_FALSE(v.has_log_mel_512);
  EXPECT_TRUE(v.has_bert && v.has_pose && v.has_log_mel_400);
  EXPECT_TRUE(notes_mention(v, "audio/log_mel_512 unreadable, left out: audio/log_mel_512 has 1 NaN or infinite value (first at row 2, "
                               "column 7)"))
      << joined(v.notes);
  EXPECT_TRUE(notes_mention(v, "pose/confidence unreadable, left out: pose/confidence has 1 value beyond float32's range"))
      << joined(v.notes);
  EXPECT_EQ(v.covered_frames, validate_pats_interval(make_pats_interval(100, 4)).covered_frames);
  iv.text_bert->at(1, 1) = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(mentions(validate_pats_interval(iv), "text/bert has 1 NaN or infinite value (first at row 1, column 1)"));
}

// The real PATS interval a PATS user inspected with h5py: the text keys are longer than the pose.
// PATS' own loader trains on it (windows where every modality it reads covers them), so do we.
TEST(PatsValidation, TextOfAnotherLengthIsANoteAndBoundsTheTextSegments) {
  auto iv = make_pats_interval(149, 5);
  iv.log_mel_400 = Array2D<float>(990, kLogMel400Bins);
  iv.silence = std::vector<std::int64_t>(296, 0);
  iv.text_bert = Array2D<float>(478, kBertDim);
  iv.text_tokens = std::vector<std::int64_t>(478, 101);
  iv.text_w2v = Array2D<double>(478, 300);
  auto v = validate_pats_interval(iv);
  EXPECT_TRUE(v.ok()) << v.reason();
  EXPECT_EQ(v.frames, 149u);
  EXPECT_EQ(v.covered_frames, 149u);
  EXPECT_EQ(v.text_frames, 149u);  // text covers every pose frame (and more, which nothing uses)
  EXPECT_EQ(v.length_notes, 3u);   // bert, tokens, w2v; silence (296 for 149 frames) is within tolerance
  EXPECT_TRUE(notes_mention(v, "text/bert has 478 rows but pose/data has 149 frames")) << joined(v.notes);

  // Shorter text: the interval stays, text segments only where text covers them.
  iv.text_bert = Array2D<float>(100, kBertDim);
  v = validate_pats_interval(iv);
  EXPECT_TRUE(v.ok()) << v.reason();
  EXPECT_EQ(v.covered_frames, 149u);
  EXPECT_EQ(v.text_frames, 100u);
}

TEST(PatsValidation, SilenceIsCheckedAgainstTwoValuesPerFrame) {
  auto iv = make_pats_interval(100, 11);
  iv.silence = std::vector<std::int64_t>(200, 0);
  EXPECT_FALSE(notes_mention(validate_pats_interval(iv), "audio/silence"));
  iv.silence = std::vector<std::int64_t>(100, 0);
  const auto v = validate_pats_interval(iv);
  EXPECT_TRUE(v.ok()) << v.reason();
  EXPECT_TRUE(notes_mention(v, "audio/silence has 100 values but pose/data has 100 frames (PATS holds 2 per frame: 200)"))
      << joined(v.notes);
}

TEST(PatsValidation, ARequiredKeyShorterThanThePoseBoundsTheSegmentsAndFailsBelowOne) {
  auto iv = make_pats_interval(150, 12);
  iv.pose_normalize = Array2D<double>(120, kPatsPoseColumns);
  auto v = validate_pats_interval(iv);
  EXPECT_TRUE(v.ok()) << v.reason();
  EXPECT_EQ(v.covered_frames, 120u);
  iv.pose_normalize = Array2D<double>(60, kPatsPoseColumns);
  v = validate_pats_interval(iv);
  EXPECT_FALSE(v.ok());
  EXPECT_TRUE(mentions(v, "together cover only 60 frames")) << v.reason();
}

TEST(PatsValidation, WrongColumnsFail) {
  auto iv = make_pats_interval(100, 6);
  iv.pose_data = Array2D<double>(100, 3);
  const auto v = validate_pats_interval(iv);
  EXPECT_FALSE(v.ok());
  EXPECT_TRUE(mentions(v, "pose/data has 3 columns, expected 104")) << v.reason();
}

// A key the model never reads, of another width (a 64-bin log_mel_512, pose/confidence with one
// column per joint): left out with a note, as one whose values it could not use, so a good
// interval is not lost over it; readers that copy the keys on leave it out the same way.
TEST(PatsValidation, WrongColumnsInAKeyTheModelIgnoresLeaveTheKeyOut) {
  auto iv = make_pats_interval(100, 6);
  iv.log_mel_512 = Array2D<float>(iv.log_mel_512->rows, 64, 0.5f);
  iv.pose_confidence = Array2D<double>(100, 52, 0.9);
  const auto v = validate_pats_interval(iv);
  EXPECT_TRUE(v.ok()) << v.reason();
  EXPECT_FALSE(v.has_log_mel_512);
  EXPECT_TRUE(notes_mention(v, "audio/log_mel_512 unreadable, left out: audio/log_mel_512 has 64 columns, expected 128")) << joined(v.notes);
  EXPECT_TRUE(notes_mention(v, "pose/confidence unreadable, left out: pose/confidence has 52 columns, expected 104")) << joined(v.notes);
  const auto left_out = leave_out_unusable_keys(iv);
  EXPECT_EQ(left_out.size(), 2u);
  EXPECT_FALSE(iv.log_mel_512.has_value());
  EXPECT_FALSE(iv.pose_confidence.has_value());
  iv.text_bert = Array2D<float>(100, 1024, 0.1f);  // another BERT: the model's own input, refused
  EXPECT_TRUE(mentions(validate_pats_interval(iv), "text/bert has 1024 columns, expected 768"));
}

TEST(PatsValidation, LogMel400LengthIsCheckedByTime) {
  auto iv = make_pats_interval(150, 7);  // 10 s: 1000 mel frames
  iv.log_mel_400 = Array2D<float>(995, kLogMel400Bins);  // 0.05 s short: within tolerance
  auto v = validate_pats_interval(iv);
  EXPECT_TRUE(v.ok());
  EXPECT_EQ(v.covered_frames, 150u);
  EXPECT_EQ(v.length_notes, 0u);
  iv.log_mel_400 = Array2D<float>(900, kLogMel400Bins);  // 1 s short: the segments stop where the mel does
  v = validate_pats_interval(iv);
  EXPECT_TRUE(v.ok()) << v.reason();
  EXPECT_EQ(v.covered_frames, 136u);  // floor((9.0 + 0.1) * 15)
  EXPECT_TRUE(notes_mention(v, "audio/log_mel_400 covers 9.00 s")) << joined(v.notes);
  iv.log_mel_400 = Array2D<float>(300, kLogMel400Bins);  // 3 s: not one segment
  v = validate_pats_interval(iv);
  EXPECT_FALSE(v.ok());
  EXPECT_TRUE(mentions(v, "together cover only 46 frames")) << v.reason();
}

TEST(PatsValidation, LogMel512AcceptsAnyPlausibleNativeRate) {
  auto iv = make_pats_interval(150, 8);  // 10 s
  // librosa center=True frames: 1 + floor(sr * 10 / 512).
  for (double sr : {8000.0, 16000.0, 22050.0, 44100.0, 48000.0, 96000.0, 192000.0}) {  // studio recordings too
    iv.log_mel_512 = Array2D<float>(1 + static_cast<std::size_t>(sr * 10 / 512), kLogMel512Bins);
    const auto v = validate_pats_interval(iv);
    EXPECT_TRUE(v.ok()) << sr;
    EXPECT_EQ(v.length_notes, 0u) << sr;
  }
  // An implausible length is noted (log_mel_512 is optional and nothing cuts windows from it).
  for (double sr : {4000.0, 384000.0}) {
    iv.log_mel_512 = Array2D<float>(1 + static_cast<std::size_t>(sr * 10 / 512), kLogMel512Bins);
    const auto v = validate_pats_interval(iv);
    EXPECT_TRUE(v.ok()) << sr;
    EXPECT_TRUE(notes_mention(v, "audio/log_mel_512 has")) << joined(v.notes);
  }
}

TEST(PatsValidation, AnEmptySpectrogramSaysSo) {
  auto iv = make_pats_interval(150, 9);
  iv.log_mel_400 = Array2D<float>(0, kLogMel400Bins);
  const auto v = validate_pats_interval(iv);
  EXPECT_EQ(v.reason(), "audio/log_mel_400 has no rows (no audio)");
  EXPECT_EQ(v.covered_frames, 0u);
}

// Like a key's length (PATS' loader reads the file's own frames), a CSV duration that differs
// from the pose's is a note, not a failure.
TEST(PatsValidation, ACsvDurationThatDisagreesIsANote) {
  const auto iv = make_pats_interval(150, 9);
  const auto close = validate_pats_interval(iv, 10.1);
  EXPECT_TRUE(close.ok());
  EXPECT_FALSE(notes_mention(close, "the CSV row lasts"));
  const auto v = validate_pats_interval(iv, 12.0);
  EXPECT_TRUE(v.ok()) << v.reason();
  EXPECT_TRUE(notes_mention(v, "the CSV row lasts 12.00 s but pose/data covers 10.00 s (150 frames at 15/s): the file's frames are used"))
      << joined(v.notes);
  EXPECT_EQ(v.covered_frames, 150u);
}

TEST(PatsValidation, EmptyAndShortIntervalsFail) {
  // The required keys there with no rows. (Emptied in place: GCC 12 with the sanitizers misreads
  // engaging an empty optional here, -Wmaybe-uninitialized inside std::vector.)
  PatsInterval empty = make_pats_interval(64, 10);
  for (auto* a : {&*empty.pose_data, &*empty.pose_normalize}) {
    a->rows = 0;
    a->values.clear();
  }
  empty.log_mel_400->rows = 0;
  empty.log_mel_400->values.clear();
  EXPECT_TRUE(mentions(validate_pats_interval(empty), "empty interval"));
  const auto v = validate_pats_interval(make_pats_interval(40, 10));
  EXPECT_FALSE(v.ok());
  EXPECT_TRUE(mentions(v, "only 40 frames, fewer than one 64-frame segment")) << v.reason();
}

TEST(PatsValidation, CountNonFinite) {
  const float f[] = {1, std::nanf(""), 2, -std::numeric_limits<float>::infinity()};
  std::size_t first = 99;
  EXPECT_EQ(count_non_finite(f, 4, &first), 2u);
  EXPECT_EQ(first, 1u);
  const double d[] = {1, 2, 3};
  EXPECT_EQ(count_non_finite(d, 3), 0u);
}

}  // namespace
}  // namespace zsm
