// `style merge` of sharded-build banks (pipeline/style_bank_merge.h), with banks written through
// the StyleBank API as the shards of a build would write them: the merge equals one bank written
// with every vector, and each refusal names its file and leaves `out` as it was. (The real
// `style build --shard` end to end: tests/e2e/style_bank_e2e_test.cpp.)
#include "pipeline/style_bank_merge.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/work_shard.h"
#include "storage/style_bank.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

const StyleBankModel kModel{"feedfacefeedfacefeedfacefeedface", "text,speech,pose", 4};

// A build's selection: speaker -> its segments (interval, first frame) and a vector each.
struct Segment {
  std::string speaker, interval_id;
  std::size_t first_frame;
  std::vector<float> values;
};

std::vector<Segment> selection() {
  std::vector<Segment> out;
  const char* speakers[] = {"ana", "ben", "cho"};
  for (int s = 0; s < 3; ++s)
    for (int iv = 0; iv < 5; ++iv)
      for (std::size_t f = 0; f < 3; ++f) {
        const float x = static_cast<float>(s * 100 + iv * 10 + static_cast<int>(f));
        out.push_back({speakers[s], std::string(speakers[s]) + "_iv" + std::to_string(iv), f * 32,
                       {x / 7, -x / 3, 1 / (x + 1), x * x / 1000}});
      }
  return out;
}

// Writes shard I/N of the selection as `style build --shard` would: the shard's intervals only,
// its plan (also of speakers none of whose segments were read: `failed` leaves out those of one
// interval), and complete when `finish`.
std::string write_shard(const testing::TempDir& dir, std::size_t index, std::size_t count, const std::string& selection_hash = "s1",
                        bool finish = true, const std::string& failed_interval = "") {
  const std::string path = (dir / ("shard-" + std::to_string(index) + "-of-" + std::to_string(count) + ".bank")).string();
  const WorkShard shard{index, count};
  StyleBank bank = StyleBank::open(path);
  std::map<std::string, StyleBankSpeakerRecord> speakers;
  StyleBankBuildRecord record;
  record.shard = shard.label();
  record.selection = selection_hash;
  record.settings = "catalog c.db, split all, speakers all";
  std::map<std::string, std::size_t> listed;
  std::size_t failed = 0;
  for (const auto& seg : selection()) {
    if (!shard.owns(seg.interval_id)) continue;
    ++listed[seg.speaker];
    if (seg.interval_id == failed_interval) {
      ++failed;
      continue;
    }
    auto& r = speakers[seg.speaker];
    r.speaker = seg.speaker;
    r.condition = seg.speaker == "cho" ? "unseen" : "seen";
    r.origin = "catalog";
    r.vectors.push_back({seg.interval_id, "train", seg.first_frame, seg.values});
  }
  for (const auto& [name, n] : listed) record.plan.emplace_back(name, StyleBankShardPlanEntry{name == "cho" ? "unseen" : "seen", n});
  bank.begin_sharded_build(record);
  for (auto& [name, r] : speakers) {
    r.source_segments = listed[name];
    bank.put_speakers(kModel, {r});
  }
  if (finish) bank.finish_sharded_build(failed);
  return path;
}

std::vector<std::string> write_shards(const testing::TempDir& dir, std::size_t count) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(write_shard(dir, i, count));
  return out;
}

// One bank with every vector of the selection, as a whole build writes it.
std::string write_whole(const testing::TempDir& dir, const std::string& failed_interval = "") {
  const std::string path = (dir / "whole.bank").string();
  StyleBank bank = StyleBank::open(path);
  std::map<std::string, StyleBankSpeakerRecord> speakers;
  for (const auto& seg : selection()) {
    auto& r = speakers[seg.speaker];
    r.speaker = seg.speaker;
    r.condition = seg.speaker == "cho" ? "unseen" : "seen";
    r.origin = "catalog";
    ++r.source_segments;
    if (seg.interval_id != failed_interval) r.vectors.push_back({seg.interval_id, "train", seg.first_frame, seg.values});
  }
  std::vector<StyleBankSpeakerRecord> all;
  for (auto& [name, r] : speakers) all.push_back(r);
  bank.put_speakers(kModel, all);
  return path;
}

