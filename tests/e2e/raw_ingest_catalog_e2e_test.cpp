// End to end: a raw speaker video with audio, long enough for a 64-frame segment, goes through
// `zsm-pipeline ingest` (raw ingest graph, then the PATS ingest) into the catalog as OK; a rerun is
// a no-op. The video is made with the ffmpeg CLI and counted with ffprobe, not with our decoder.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "storage/pats_h5.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;
using namespace zsm::testing;
using nlohmann::json;

constexpr double kSeconds = 6.0;

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// One speaker per frame, BODY_25 + both hands in pixels; the neck wanders so frames differ.
json openpose_frame(std::size_t i) {
  const double t = static_cast<double>(i);
  const double nx = 160.0 + 20.0 * std::sin(0.13 * t), ny = 100.0 + 5.0 * std::cos(0.07 * t);
  std::vector<double> body(25 * 3, 0.0);  // legs (8..14, 19..24) not in view: confidence 0
  auto set = [&](int k, double x, double y, double c) {
    body[static_cast<std::size_t>(3 * k)] = x;
    body[static_cast<std::size_t>(3 * k + 1)] = y;
    body[static_cast<std::size_t>(3 * k + 2)] = c;
  };
  set(0, nx, ny - 40, 0.9);                                     // nose
  set(1, nx, ny, 0.9);                                          // neck
  set(2, nx - 35, ny + 2, 0.85);  // right shoulder, elbow, wrist
  set(3, nx - 45, ny + 50, 0.8);
  set(4, nx - 30 + 0.5 * t, ny + 90, 0.7);
  set(5, nx + 35, ny + 2, 0.85);  // left shoulder, elbow, wrist
  set(6, nx + 45, ny + 50, 0.8);
  set(7, nx + 30 - 0.5 * t, ny + 90, 0.7);
  set(15, nx - 8, ny - 48, 0.8);  // eyes, ears
  set(16, nx + 8, ny - 48, 0.8);
  set(17, nx - 15, ny - 45, 0.6);
  set(18, nx + 15, ny - 45, 0.6);
  std::vector<double> left, right;
  for (int k = 0; k < 21; ++k) {
    left.insert(left.end(), {body[21] + 2.0 * k, body[22] + 1.5 * k, 0.6});
    right.insert(right.end(), {body[12] - 2.0 * k, body[13] + 1.5 * k, 0.6});
  }
  json person;
  person["person_id"] = {-1};
  person["pose_keypoints_2d"] = body;
  person["hand_left_keypoints_2d"] = left;
  person["hand_right_keypoints_2d"] = right;
  json doc;
  doc["version"] = 1.3;
  doc["people"] = json::array({person});
  return doc;
}

// run_command appends to *out: each call here starts from an empty string.
int run_logged(const std::string& args, const fs::path& log, std::string* out) {
  out->clear();
  return run_command(binary_path() + " " + args + " 2>" + log.string(), out);
}

