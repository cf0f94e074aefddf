// End to end: `zsm-pipeline ingest` on a raw speaker folder (no cmu_intervals_df.csv) turns it into a
// PATS-layout folder with the raw ingest graph, then catalogues that folder.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "storage/intervals_csv.h"
#include "storage/pats_h5.h"
#include "tests/support/raw_speaker_folder.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;
using namespace zsm::testing;
using nlohmann::json;

// PATS joint -> (OpenPose array, keypoint), as docs/pats-format.md states it.
std::pair<const char*, int> openpose_source(int j) {
  static const int kBody[10] = {1, 2, 3, 4, 5, 6, 7, 0, 15, 16};
  if (j < 10) return {"pose_keypoints_2d", kBody[j]};
  if (j <= 30) return {"hand_left_keypoints_2d", j - 10};
  return {"hand_right_keypoints_2d", j - 31};
}

struct Keypoint {
  double x, y, c;
};

// The fixture's 9 JSON frames, read here with nlohmann-json: [frame][pats joint].
std::vector<std::vector<Keypoint>> signer_json_frames() {
  std::vector<std::vector<Keypoint>> frames;
  for (int i = 0; i < 9; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "/openpose/video_%012d_keypoints.json", i);
    std::ifstream in(fixtures_dir() + name);
    const json doc = json::parse(in);
    const json& person = doc["people"].at(0);
    std::vector<Keypoint> joints;
    for (int j = 0; j < 52; ++j) {
      const auto [key, k] = openpose_source(j);
      const json& a = person[key];
      joints.push_back({a[3 * k].get<double>(), a[3 * k + 1].get<double>(), a[3 * k + 2].get<double>()});
    }
    frames.push_back(joints);
  }
  return frames;
}

int run_ingest(const std::string& args, std::string* out) {
  return run_command(binary_path() + " ingest " + args + " 2>&1", out);
}

TEST(RawIngestE2E, SignerVideoPoseMatchesTheOpenPoseJsonAfterMappingAndResampling) {
  TempDir tmp;
  const fs::path root = tmp / "raw";
  add_signer_video(root, "signer", "clip");
  const fs::path db = tmp / "catalog.db";
  std::string out;
  const int status = run_ingest(root.string() + " --db " + db.string(), &out);

  // Written to the default place beside the root, and listed in its CSV.
  const fs::path pats = tmp / "raw_pats";
  ASSERT_TRUE(fs::exists(pats / "cmu_intervals_df.csv")) << out;
  const IntervalsCsv csv = read_intervals_csv((pats / "cmu_intervals_df.csv").string());
  ASSERT_EQ(csv.rows.size(), 1u) << out;
  EXPECT_EQ(csv.rows[0].speaker, "signer");
  EXPECT_EQ(csv.rows[0].video_fn, "signer/clip.mp4");
  const fs::path h5 = pats / "processed" / "signer" / (csv.rows[0].interval_id + ".h5");
  ASSERT_TRUE(fs::exists(h5)) << out;

  const PatsInterval iv = read_pats_interval(h5.string());
  ASSERT_TRUE(iv.pose_data && iv.pose_normalize && iv.pose_confidence);
  // 9 frames at 24 fps span 8/24 s: output frames at t/15 s for t = 0..5.
  ASSERT_EQ(iv.pose_data->rows, 6u);
  const auto src = signer_json_frames();
  std::size_t compared = 0;
  for (std::size_t t = 0; t < 6; ++t) {
    const double pos = static_cast<double>(t) * 24.0 / 15.0;  // source frame index at t / 15 s
    const auto a = static_cast<std::size_t>(std::floor(pos + 1e-9));
    const std::size_t b = std::min<std::size_t>(a + 1, 8);
    const double w = pos - static_cast<double>(a);
    auto lerp = [&](double va, double vb) { return (1 - w) * va + w * vb; };
    const double neck_x = lerp(src[a][0].x, src[b][0].x), neck_y = lerp(src[a][0].y, src[b][0].y);
    ASSERT_GT(src[a][0].c * src[b][0].c, 0.0);
    EXPECT_NEAR(iv.pose_data->at(t, 0), neck_x, 1e-3) << "frame " << t;
    EXPECT_NEAR(iv.pose_data->at(t, 52), neck_y, 1e-3) << "frame " << t;
    for (std::size_t j = 1; j < 52; ++j) {
      const bool both = src[a][j].c > 0 && src[b][j].c > 0;
      if (!both) {
        EXPECT_EQ(iv.pose_confidence->at(t, j), 0.0) << "frame " << t << " joint " << j;
        continue;
      }
      ++compared;
      EXPECT_NEAR(iv.pose_data->at(t, j), lerp(src[a][j].x, src[b][j].x) - neck_x, 1e-3) << "frame " << t << " joint " << j;
      EXPECT_NEAR(iv.pose_data->at(t, 52 + j), lerp(src[a][j].y, src[b][j].y) - neck_y, 1e-3)
          << "frame " << t << " joint " << j;
      EXPECT_NEAR(iv.pose_confidence->at(t, j), lerp(src[a][j].c, src[b][j].c), 1e-5);
      EXPECT_NEAR(iv.pose_confidence->at(t, 52 + j), lerp(src[a][j].c, src[b][j].c), 1e-5);
    }
    // pose/normalize: every joint but the neck scaled by 167 / |RShoulder - Neck|.
    const double rs = std::hypot(iv.pose_data->at(t, 1), iv.pose_data->at(t, 53));
    EXPECT_NEAR(iv.pose_normalize->at(t, 0), neck_x, 1e-3);
    EXPECT_NEAR(iv.pose_normalize->at(t, 6), iv.pose_data->at(t, 6) * 167.0 / rs, 1e-6);
  }
  EXPECT_GT(compared, 6u * 30u);  // body and most of both hands are detected in the fixture

  // The video has no audio: recorded as absent in the file, and the PATS ingest (which requires
  // audio/log_mel_400 and one 64-frame segment) fails the interval, saying so.
  EXPECT_FALSE(iv.log_mel_400.has_value());
  EXPECT_EQ(iv.attributes.at("audio/log_mel_400:absent"), "the video has no audio stream");
  EXPECT_EQ(status, 1) << out;
  EXPECT_NE(out.find("missing key audio/log_mel_400 (absent: the video has no audio stream, in video signer/clip.mp4)"),
            std::string::npos)
      << out;
}