void expect_same_bank(const std::string& a_path, const std::string& b_path) {
  const StyleBank a = StyleBank::open_read_only(a_path), b = StyleBank::open_read_only(b_path);
  EXPECT_EQ(a.checkpoint_hash(), b.checkpoint_hash());
  EXPECT_EQ(a.style_modalities(), b.style_modalities());
  EXPECT_EQ(a.style_dim(), b.style_dim());
  const auto sa = a.speakers(), sb = b.speakers();
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i) {
    EXPECT_EQ(sa[i].speaker, sb[i].speaker);
    EXPECT_EQ(sa[i].condition, sb[i].condition);
    EXPECT_EQ(sa[i].origin, sb[i].origin);
    EXPECT_EQ(sa[i].segments, sb[i].segments) << sa[i].speaker;
    EXPECT_EQ(a.source_segments(sa[i].speaker), b.source_segments(sb[i].speaker)) << sa[i].speaker;
    ASSERT_EQ(sa[i].mean.size(), sb[i].mean.size());
    EXPECT_EQ(0, std::memcmp(sa[i].mean.data(), sb[i].mean.data(), sa[i].mean.size() * sizeof(float))) << sa[i].speaker;
    EXPECT_EQ(sa[i].spread, sb[i].spread) << sa[i].speaker;
    const auto va = a.vectors(sa[i].speaker), vb = b.vectors(sb[i].speaker);
    ASSERT_EQ(va.size(), vb.size());
    for (std::size_t k = 0; k < va.size(); ++k) {
      EXPECT_EQ(va[k].interval_id, vb[k].interval_id);
      EXPECT_EQ(va[k].first_frame, vb[k].first_frame);
      EXPECT_EQ(va[k].split, vb[k].split);
      EXPECT_EQ(va[k].values, vb[k].values);
    }
  }
}

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

TEST(StyleBankMerge, MergedShardsEqualAWholeBuildForOneTwoAndThreeShards) {
  for (std::size_t n : {1u, 2u, 3u}) {
    testing::TempDir dir;
    auto shards = write_shards(dir, n);
    std::reverse(shards.begin(), shards.end());  // the order given does not matter
    const std::string out = (dir / "merged.bank").string();
    const auto report = merge_style_bank_shards(shards, out);
    EXPECT_EQ(report.shards, n);
    EXPECT_EQ(report.speakers, 3u);
    EXPECT_EQ(report.vectors, 45u);
    EXPECT_EQ(report.checkpoint_hash, kModel.checkpoint_hash);
    expect_same_bank(out, write_whole(dir));
    EXPECT_FALSE(StyleBank::open_read_only(out).build_record().has_value()) << "the merged bank is whole";
    EXPECT_NO_THROW(StyleBank::open_read_only(out).require_not_shard("style add"));
    EXPECT_TRUE(fs::exists(out + ".matrix")) << "the rows file is written for the first query";
    EXPECT_FALSE(fs::exists(out + ".merging"));
  }
}

TEST(StyleBankMerge, SegmentsThatFailedInAShardCountAsInAWholeBuild) {
  testing::TempDir dir;
  // ana_iv2's segments could not be read; whichever shard holds it lists them in its plan.
  std::vector<std::string> shards;
  for (std::size_t i = 0; i < 3; ++i) shards.push_back(write_shard(dir, i, 3, "s1", true, "ana_iv2"));
  const std::string out = (dir / "merged.bank").string();
  const auto report = merge_style_bank_shards(shards, out);
  EXPECT_EQ(report.segments_failed, 3u);
  EXPECT_EQ(report.vectors, 42u);
  expect_same_bank(out, write_whole(dir, "ana_iv2"));
  EXPECT_EQ(StyleBank::open_read_only(out).source_segments("ana"), 15u);
}

