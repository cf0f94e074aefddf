// Behaviour of a small trained model on the toy corpus (tests/model/toy_gesture_corpus.h), whose
// styles are known numbers: the style input must move amplitude and speed toward the target
// speaker, and the content input must matter. ctest runs every TEST in its own process, so the
// checks that share the trained model are one TEST: the model is trained once.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "model/trainer.h"
#include "model/zsmstm_runner.h"
#include "tests/model/toy_gesture_corpus.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

using testing::ToyStyle;

constexpr std::size_t kFrames = 256;
constexpr int kTrainSteps = 800;
constexpr std::size_t kSeg = 32;  // toy_config().segment_frames

double amplitude(const Array2D<float>& pose) {  // mean over columns of the std over time
  double total = 0;
  for (std::size_t c = 0; c < pose.cols; ++c) {
    double sum = 0, sq = 0;
    for (std::size_t t = 0; t < pose.rows; ++t) {
      sum += pose.at(t, c);
      sq += pose.at(t, c) * pose.at(t, c);
    }
    const double m = sum / static_cast<double>(pose.rows);
    total += std::sqrt(std::max(0.0, sq / static_cast<double>(pose.rows) - m * m));
  }
  return total / static_cast<double>(pose.cols);
}

double speed(const Array2D<float>& pose) {  // mean |x[t+1] - x[t]|
  double total = 0;
  for (std::size_t t = 1; t < pose.rows; ++t)
    for (std::size_t c = 0; c < pose.cols; ++c) total += std::abs(pose.at(t, c) - pose.at(t - 1, c));
  return total / static_cast<double>((pose.rows - 1) * pose.cols);
}

double l1(const Array2D<float>& a, const Array2D<float>& b) {
  double total = 0;
  for (std::size_t i = 0; i < a.values.size(); ++i) total += std::abs(a.values[i] - b.values[i]);
  return total / static_cast<double>(a.values.size());
}

const ToyStyle& style_named(const std::string& name) {
  static const auto styles = testing::toy_styles();
  for (const auto& s : styles)
    if (s.speaker == name) return s;
  throw std::runtime_error("no toy style " + name);
}

// A held-out interval of `speaker` (content seed not seen in training) as 64-frame segments.
std::vector<IntervalFeatures> held_out_segments(const std::string& speaker, std::uint32_t content_seed) {
  const IntervalFeatures f = testing::toy_interval(style_named(speaker), kFrames, content_seed, "test");
  std::vector<IntervalFeatures> out;
  for (std::size_t first = 0; first + kSeg <= kFrames; first += kSeg) out.push_back(slice_frames(f, first, kSeg));
  return out;
}

class TrainedToyModel : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    set_torch_threads(1);
    dir_ = std::make_unique<testing::TempDir>("zsm_behaviour");
    std::vector<IntervalFeatures> train, dev;
    std::uint32_t seed = 1;
    for (const auto& s : testing::toy_styles()) {
      for (int k = 0; k < 5; ++k) train.push_back(testing::toy_interval(s, kFrames, seed++, "train"));
      for (int k = 0; k < 2; ++k) dev.push_back(testing::toy_interval(s, kFrames, 1000 + seed++, "dev"));
    }
    TrainerOptions o;
    o.config = testing::toy_config();
    o.seed = 3;
    Trainer trainer(o, std::move(train), std::move(dev));
    for (int i = 0; i < kTrainSteps; ++i) trainer.step();
    dev_l1_ = trainer.dev_l1();
    baseline_l1_ = trainer.mean_pose_dev_l1();
    probe_ = trainer.fader_probe();
    std::printf("[toy model] %d steps: dev L1 %.2f (mean-pose baseline %.2f); fader probe R^2 from h_content %.3f, from h_style %.3f (%zu segments, %zu speakers)\n",
                kTrainSteps, dev_l1_, baseline_l1_, probe_.r2_from_content, probe_.r2_from_style, probe_.segments, probe_.speakers);
    path_ = (*dir_ / "toy.zsm").string();
    trainer.save(path_);
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static std::unique_ptr<testing::TempDir> dir_;
  static std::string path_;
  static double dev_l1_, baseline_l1_;
  static FaderProbeResult probe_;
};