TEST(RawIngestE2E, JsonReportAndBadVideosAreRecordedAndTheBatchGoesOn) {
  TempDir tmp;
  const fs::path root = tmp / "raw";
  add_signer_video(root, "signer", "clip");
  add_signer_video(root, "signer", "short");
  fs::remove(root / "signer" / "short_openpose" / "short_000000000008_keypoints.json");
  fs::create_symlink(tmp / "unmounted" / "talk.mp4", root / "signer" / "talk.mp4");  // found, not ingested: failed too
  const fs::path pats = tmp / "elsewhere";
  std::string out;
  const int status = run_command(binary_path() + " -q ingest " + root.string() + " --db " +
                                     (tmp / "c.db").string() + " --pats-out " + pats.string() + " --json",
                                 &out);
  EXPECT_EQ(status, 1);
  const json report = json::parse(out);
  ASSERT_TRUE(report.contains("raw_ingest")) << out;
  const json& raw = report["raw_ingest"];
  EXPECT_EQ(raw["videos_ok"], 1);
  EXPECT_EQ(raw["videos_failed"], 2);
  EXPECT_EQ(raw["pats_out"], pats.string());
  ASSERT_EQ(raw["videos"].size(), 3u);
  EXPECT_EQ(raw["videos"][2]["video"], "signer/talk.mp4");
  EXPECT_NE(raw["videos"][2]["reason"].get<std::string>().find("which does not exist: not ingested"), std::string::npos)
      << raw["videos"][2];
  const json& bad = raw["videos"][1];
  EXPECT_EQ(bad["video"], "signer/short.mp4");
  EXPECT_FALSE(bad["ok"].get<bool>());
  EXPECT_NE(bad["reason"].get<std::string>().find("has 8 *_keypoints.json files"), std::string::npos) << bad;
  EXPECT_EQ(raw["videos"][0]["frames"], 6);
  EXPECT_TRUE(fs::exists(pats / "cmu_intervals_df.csv"));

  // The video that became no PATS file is a failure of the ingest like any other: in its failures
  // (beside clip, which has no audio, and the link to nothing) and in the catalog's.
  const auto names_short = [](const json& failures) {
    for (const auto& f : failures)
      if (f["path"].get<std::string>().find("short.mp4") != std::string::npos &&
          f["reason"].get<std::string>().find("has 8 *_keypoints.json files") != std::string::npos)
        return true;
    return false;
  };
  EXPECT_EQ(report["intervals_failed"], 3) << report["failures"];
  EXPECT_TRUE(names_short(report["failures"])) << report["failures"];
  std::string stats;
  ASSERT_EQ(run_command(binary_path() + " -q catalog stats --db " + (tmp / "c.db").string() + " --json", &stats), 0) << stats;
  const json catalogued = json::parse(stats);
  EXPECT_EQ(catalogued["failures"].size(), 3u) << stats;
  EXPECT_TRUE(names_short(catalogued["failures"])) << stats;
}

// Frames in a detection gap longer than --max-gap are written without a pose (all zeros,
// confidence 0), which no segment covers: data lost, so the run says so, with -q too.
TEST(RawIngestE2E, AnUnfilledDetectionGapIsAWarning) {
  TempDir tmp;
  const fs::path root = tmp / "raw";
  add_signer_video(root, "signer", "clip");  // 9 frames at 24 fps
  for (const char* frame : {"clip_000000000003_keypoints.json", "clip_000000000004_keypoints.json", "clip_000000000005_keypoints.json"})
    write_text_file(root / "signer" / "clip_openpose" / frame, "{\"version\":1.3,\"people\":[]}");
  std::string out;
  run_command(binary_path() + " -q ingest " + root.string() + " --db " + (tmp / "c.db").string() + " --pats-out " +
                  (tmp / "pats").string() + " --max-gap 0.05",
              &out, true);
  EXPECT_NE(out.find("warning: signer/clip.mp4: 3 of 9 frames have no detected speaker, in gaps --max-gap does not fill "
                     "(longer than 0.05 s, or at the video's start or end): written without a pose (all zeros, confidence 0), which no segment covers"),
            std::string::npos)
      << out;
  // Within --max-gap they are filled, and nothing is said.
  out.clear();
  run_command(binary_path() + " -q ingest " + root.string() + " --db " + (tmp / "c2.db").string() + " --pats-out " +
                  (tmp / "pats2").string() + " --max-gap 0.5",
              &out, true);
  EXPECT_EQ(out.find("no detected speaker"), std::string::npos) << out;
}

TEST(RawIngestE2E, FolderWithNeitherCsvNorVideosIsAUsageError) {
  TempDir tmp;
  fs::create_directories(tmp / "empty" / "speaker");
  std::string out;
  EXPECT_EQ(run_ingest((tmp / "empty").string() + " --db " + (tmp / "c.db").string(), &out), 2);
  EXPECT_NE(out.find("holds no video"), std::string::npos) << out;
}

}  // namespace
}  // namespace zsm
