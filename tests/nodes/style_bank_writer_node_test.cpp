#include "nodes/style_bank_writer_node.h"

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

const StyleBankModel kModel{"0123456789abcdef0123456789abcdef", "text,speech,pose", 2};

StyleBuildVector vec(const std::string& speaker, std::size_t first, float x) {
  return {speaker, "train", "iv_" + speaker, first, {x, 1.f}};
}

std::map<std::string, StyleSpeakerPlan> plan_of(const std::map<std::string, std::size_t>& segments) {
  std::map<std::string, StyleSpeakerPlan> plan;
  for (const auto& [speaker, n] : segments) plan[speaker] = {"seen", "catalog", n};
  return plan;
}

// Messages arrive in any order and mix speakers: a speaker is written only once all the segments
// its plan lists have arrived, and complete speakers share a transaction.
TEST(StyleBankWriterNode, WritesOnlyCompleteSpeakersAndBatchesThemIntoTransactions) {
  testing::TempDir dir;
  StyleBank bank = StyleBank::open((dir / "bank.db").string());
  StyleBankWriterNode writer(bank, kModel, plan_of({{"alice", 3}, {"bob", 2}, {"carol", 1}}), 4);

  StyleBuildVectors first;
  first.index = 1;
  first.vectors = {vec("alice", 0, 1), vec("bob", 0, 5)};
  writer(first);
  EXPECT_TRUE(bank.speakers().empty());  // nobody complete yet

  StyleBuildVectors second;
  second.index = 0;
  second.vectors = {vec("alice", 10, 3), vec("carol", 0, 7), vec("alice", 20, 2)};
  writer(second);
  // alice (3) and carol (1) complete: 4 vectors reach the transaction size, written together.
  EXPECT_EQ(writer.tally().transactions, 1u);
  ASSERT_EQ(bank.speakers().size(), 2u);
  const auto alice = bank.speaker("alice");
  ASSERT_TRUE(alice);
  EXPECT_EQ(alice->segments, 3u);
  ASSERT_EQ(alice->mean.size(), 2u);
  EXPECT_FLOAT_EQ(alice->mean[0], 2.f);
  EXPECT_FALSE(bank.speaker("bob"));

  StyleBuildVectors third;
  third.index = 2;
  third.vectors = {vec("bob", 10, 7)};
  writer(third);
  EXPECT_FALSE(bank.speaker("bob"));  // complete, but below the transaction size: waits for flush
  writer.flush();
  EXPECT_EQ(writer.tally().transactions, 2u);
  const auto bob = bank.speaker("bob");
  ASSERT_TRUE(bob);
  EXPECT_FLOAT_EQ(bob->mean[0], 6.f);
  EXPECT_EQ(writer.tally().vectors_written, 6u);
  for (const auto& name : {"alice", "bob", "carol"}) EXPECT_TRUE(writer.tally().speakers.at(name).written) << name;
}

// Failed segments count toward completion (the speaker is written with the vectors it has, and
// the failure is reported); a speaker whose every segment failed is not written at all.
TEST(StyleBankWriterNode, FailedSegmentsCompleteASpeakerAndAreReported) {
  testing::TempDir dir;
  StyleBank bank = StyleBank::open((dir / "bank.db").string());
  StyleBankWriterNode writer(bank, kModel, plan_of({{"alice", 3}, {"dave", 2}}), 1000);
  StyleBuildVectors in;
  in.vectors = {vec("alice", 0, 1)};
  in.failures = {{"alice", 2, "iv_alice2.h5: missing key text/bert"}, {"dave", 2, "iv_dave.h5: truncated"}};
  writer(in);
  writer.flush();
  const auto& tally = writer.tally();
  EXPECT_TRUE(tally.speakers.at("alice").written);
  EXPECT_EQ(tally.speakers.at("alice").vectors, 1u);
  EXPECT_EQ(tally.speakers.at("alice").segments_failed, 2u);
  ASSERT_FALSE(tally.speakers.at("alice").problems.empty());
  EXPECT_NE(tally.speakers.at("alice").problems[0].find("text/bert"), std::string::npos);
  EXPECT_FALSE(tally.speakers.at("dave").written);
  EXPECT_EQ(tally.speakers.at("dave").segments_failed, 2u);
  EXPECT_FALSE(bank.speaker("dave"));
  ASSERT_TRUE(bank.speaker("alice"));
  EXPECT_EQ(bank.source_segments("alice"), 3u);  // what a rerun compares: the plan's count
}

TEST(StyleBankWriterNode, AVectorOfASpeakerOutsideThePlanIsAProgrammingError) {
  testing::TempDir dir;
  StyleBank bank = StyleBank::open((dir / "bank.db").string());
  StyleBankWriterNode writer(bank, kModel, plan_of({{"alice", 1}}), 10);
  StyleBuildVectors in;
  in.vectors = {vec("eve", 0, 1)};
  EXPECT_THROW(writer(in), std::exception);
  EXPECT_TRUE(bank.speakers().empty());
}

}  // namespace
}  // namespace zsm