std::unique_ptr<testing::TempDir> TrainedToyModel::dir_;
std::string TrainedToyModel::path_;
double TrainedToyModel::dev_l1_ = 0, TrainedToyModel::baseline_l1_ = 0;
FaderProbeResult TrainedToyModel::probe_;

void check_style_swap(const std::string& path_) {
  ZsmstmRunner runner(path_);
  const auto source = held_out_segments("small_slow", 5001);
  const auto own_style = runner.style_embedding(held_out_segments("small_slow", 5002));
  const auto large_style = runner.style_embedding(held_out_segments("large_slow", 5003));
  const auto fast_style = runner.style_embedding(held_out_segments("small_fast", 5004));
  double amp_own = 0, amp_large = 0, speed_own = 0, speed_fast = 0;
  for (const auto& seg : source) {
    const auto own = runner.generate(seg, own_style);
    amp_own += amplitude(own);
    speed_own += speed(own);
    amp_large += amplitude(runner.generate(seg, large_style));
    speed_fast += speed(runner.generate(seg, fast_style));
  }
  // Ground truth of the same content in each style (the toy corpus' counterfactuals).
  const double n = static_cast<double>(source.size());
  double gt_amp_own = 0, gt_amp_large = 0, gt_speed_own = 0, gt_speed_fast = 0;
  for (const auto& seg : held_out_segments("large_slow", 5001)) gt_amp_large += amplitude(seg.pose);
  for (const auto& seg : held_out_segments("small_fast", 5001)) gt_speed_fast += speed(seg.pose);
  for (const auto& seg : source) {
    gt_amp_own += amplitude(seg.pose);
    gt_speed_own += speed(seg.pose);
  }
  std::printf("[style swap] amplitude own %.2f -> large-style %.2f (truth %.2f -> %.2f); speed own %.3f -> fast-style %.3f (truth %.3f -> %.3f)\n",
              amp_own / n, amp_large / n, gt_amp_own / n, gt_amp_large / n, speed_own / n, speed_fast / n, gt_speed_own / n,
              gt_speed_fast / n);
  EXPECT_GT(amp_large, 1.3 * amp_own);
  EXPECT_LT(std::abs(amp_large - gt_amp_large), std::abs(amp_own - gt_amp_large));
  EXPECT_GT(speed_fast, 1.2 * speed_own);
  EXPECT_LT(std::abs(speed_fast - gt_speed_fast), std::abs(speed_own - gt_speed_fast));
}

void check_zeroed_content(const std::string& path_) {
  ZsmstmRunner runner(path_);
  double with_content = 0, without = 0;
  for (const auto& speaker : {"small_fast", "large_slow"}) {
    const auto style = runner.style_embedding(held_out_segments(speaker, 6001));
    for (auto seg : held_out_segments(speaker, 6002)) {
      with_content += l1(runner.generate(seg, style), seg.pose);
      std::fill(seg.text.values.begin(), seg.text.values.end(), 0.f);
      std::fill(seg.mel.values.begin(), seg.mel.values.end(), 0.f);
      without += l1(runner.generate(seg, style), seg.pose);
    }
  }
  std::printf("[content] L1 with content %.2f, with zeroed content %.2f\n", with_content, without);
  EXPECT_GT(without, 1.5 * with_content);
}

TEST_F(TrainedToyModel, LearnsUsesStyleAndContentAndKeepsStyleOutOfContent) {
  {
    SCOPED_TRACE("dev L1 well below the mean-pose baseline");
    EXPECT_LT(dev_l1_, 0.6 * baseline_l1_);
  }
  {
    SCOPED_TRACE("style swap moves amplitude and speed toward the target speaker");
    check_style_swap(path_);
  }
  {
    SCOPED_TRACE("zeroed content degrades L1 clearly");
    check_zeroed_content(path_);
  }
  {
    SCOPED_TRACE("fader: a probe finds the speaker style in h_style, much less in h_content");
    EXPECT_GT(probe_.r2_from_style, 0.5);
    EXPECT_LT(probe_.r2_from_content, probe_.r2_from_style - 0.2);
  }
}

}  // namespace
}  // namespace zsm