TEST(RawIngestCatalogE2E, SpeakerVideoWithAudioReachesTheCatalogAndARerunIsANoOp) {
  TempDir tmp;
  const fs::path dir = tmp / "raw" / "alice";
  fs::create_directories(dir / "talk_openpose");
  const fs::path video = dir / "talk.mp4";
  std::string out;
  ASSERT_EQ(run_command("ffmpeg -nostdin -v error -f lavfi -i testsrc=size=320x240:rate=25 -f lavfi -i "
                        "sine=frequency=220:sample_rate=16000 -t 6 -c:v libx264 -pix_fmt yuv420p -c:a aac -shortest " +
                            video.string(),
                        &out, true),
            0)
      << out;
  out.clear();
  ASSERT_EQ(run_command("ffprobe -v error -select_streams v:0 -count_frames -show_entries stream=nb_read_frames "
                        "-of csv=p=0 " +
                            video.string(),
                        &out),
            0)
      << out;
  const std::size_t frames = std::stoul(out);
  ASSERT_NEAR(static_cast<double>(frames), kSeconds * 25, 2.0);

  std::vector<json> docs;
  for (std::size_t i = 0; i < frames; ++i) {
    docs.push_back(openpose_frame(i));
    char name[64];
    std::snprintf(name, sizeof name, "talk_%012zu_keypoints.json", i);
    std::ofstream(dir / "talk_openpose" / name) << docs.back().dump();
  }
  std::ofstream(dir / "talk.words.csv") << "word,start,end\nhello,0.20,0.55\nthere,0.60,1.10\nthis,1.50,1.80\n"
                                           "is,1.85,2.00\nalice,2.10,2.70\nspeaking,3.00,3.90\n";

  // First run: the video is converted and catalogued as OK.
  const fs::path db = tmp / "cat.db";
  const std::string ingest = "ingest " + (tmp / "raw").string() + " --db " + db.string() + " --json";
  const int status = run_logged(ingest, tmp / "ingest1.log", &out);
  const std::string log1 = read_all(tmp / "ingest1.log");
  ASSERT_EQ(status, 0) << out << log1;
  const json first = json::parse(out);
  EXPECT_EQ(first["intervals_ok"], 1) << out;
  EXPECT_EQ(first["intervals_failed"], 0) << out;
  EXPECT_EQ(first["intervals_unchanged"], 0) << out;
  EXPECT_GE(first["segments"].get<int>(), 1) << out;
  ASSERT_EQ(first["raw_ingest"]["videos_ok"], 1) << out;
  const json& v = first["raw_ingest"]["videos"].at(0);
  EXPECT_EQ(v["video"], "alice/talk.mp4");
  EXPECT_EQ(v["source_frames"], frames);
  const fs::path h5 = v["h5"].get<std::string>();
  EXPECT_EQ(h5.parent_path(), tmp / "raw_pats" / "processed" / "alice");
  ASSERT_TRUE(fs::exists(h5)) << out;

  ASSERT_EQ(run_logged("catalog stats --db " + db.string() + " --json", tmp / "stats.log", &out), 0)
      << out << read_all(tmp / "stats.log");
  const json stats = json::parse(out);
  EXPECT_EQ(stats["speakers"], 1) << out;
  EXPECT_EQ(stats["intervals"], 1) << out;
  ASSERT_EQ(stats["groups"].size(), 1u) << out;
  EXPECT_EQ(stats["groups"][0]["speaker"], "alice") << out;
  EXPECT_EQ(stats["groups"][0]["split"], "train") << out;
  EXPECT_EQ(stats["groups"][0]["intervals"], 1) << out;
  EXPECT_EQ(stats["groups"][0]["segments"], first["segments"]) << out;
  EXPECT_TRUE(stats["failures"].empty()) << out;

  // The written interval: 15 fps over the video, 100 mel frames per second, pose from the JSON.
  const PatsInterval iv = read_pats_interval(h5.string());
  ASSERT_TRUE(iv.pose_data && iv.log_mel_400) << log1;
  const std::size_t T = iv.pose_data->rows;
  EXPECT_NEAR(static_cast<double>(T), std::round(kSeconds * 15), 2.0);
  EXPECT_NEAR(static_cast<double>(iv.log_mel_400->rows), static_cast<double>(T) / 15.0 * 100.0, 10.0);
  const json& body0 = docs[0]["people"][0]["pose_keypoints_2d"];
  EXPECT_NEAR(iv.pose_data->at(0, 0), body0[3].get<double>(), 1e-3);   // neck x: BODY_25 keypoint 1
  EXPECT_NEAR(iv.pose_data->at(0, 52), body0[4].get<double>(), 1e-3);  // neck y
  // Output frame 3 (0.2 s) falls exactly on video frame 5 at 25 fps.
  const json& body5 = docs[5]["people"][0]["pose_keypoints_2d"];
  EXPECT_NEAR(iv.pose_data->at(3, 0), body5[3].get<double>(), 1e-3);
  EXPECT_NEAR(iv.pose_data->at(3, 52), body5[4].get<double>(), 1e-3);

  // Second run: nothing changes, and it still succeeds.
  const std::string h5_bytes = read_all(h5);
  ASSERT_EQ(run_logged(ingest, tmp / "ingest2.log", &out), 0) << out << read_all(tmp / "ingest2.log");
  const json second = json::parse(out);
  EXPECT_EQ(second["intervals_ok"], 1) << out;
  EXPECT_EQ(second["intervals_unchanged"], 1) << out;
  EXPECT_EQ(second["intervals_failed"], 0) << out;
  EXPECT_EQ(second["segments"], first["segments"]) << out;
  EXPECT_EQ(read_all(h5), h5_bytes);
  std::size_t files = 0;  // the interval file only: no temporary left beside it
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(h5.parent_path())) ++files;
  EXPECT_EQ(files, 1u);
  ASSERT_EQ(run_logged("catalog stats --db " + db.string() + " --json", tmp / "stats2.log", &out), 0) << out;
  EXPECT_EQ(json::parse(out)["intervals"], 1) << out;
}

}  // namespace
}  // namespace zsm
