// Whole-interval synthesis (model/interval_synthesis.h) with a small model trained on the toy corpus
// (tests/model/toy_gesture_corpus.h, whose styles and content timing are known): no jumps at the
// window seams, a swapped style moves the behaviour metrics (eval/behaviour_metrics.h) toward the
// target speaker's, and one style on two sources keeps each source's timing. One TEST: the model is
// trained once (ctest runs every TEST in its own process).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>

#include "eval/behaviour_metrics.h"
#include "model/interval_synthesis.h"
#include "model/trainer.h"
#include "model/zsmstm_runner.h"
#include "pose/generated_pose_completion.h"
#include "tests/model/toy_gesture_corpus.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

using testing::ToyStyle;

constexpr std::size_t kFrames = 256;
constexpr int kTrainSteps = 800;

const ToyStyle& style_named(const std::string& name) {
  static const auto styles = testing::toy_styles();
  for (const auto& s : styles)
    if (s.speaker == name) return s;
  throw std::runtime_error("no toy style " + name);
}

IntervalFeatures held_out(const std::string& speaker, std::uint32_t seed, std::size_t frames = kFrames) {
  return testing::toy_interval(style_named(speaker), frames, seed, "test");
}

// A speaker's style from a held-out interval of theirs (mean of its segment styles).
std::vector<float> style_of(const ZsmstmRunner& runner, const std::string& speaker, std::uint32_t seed) {
  const auto f = held_out(speaker, seed);
  const std::size_t s = static_cast<std::size_t>(runner.info().config.segment_frames);
  std::vector<IntervalFeatures> segs;
  for (std::size_t first = 0; first + s <= f.frames(); first += s) segs.push_back(slice_frames(f, first, s));
  return runner.style_embedding(segs);
}

// Per-step speed: mean over columns of |p[t+1] - p[t]|, for t = 0 .. T-2.
std::vector<double> steps(const Array2D<float>& p) {
  std::vector<double> v;
  for (std::size_t t = 1; t < p.rows; ++t) {
    double s = 0;
    for (std::size_t c = 0; c < p.cols; ++c) s += std::abs(p.at(t, c) - p.at(t - 1, c));
    v.push_back(s / static_cast<double>(p.cols));
  }
  return v;
}

double mean(const std::vector<double>& v) { return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()); }

double correlation(std::vector<double> a, std::vector<double> b) {
  const double ma = mean(a), mb = mean(b);
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += (a[i] - ma) * (b[i] - mb);
    aa += (a[i] - ma) * (a[i] - ma);
    bb += (b[i] - mb) * (b[i] - mb);
  }
  return ab / std::sqrt(aa * bb + 1e-12);
}

std::vector<double> smoothed(const std::vector<double>& v, int half) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    double s = 0;
    int n = 0;
    for (int d = -half; d <= half; ++d) {
      const auto j = static_cast<std::ptrdiff_t>(i) + d;
      if (j < 0 || j >= static_cast<std::ptrdiff_t>(v.size())) continue;
      s += v[static_cast<std::size_t>(j)];
      ++n;
    }
    out[i] = s / n;
  }
  return out;
}

// Behaviour metrics of a toy pose (joints 3, 6, 2): completed to a PATS array first.
BehaviourMetrics metrics(const Array2D<float>& pose) {
  const std::vector<int> joints = {3, 6, 2};
  const auto full = complete_generated_pose(pose, joints, std::vector<double>(104, 0.0), Array2D<double>(pose.rows, 104));
  return compute_behaviour_metrics(full, joints, {3, 6});
}

class TrainedToySynthesis : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    set_torch_threads(1);
    dir_ = std::make_unique<testing::TempDir>("zsm_synthesis_behaviour");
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
    std::printf("[toy model] %d steps: dev L1 %.2f (mean-pose baseline %.2f)\n", kTrainSteps, trainer.dev_l1(), trainer.mean_pose_dev_l1());
    path_ = (*dir_ / "toy.zsm").string();
    trainer.save(path_);
  }
  static void TearDownTestSuite() { dir_.reset(); }
  static std::unique_ptr<testing::TempDir> dir_;
  static std::string path_;
};
std::unique_ptr<testing::TempDir> TrainedToySynthesis::dir_;
std::string TrainedToySynthesis::path_;

// Speed at the seams (the frames where two windows blend, and the step into them) against speed
// elsewhere; the same for plain concatenation of non-overlapping windows (hard cuts), which is what
// the blending is there to avoid.
void check_seams(const ZsmstmRunner& runner) {
  const auto w = default_windowing(static_cast<std::size_t>(runner.info().config.segment_frames));
  double seam = 0, inside = 0, cut = 0, cut_inside = 0;
  std::size_t n_seam = 0, n_inside = 0, n_cut = 0, n_cut_inside = 0;
  for (const auto& speaker : {"small_fast", "large_slow", "large_fast"}) {
    const auto style = style_of(runner, speaker, 7000);
    for (std::uint32_t seed : {7001u, 7002u}) {
      const auto content = held_out(speaker, seed, 300);
      const auto out = synthesize_interval(runner, content, style);
      ASSERT_EQ(out.rows, 300u);
      const auto v = steps(out);  // v[t] = step t -> t+1
      const auto starts = synthesis_window_starts(300, w);
      std::vector<bool> is_seam(v.size(), false);
      for (std::size_t k = 1; k < starts.size(); ++k)
        for (std::size_t t = starts[k] + w.warmup - 1; t < starts[k] + w.warmup + w.crossfade && t < v.size(); ++t) is_seam[t] = true;
      for (std::size_t t = 0; t < v.size(); ++t) (is_seam[t] ? seam : inside) += v[t], (is_seam[t] ? n_seam : n_inside) += 1;

      // Hard cuts: windows at 0, S, 2S, ... (and the end-aligned tail), each taken whole.
      const std::size_t S = w.segment;
      Array2D<float> hard(300, out.cols);
      for (std::size_t first = 0; first < 300; first += S) {
        const std::size_t s0 = std::min(first, 300 - S);
        const auto g = runner.generate(synthesis_window_input(content, s0, S, out.cols), style);
        for (std::size_t i = first - s0; i < S; ++i)
          for (std::size_t c = 0; c < out.cols; ++c) hard.at(s0 + i, c) = g.at(i, c);
      }
      const auto vh = steps(hard);
      for (std::size_t t = 0; t < vh.size(); ++t) {
        const bool border = (t + 1) % S == 0;
        (border ? cut : cut_inside) += vh[t], (border ? n_cut : n_cut_inside) += 1;
      }
    }
  }
  const double ratio = (seam / static_cast<double>(n_seam)) / (inside / static_cast<double>(n_inside));
  const double cut_ratio = (cut / static_cast<double>(n_cut)) / (cut_inside / static_cast<double>(n_cut_inside));
  std::printf("[seams] blended: speed at seams / elsewhere %.2f (%zu seam steps); hard cuts: at borders / elsewhere %.2f (%zu borders)\n",
              ratio, n_seam, cut_ratio, n_cut);
  EXPECT_LT(ratio, 1.3);
  EXPECT_LT(ratio, cut_ratio);
}

