// The study's design: the model's side drawn per stimulus (seeded, balanced), sessions with their
// attention checks, and key.csv written and read back.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "study/study_design.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

std::vector<StudyPair> make_pairs(std::size_t n) {
  std::vector<StudyPair> pairs;
  for (std::size_t i = 0; i < n; ++i)
    pairs.push_back({"src" + std::to_string(i), "spk_src", "spk_t" + std::to_string(i % 3), "ref" + std::to_string(i), i % 2 ? "unseen" : "seen"});
  return pairs;
}

TEST(StudyModelSides, AreBalancedSeededAndVaryWithTheSeed) {
  for (std::size_t n : {1u, 2u, 7u, 30u, 61u}) {
    for (std::uint64_t seed : {1u, 2u, 99u}) {
      const auto sides = balanced_model_sides(n, seed);
      ASSERT_EQ(sides.size(), n);
      const auto a = static_cast<std::size_t>(std::count(sides.begin(), sides.end(), 'A'));
      const auto b = static_cast<std::size_t>(std::count(sides.begin(), sides.end(), 'B'));
      EXPECT_EQ(a + b, n);
      EXPECT_LE(std::max(a, b) - std::min(a, b), 1u) << n << " " << seed;
      EXPECT_EQ(sides, balanced_model_sides(n, seed));
    }
  }
  // Not one fixed pattern: across seeds, a given stimulus gets both sides.
  std::set<std::vector<char>> patterns;
  std::set<char> first;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto sides = balanced_model_sides(30, seed);
    patterns.insert(sides);
    first.insert(sides[0]);
  }
  EXPECT_GT(patterns.size(), 15u);
  EXPECT_EQ(first.size(), 2u);
}

TEST(StudyDesign, SplitsIntoSessionsWithAttentionChecksAtTheStartAndTheMiddle) {
  const StudyDesign d = design_study(make_pairs(7), 3, 5);
  EXPECT_EQ(d.sessions, 3u);  // 3 + 3 + 1
  std::map<std::size_t, std::vector<const StudyStimulus*>> by_session;
  for (const auto& s : d.stimuli) by_session[s.session].push_back(&s);
  ASSERT_EQ(by_session.size(), 3u);
  std::set<std::size_t> pairs_shown;
  for (const auto& [session, stimuli] : by_session) {
    std::size_t transfers = 0, checks = 0;
    for (std::size_t k = 0; k < stimuli.size(); ++k) {
      const StudyStimulus& s = *stimuli[k];
      EXPECT_EQ(s.position, k + 1);
      if (s.attention) {
        ++checks;
        EXPECT_EQ(s.model_side, '-');
        EXPECT_EQ(s.a_video, s.b_video);  // the same video on both sides
        // It reuses its pair's source video (the side that is not the model).
        const StudyStimulus& of = *std::find_if(d.stimuli.begin(), d.stimuli.end(), [&](const StudyStimulus& x) { return !x.attention && x.pair == s.pair; });
        EXPECT_EQ(s.a_video, of.model_side == 'A' ? of.b_video : of.a_video);
        EXPECT_EQ(of.session, s.session);
      } else {
        ++transfers;
        EXPECT_TRUE(s.model_side == 'A' || s.model_side == 'B');
        EXPECT_TRUE(pairs_shown.insert(s.pair).second) << "pair shown twice";
        EXPECT_NE(s.a_video, s.b_video);
        EXPECT_EQ(s.pair_info.source_id, "src" + std::to_string(s.pair));
      }
    }
    EXPECT_TRUE(stimuli.front()->attention) << "session " << session << " opens with a check";
    EXPECT_LE(transfers, 3u);
    EXPECT_EQ(checks, transfers >= 2 ? 2u : 1u);
    if (transfers >= 2) {
      EXPECT_TRUE(stimuli[transfers / 2 + 1]->attention);
    }
  }
  EXPECT_EQ(pairs_shown.size(), 7u);
  // The same seed gives the same design; another seed another order.
  const StudyDesign again = design_study(make_pairs(7), 3, 5);
  ASSERT_EQ(again.stimuli.size(), d.stimuli.size());
  for (std::size_t i = 0; i < d.stimuli.size(); ++i) {
    EXPECT_EQ(again.stimuli[i].id, d.stimuli[i].id);
    EXPECT_EQ(again.stimuli[i].model_side, d.stimuli[i].model_side);
  }
  bool differs = false;
  for (std::uint64_t seed = 6; seed < 12 && !differs; ++seed) {
    const StudyDesign other = design_study(make_pairs(7), 3, seed);
    for (std::size_t i = 0; i < d.stimuli.size(); ++i) differs |= other.stimuli[i].id != d.stimuli[i].id;
  }
  EXPECT_TRUE(differs);
  // No per-session limit: one session.
  EXPECT_EQ(design_study(make_pairs(7), 0, 5).sessions, 1u);
  EXPECT_THROW(design_study({}, 3, 5), std::invalid_argument);
}

TEST(StudyKey, RoundTripsThroughKeyCsvAndRejectsBadRows) {
  testing::TempDir dir("zsm_study_key");
  auto pairs = make_pairs(4);
  pairs[1].condition = "has, a comma";
  const StudyDesign d = design_study(pairs, 2, 11);
  const std::string path = (dir / "key.csv").string();
  write_study_key(path, d);
  const auto rows = read_study_key(path);
  ASSERT_EQ(rows.size(), d.stimuli.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].id, d.stimuli[i].id);
    EXPECT_EQ(rows[i].attention, d.stimuli[i].attention);
    EXPECT_EQ(rows[i].model_side, d.stimuli[i].model_side);
    EXPECT_EQ(rows[i].session, d.stimuli[i].session);
    EXPECT_EQ(rows[i].position, d.stimuli[i].position);
    EXPECT_EQ(rows[i].pair_info.condition, d.stimuli[i].pair_info.condition);
    EXPECT_EQ(rows[i].pair_info.reference_id, d.stimuli[i].pair_info.reference_id);
    EXPECT_EQ(rows[i].a_video, d.stimuli[i].a_video);
  }
  const std::string bad = (dir / "bad.csv").string();
  std::ofstream(bad) << "stimulus,kind,model_side\np01,transfer,C\n";
  EXPECT_THROW(read_study_key(bad), InputError);
  std::ofstream(bad) << "stimulus,kind,model_side\np01,transfer,A\np01,transfer,B\n";
  EXPECT_THROW(read_study_key(bad), InputError);
  std::ofstream(bad) << "stimulus,model_side\np01,A\n";
  EXPECT_THROW(read_study_key(bad), InputError);
  EXPECT_THROW(read_study_key((dir / "missing.csv").string()), InputError);
}

}  // namespace
}  // namespace zsm
