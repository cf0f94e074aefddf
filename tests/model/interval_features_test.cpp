#include "model/interval_features.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "model/segment_dataset.h"
#include "pose/pats_skeleton.h"
#include "tests/model/toy_gesture_corpus.h"

namespace zsm {
namespace {

PatsInterval interval_with_indices(std::size_t frames, std::size_t mel_frames) {
  PatsInterval in;
  in.pose_normalize = Array2D<double>(frames, kPatsPoseColumns);
  for (std::size_t t = 0; t < frames; ++t)
    for (std::size_t c = 0; c < static_cast<std::size_t>(kPatsPoseColumns); ++c) in.pose_normalize->at(t, c) = 1000.0 * static_cast<double>(t) + static_cast<double>(c);
  in.log_mel_400 = Array2D<float>(mel_frames, kLogMel400Bins);
  for (std::size_t m = 0; m < mel_frames; ++m)
    for (std::size_t b = 0; b < static_cast<std::size_t>(kLogMel400Bins); ++b) in.log_mel_400->at(m, b) = static_cast<float>(m);
  in.text_bert = Array2D<float>(frames, kBertDim, 0.5f);
  return in;
}

TEST(IntervalFeatures, MelWindowsAreAlignedByTime) {
  const ModelConfig c = ModelConfig::cpu();
  const auto f = extract_interval_features(interval_with_indices(30, 200), c, "x.h5");
  ASSERT_EQ(f.frames(), 30u);
  ASSERT_EQ(f.mel.cols, 7u * 64u);
  // Pose frame t starts at t / 15 s; mel frames are 1/100 s apart: frame 3 -> 0.2 s -> mel 20,
  // frame 1 -> 0.0667 s -> first mel frame at or after it is 7.
  EXPECT_EQ(f.mel.at(0, 0), 0.f);
  EXPECT_EQ(f.mel.at(1, 0), 7.f);
  EXPECT_EQ(f.mel.at(3, 0), 20.f);
  EXPECT_EQ(f.mel.at(3, 64 * 6), 26.f);
  EXPECT_EQ(f.mel.at(29, 0), 194.f);
  EXPECT_EQ(f.mel.at(29, 64 * 6), 199.f);  // clamped to the last mel frame
}

TEST(IntervalFeatures, PoseIsTheJointSubsetXThenY) {
  const ModelConfig c = ModelConfig::cpu();
  const auto f = extract_interval_features(interval_with_indices(5, 40), c, "x.h5");
  ASSERT_EQ(f.pose.cols, 22u);
  EXPECT_EQ(f.pose.at(2, 0), 2000.f + static_cast<float>(pats_x_column(1)));
  EXPECT_EQ(f.pose.at(2, 10), 2000.f + static_cast<float>(pats_x_column(31)));
  EXPECT_EQ(f.pose.at(2, 11), 2000.f + static_cast<float>(pats_y_column(1)));
  EXPECT_EQ(f.pose.at(2, 21), 2000.f + static_cast<float>(pats_y_column(31)));
}

TEST(IntervalFeatures, MissingKeyNamesFileAndKey) {
  PatsInterval in = interval_with_indices(5, 40);
  in.text_bert.reset();
  try {
    extract_interval_features(in, ModelConfig::cpu(), "speaker/42.h5");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "speaker/42.h5");
    EXPECT_NE(std::string(e.what()).find("text/bert"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("<stem>.bert.npy"), std::string::npos) << e.what();  // what to give it
    EXPECT_EQ(std::string(e.what()).find("training"), std::string::npos) << e.what();  // also read by style add, synthesize
  }
  // The raw ingest's record of why it wrote none is said with it.
  in.attributes["text/bert:absent"] = "no word timings";
  try {
    extract_interval_features(in, ModelConfig::cpu(), "speaker/42.h5");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.problem().find("missing key text/bert (no word timings), which the model reads: the words"), 0u) << e.what();
  }
}

// A file can change after ingest: a NaN or infinity in a key the model reads fails the interval,
// named, instead of reaching a style, a bank or a pose.
TEST(IntervalFeatures, ANonFiniteValueInAKeyTheModelReadsNamesFileKeyAndPlace) {
  const auto problem = [](PatsInterval in) {
    try {
      extract_interval_features(in, ModelConfig::cpu(), "speaker/42.h5");
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), "speaker/42.h5");
      return e.problem();
    }
    return std::string("read");
  };
  PatsInterval pose = interval_with_indices(5, 40);
  pose.pose_normalize->at(3, 7) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(problem(pose), "pose/normalize has 1 NaN or infinite value (first at row 3, column 7)");
  PatsInterval mel = interval_with_indices(5, 40);
  mel.log_mel_400->at(2, 1) = -std::numeric_limits<float>::infinity();
  EXPECT_EQ(problem(mel), "audio/log_mel_400 has 1 NaN or infinite value (first at row 2, column 1)");
  PatsInterval bert = interval_with_indices(5, 40);
  bert.text_bert->at(4, 0) = std::numeric_limits<float>::quiet_NaN();
  bert.text_bert->at(4, 1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(problem(bert), "text/bert has 2 NaN or infinite values (first at row 4, column 0)");
  EXPECT_EQ(problem(interval_with_indices(5, 40)), "read");
}

TEST(IntervalFeatures, NormalisationGivesMeanZeroStdHalfOnTraining) {
  std::vector<IntervalFeatures> train;
  for (std::uint32_t s = 0; s < 3; ++s) train.push_back(testing::toy_interval(testing::toy_styles()[s], 100, s + 1, "train"));
  const FeatureStats stats = compute_feature_stats(train, 8);
  for (auto& f : train) normalize_features(f, stats);
  for (std::size_t c = 0; c < 6; ++c) {
    double sum = 0, sq = 0, n = 0;
    for (const auto& f : train)
      for (std::size_t t = 0; t < f.frames(); ++t) {
        sum += f.pose.at(t, c);
        sq += f.pose.at(t, c) * f.pose.at(t, c);
        n += 1;
      }
    EXPECT_NEAR(sum / n, 0.0, 1e-4);
    EXPECT_NEAR(std::sqrt(sq / n), 0.5, 1e-3);
  }
  const Array2D<float> back = denormalize_pose(train[0].pose, stats);
  const Array2D<float> original = testing::toy_interval(testing::toy_styles()[0], 100, 1, "train").pose;
  for (std::size_t i = 0; i < back.values.size(); ++i) EXPECT_NEAR(back.values[i], original.values[i], 1e-2);
}

TEST(SegmentDataset, StylePartnerIsAnotherSegmentOfTheSameSpeakerApartFromTheContent) {
  std::vector<IntervalFeatures> intervals;
  const auto styles = testing::toy_styles();
  for (std::uint32_t s = 0; s < 6; ++s) intervals.push_back(testing::toy_interval(styles[s % 2], 160, s + 1, "train"));
  SegmentDataset data(std::move(intervals), 64, 16);
  ASSERT_GT(data.size(), 10u);
  for (std::size_t i = 0; i < data.size(); ++i)
    for (std::uint64_t draw : {0ull, 17ull, 123456789ull}) {
      const std::size_t j = data.style_partner(i, draw);
      EXPECT_NE(j, i);
      EXPECT_EQ(data.interval_of(j).speaker, data.interval_of(i).speaker);
      const bool same_interval = data.segment(j).interval == data.segment(i).interval;
      const std::size_t a = data.segment(i).first, b = data.segment(j).first;
      EXPECT_TRUE(!same_interval || (a > b ? a - b : b - a) >= 64);
    }
}

}  // namespace
}  // namespace zsm