// A source performed in its own style and in another: wrist velocity and bounding-box perimeter
// move toward the target's, measured against the toy corpus' counterfactual (the same content
// performed by the target).
void check_style_swap(const ZsmstmRunner& runner) {
  struct Case {
    const char *source, *target;
  };
  for (const Case c : {Case{"small_slow", "large_fast"}, Case{"large_fast", "small_slow"}}) {
    const auto content = held_out(c.source, 7101);
    const auto own = metrics(synthesize_interval(runner, content, style_of(runner, c.source, 7102)));
    const auto swapped = metrics(synthesize_interval(runner, content, style_of(runner, c.target, 7103)));
    const auto truth = metrics(held_out(c.target, 7101).pose);
    const auto source_truth = metrics(content.pose);
    std::printf("[style swap %s -> %s] wrist velocity own %.1f -> swapped %.1f (truth: source %.1f, target %.1f); "
                "bbox perimeter own %.1f -> swapped %.1f (truth: source %.1f, target %.1f)\n",
                c.source, c.target, own.wrist_velocity, swapped.wrist_velocity, source_truth.wrist_velocity, truth.wrist_velocity,
                own.bbox_perimeter, swapped.bbox_perimeter, source_truth.bbox_perimeter, truth.bbox_perimeter);
    // The share of Dist.(X, target) of the paper: the swapped output is closer to the target.
    EXPECT_LT(std::abs(swapped.wrist_velocity - truth.wrist_velocity), 0.5 * std::abs(own.wrist_velocity - truth.wrist_velocity));
    EXPECT_LT(std::abs(swapped.bbox_perimeter - truth.bbox_perimeter), 0.5 * std::abs(own.bbox_perimeter - truth.bbox_perimeter));
  }
}

// One style on two sources: each output's motion energy follows its own source's timing (the
// ground truth of that content in that style) more than the other source's.
void check_timing(const ZsmstmRunner& runner) {
  const auto style = style_of(runner, "large_slow", 7200);
  const auto a = held_out("small_fast", 7201), b = held_out("small_fast", 7202);
  const auto ea = smoothed(steps(synthesize_interval(runner, a, style)), 2);
  const auto eb = smoothed(steps(synthesize_interval(runner, b, style)), 2);
  const auto ta = smoothed(steps(held_out("large_slow", 7201).pose), 2);
  const auto tb = smoothed(steps(held_out("large_slow", 7202).pose), 2);
  const double aa = correlation(ea, ta), ab = correlation(ea, tb), bb = correlation(eb, tb), ba = correlation(eb, ta);
  std::printf("[timing] energy correlation: A with A's timing %.2f, with B's %.2f; B with B's %.2f, with A's %.2f\n", aa, ab, bb, ba);
  EXPECT_GT(aa, ab + 0.3);
  EXPECT_GT(bb, ba + 0.3);
}

void check_short_interval(const ZsmstmRunner& runner) {
  const auto content = held_out("small_fast", 7301, 20);
  const auto out = synthesize_interval(runner, content, style_of(runner, "small_fast", 7302));
  ASSERT_EQ(out.rows, 20u);
  for (float v : out.values) EXPECT_TRUE(std::isfinite(v));
  // Batched requests give what one at a time gives.
  const auto style = style_of(runner, "large_slow", 7303);
  const auto longer = held_out("large_slow", 7304, 100);
  const auto both = synthesize_intervals(runner, {{&content, &style}, {&longer, &style}}, 3);
  const auto alone = synthesize_interval(runner, longer, style);
  ASSERT_EQ(both[1].rows, 100u);
  for (std::size_t i = 0; i < alone.values.size(); ++i) EXPECT_NEAR(both[1].values[i], alone.values[i], 1e-3);
}

TEST_F(TrainedToySynthesis, SeamFreeStyleMovesMetricsAndSourceTimingIsKept) {
  const ZsmstmRunner runner(path_);
  {
    SCOPED_TRACE("no jumps at window seams");
    check_seams(runner);
  }
  {
    SCOPED_TRACE("style swap moves wrist velocity and bbox perimeter toward the target");
    check_style_swap(runner);
  }
  {
    SCOPED_TRACE("the same style on two sources keeps each source's timing");
    check_timing(runner);
  }
  {
    SCOPED_TRACE("short intervals and batching");
    check_short_interval(runner);
  }
}

}  // namespace
}  // namespace zsm