TEST(StyleBankMerge, RefusesWhatIsNotTheShardsOfOneBuildAndLeavesOutAsItWas) {
  testing::TempDir dir;
  const auto shards = write_shards(dir, 3);
  const std::string out = (dir / "out.bank").string();
  merge_style_bank_shards(shards, out);
  const auto before = StyleBank::open_read_only(out).content_stamp();
  const auto expect_refused = [&](const std::vector<std::string>& given, const std::string& names_file, const std::string& says,
                                  const std::string& to = "") {
    const std::string why = refusal([&] { merge_style_bank_shards(given, to.empty() ? out : to); });
    EXPECT_NE(why.find(names_file), std::string::npos) << why;
    EXPECT_NE(why.find(says), std::string::npos) << why;
    EXPECT_EQ(StyleBank::open_read_only(out).content_stamp(), before) << why;
  };
  testing::TempDir other_dir;
  // A missing shard, a shard twice, a shard of another N, of another build, incomplete.
  expect_refused({shards[0], shards[2]}, shards[0], "shard(s) 1");
  const std::string copy = (other_dir / "copy.bank").string();
  fs::copy_file(shards[1], copy);
  expect_refused({shards[0], shards[1], copy, shards[2]}, copy, "each shard is merged once");
  expect_refused({shards[0], shards[1], shards[2], write_shard(other_dir, 0, 2)}, "shard-0-of-2", "shard count is 2, theirs 3");
  testing::TempDir third;
  expect_refused({shards[0], write_shard(third, 1, 3, "s2"), shards[2]}, "shard-1-of-3", "another style build");
  testing::TempDir fourth;
  expect_refused({shards[0], write_shard(fourth, 1, 3, "s1", false), shards[2]}, "shard-1-of-3", "incomplete shard");
  // A whole bank among the shards, `out` among the shards, `out` not a bank.
  expect_refused({shards[0], write_whole(other_dir), shards[2]}, "whole.bank", "not a shard");
  expect_refused(shards, shards[1], "one of the shards", shards[1]);
  const std::string not_a_bank = (dir / "notes.txt").string();
  std::ofstream(not_a_bank) << "not a bank\n";
  const std::string why = refusal([&] { merge_style_bank_shards(shards, not_a_bank); });
  EXPECT_NE(why.find(not_a_bank), std::string::npos) << why;
  std::ifstream in(not_a_bank);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "not a bank");

  // A bank holding a speaker the shards do not (a `style add` enrolment) is not replaced; a rerun
  // of the merge over its own output is.
  const std::string enrolled = (other_dir / "enrolled.bank").string();
  fs::copy_file(out, enrolled);
  {
    StyleBank bank = StyleBank::open(enrolled);
    StyleBankSpeakerRecord dee;
    dee.speaker = "dee";
    dee.condition = "unseen";
    dee.origin = "/data/dee";
    dee.source_segments = 1;
    dee.vectors.push_back({"dee_iv0", "test", 0, {1, 2, 3, 4}});
    bank.put_speakers(kModel, {dee});
  }
  const auto enrolled_before = StyleBank::open_read_only(enrolled).content_stamp();
  const std::string lost = refusal([&] { merge_style_bank_shards(shards, enrolled); });
  EXPECT_NE(lost.find(enrolled + ": is a bank with 1 speaker(s) the shards do not hold"), std::string::npos) << lost;
  EXPECT_NE(lost.find("(dee)"), std::string::npos) << lost;
  EXPECT_EQ(StyleBank::open_read_only(enrolled).content_stamp(), enrolled_before);
  // So is one where a shard speaker's name was enrolled by `style add`, and one of another checkpoint.
  const auto bank_with = [&](const std::string& name, const StyleBankModel& model, const std::string& origin) {
    const std::string path = (other_dir / name).string();
    StyleBank bank = StyleBank::open(path);
    StyleBankSpeakerRecord ana;
    ana.speaker = "ana";
    ana.condition = "seen";
    ana.origin = origin;
    ana.source_segments = 1;
    ana.vectors.push_back({"ana_iv0", "train", 0, {1, 2, 3, 4}});
    bank.put_speakers(model, {ana});
    return path;
  };
  const std::string added_ana = bank_with("added_ana.bank", kModel, "/data/ana");
  EXPECT_NE(refusal([&] { merge_style_bank_shards(shards, added_ana); }).find("(ana)"), std::string::npos);
  const std::string other_model = bank_with("other_model.bank", {"0123456789abcdef0123456789abcdef", "text,speech,pose", 4}, "catalog");
  EXPECT_NE(refusal([&] { merge_style_bank_shards(shards, other_model); }).find("is a bank of another checkpoint"), std::string::npos);
  EXPECT_NO_THROW(merge_style_bank_shards(shards, out));
  expect_same_bank(out, write_whole(third));
}

}  // namespace
}  // namespace zsm
