// End to end: `zsm-pipeline ingest` on a raw speaker folder made from the real gesturing video and
// its OpenPose keypoints, then `zsm-pipeline render` of the ingested poses over that video: the
// skeleton lands on the person, the rest of the picture is the source's.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <thread>

#include "core/pats_interval.h"
#include "media/video_decoder.h"
#include "pose/pats_skeleton.h"
#include "storage/pats_h5.h"
#include "tests/support/raw_speaker_folder.h"
#include "tests/support/spawn_process.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;
using namespace zsm::testing;
using nlohmann::json;

std::vector<cv::Mat> decode_frames(const std::string& path, std::vector<double>* pts = nullptr) {
  VideoDecoder dec(path);
  std::vector<cv::Mat> frames;
  VideoFrame f;
  while (dec.next(f)) {
    frames.push_back(f.bgr.clone());
    if (pts) pts->push_back(f.pts_seconds);
  }
  return frames;
}

// Raw ingest of the signer fixture; returns the interval file (pose/data in the video's pixels).
fs::path ingest_signer(const TempDir& tmp) {
  const fs::path root = tmp / "raw";
  add_signer_video(root, "signer", "clip");
  std::string out;
  // The interval is written but fails the catalog (no audio, fewer than 64 frames): exit 1.
  run_command(binary_path() + " -q ingest " + root.string() + " --db " + (tmp / "c.db").string(), &out, true);
  for (const auto& e : fs::recursive_directory_iterator(tmp / "raw_pats"))
    if (e.path().extension() == ".h5") return e.path();
  ADD_FAILURE() << "raw ingest wrote no interval: " << out;
  return {};
}

bool magenta(const cv::Vec3b& px) { return px[0] > 170 && px[1] < 110 && px[2] > 170; }

TEST(RenderE2E, SkeletonOfTheIngestedKeypointsLandsOnThePersonAndTheRestOfTheFrameIsKept) {
  TempDir tmp;
  const fs::path h5 = ingest_signer(tmp);
  ASSERT_FALSE(h5.empty());
  const fs::path video = tmp / "raw" / "signer" / "clip.mp4";
  const fs::path out = tmp / "render" / "overlay.mp4";
  std::string stdout_text;
  const int status = run_command(binary_path() + " -q render --poses " + h5.string() + " --video " + video.string() +
                                     " --out " + out.string() + " --json",
                                 &stdout_text);
  ASSERT_EQ(status, 0) << stdout_text;
  const json report = json::parse(stdout_text);
  EXPECT_EQ(report["frames"], 9);
  EXPECT_EQ(report["width"], 1280);
  EXPECT_EQ(report["audio_source"], "");
  EXPECT_NE(report["notes"].dump().find("no audio stream"), std::string::npos) << report.dump();
  EXPECT_EQ(report["tracks"][0]["label"], "signer");
  ASSERT_TRUE(fs::exists(out));

  std::vector<double> pts;
  const std::vector<cv::Mat> rendered = decode_frames(out.string(), &pts);
  const std::vector<cv::Mat> source = decode_frames(video.string());
  ASSERT_EQ(rendered.size(), 9u);
  ASSERT_EQ(source.size(), 9u);
  EXPECT_NEAR(pts.front(), 0.0, 1e-6);

  const PatsInterval iv = read_pats_interval(h5.string());
  const Array2D<double>& pose = *iv.pose_data;
  std::size_t bones_checked = 0;
  for (std::size_t i = 0; i < rendered.size(); ++i) {
    const auto k = static_cast<std::size_t>(std::floor(static_cast<double>(i) / 24.0 * 15.0 + 1e-6));
    ASSERT_LT(k, pose.rows);
    const double nx = pose.at(k, 0), ny = pose.at(k, 52);
    // Neck -> right shoulder and neck -> left shoulder bones, at a quarter and half their length.
    for (int j : {1, 4}) {
      for (double w : {0.25, 0.5}) {
        const int x = static_cast<int>(std::lround(nx + w * pose.at(k, static_cast<std::size_t>(j))));
        const int y = static_cast<int>(std::lround(ny + w * pose.at(k, static_cast<std::size_t>(52 + j))));
        const cv::Vec3b out_px = rendered[i].at<cv::Vec3b>(y, x), src_px = source[i].at<cv::Vec3b>(y, x);
        if (j == 1) EXPECT_TRUE(magenta(out_px)) << "frame " << i << " at " << x << "," << y << ": " << out_px;
        else EXPECT_GT(out_px[0], 90) << "frame " << i << ": the left shoulder's darker magenta";
        EXPECT_FALSE(magenta(src_px)) << "the source has no magenta there";
        ++bones_checked;
      }
    }
    // The person's head is inside the picture's upper middle: the nose is drawn there.
    const double nose_x = nx + pose.at(k, 7), nose_y = ny + pose.at(k, 59);
    EXPECT_GT(nose_x, 400);
    EXPECT_LT(nose_x, 880);
    EXPECT_LT(nose_y, ny);

    // Outside the skeleton's box, the legend and the strip: the source picture, re-encoded.
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (std::size_t j = 0; j < 52; ++j) {
      const double x = pose.at(k, j) + (j ? nx : 0), y = pose.at(k, 52 + j) + (j ? ny : 0);
      if (j && pose.at(k, j) == 0 && pose.at(k, 52 + j) == 0) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
    cv::Mat mask(720, 1280, CV_8UC1, cv::Scalar(255));
    mask(cv::Rect(cv::Point(static_cast<int>(x0) - 12, static_cast<int>(y0) - 12),
                  cv::Point(static_cast<int>(x1) + 12, static_cast<int>(y1) + 12)) & cv::Rect(0, 0, 1280, 720))
        .setTo(0);
    mask(cv::Rect(0, 0, 300, 60)).setTo(0);      // legend
    mask(cv::Rect(0, 660, 1280, 60)).setTo(0);   // annotation strip
    cv::Mat diff;
    cv::absdiff(rendered[i], source[i], diff);
    const double kept = cv::mean(diff, mask)[0];
    EXPECT_LT(kept, 2.5) << "frame " << i << ": the picture outside the drawing changed";
    cv::Mat inside;
    cv::bitwise_not(mask, inside);
    EXPECT_GT(cv::mean(diff, inside)[0], kept + 2) << "frame " << i << ": nothing drawn";
  }
  EXPECT_EQ(bones_checked, 9u * 4u);
}

TEST(RenderE2E, CanvasSideBySideWithLabels) {
  TempDir tmp;
  const fs::path h5 = ingest_signer(tmp);
  ASSERT_FALSE(h5.empty());
  const fs::path out = tmp / "sbs.mp4";
  std::string text;
  const int status = run_command(binary_path() + " -q render --poses " + h5.string() + " --poses " + h5.string() +
                                     " --label source --label copy --canvas 640x360 --layout side-by-side --fingers" +
                                     " --out " + out.string() + " --json",
                                 &text);
  ASSERT_EQ(status, 0) << text;
  const json r = json::parse(text);
  EXPECT_EQ(r["ok"], true);
  EXPECT_EQ(r["width"], 1280);
  EXPECT_EQ(r["height"], 360);
  EXPECT_EQ(r["frames"], 6);  // 6 pose frames, canvas at 15 fps
  EXPECT_EQ(r["tracks"][1]["label"], "copy");
  EXPECT_GT(r["tracks"][0]["joints"].size(), 12u);  // fingers asked for and present in the keypoints
  EXPECT_EQ(decode_frames(out.string()).size(), 6u);
}

// Ctrl-C mid-render: the partial OUT.mp4.tmp goes with the process, which ends of the signal.
TEST(RenderE2E, AnInterruptedRenderLeavesNoPartialFile) {
  TempDir tmp;
  // Ten minutes of poses (an arm swinging), far more than the render can finish before the signal.
  PatsInterval iv;
  iv.pose_data = Array2D<double>(9000, kPatsPoseColumns);
  for (std::size_t t = 0; t < iv.pose_data->rows; ++t) {
    iv.pose_data->at(t, pats_x_column(0)) = 320;
    iv.pose_data->at(t, pats_y_column(0)) = 200;
    iv.pose_data->at(t, pats_x_column(pats_joint::kRShoulder)) = -60;
    iv.pose_data->at(t, pats_x_column(pats_joint::kRElbow)) = -70 + 30 * std::sin(0.3 * static_cast<double>(t));
    iv.pose_data->at(t, pats_y_column(pats_joint::kRElbow)) = 80;
  }
  const fs::path poses = tmp / "long.h5", out = tmp / "long.mp4", partial = tmp / "long.mp4.tmp";
  write_pats_interval(poses.string(), iv);
  const pid_t pid = spawn_process({binary_path(), "-q", "render", "--poses", poses.string(), "--canvas", "320x240", "--out", out.string()});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(partial) && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(fs::exists(partial)) << "the render never started writing";
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << (WIFEXITED(status) ? WEXITSTATUS(status) : -1) << " (finished first?)";
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  EXPECT_FALSE(fs::exists(partial));
  EXPECT_FALSE(fs::exists(out));
}

TEST(RenderE2E, UnreadableFilesExitOneNamingTheFileAndLeaveNoMp4) {
  TempDir tmp;
  const fs::path bad = tmp / "bad.h5";
  std::ofstream(bad) << "not hdf5";
  const fs::path out = tmp / "out.mp4";
  const std::string video = fixtures_dir() + "/video/signer-720p-9f.mp4";
  std::string text;
  int status = run_command(binary_path() + " render --poses " + bad.string() + " --video " + video + " --out " +
                               out.string() + " 2>&1",
                           &text);
  EXPECT_EQ(status, 1) << text;
  EXPECT_NE(text.find(bad.string()), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".tmp"));

  const fs::path h5 = ingest_signer(tmp);
  status = run_command(binary_path() + " render --poses " + h5.string() + " --video " + (tmp / "nope.mp4").string() +
                           " --out " + out.string() + " 2>&1",
                       &text);
  EXPECT_EQ(status, 1) << text;
  EXPECT_NE(text.find((tmp / "nope.mp4").string()), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out));

  // A folder of synthesized files is no track: a usage error that says what --poses takes.
  status = run_command(binary_path() + " render --poses " + tmp.str() + " --out " + out.string() + " 2>&1", &text);
  EXPECT_EQ(status, 2) << text;
  EXPECT_NE(text.find("--poses " + tmp.str() + " is a folder: give one .h5 file per track"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out));

  status = run_command(binary_path() + " render --poses " + h5.string() + " --layout diagonal --out " + out.string() +
                           " 2>&1",
                       &text);
  EXPECT_EQ(status, 2) << text;
  // The output is MP4 whatever its name: another extension is a usage error.
  status = run_command(binary_path() + " render --poses " + h5.string() + " --out " + (tmp / "out.avi").string() + " 2>&1", &text);
  EXPECT_EQ(status, 2) << text;
  EXPECT_NE(text.find("name it .mp4"), std::string::npos) << text;
  // Options of a canvas over a video, or of a video on a canvas, are usage errors, not ignored.
  for (const auto& [misplaced, said] : {std::pair{" --video " + video + " --fps 30", std::string("--video excludes --fps")},
                                        std::pair{" --video " + video + " --fit identity", std::string("--video excludes --fit")},
                                        std::pair{std::string(" --pose-start 1.5"), std::string("--pose-start requires --video")},
                                        std::pair{std::string(" --canvas 640x480 --pose-start 1"), std::string("--pose-start requires --video")}}) {
    status = run_command(binary_path() + " render --poses " + h5.string() + misplaced + " --out " + out.string() + " 2>&1", &text);
    EXPECT_EQ(status, 2) << misplaced << ": " << text;
    EXPECT_NE(text.find(said), std::string::npos) << misplaced << ": " << text;
    EXPECT_FALSE(fs::exists(out)) << misplaced;
  }
  // Drawing over a video into that same video is refused, and the video is left as it was.
  const fs::path source = tmp / "source.mp4";
  fs::copy_file(video, source);
  const auto size = fs::file_size(source);
  status = run_command(binary_path() + " render --poses " + h5.string() + " --video " + source.string() + " --out " +
                           (tmp / "." / "source.mp4").string() + " 2>&1",
                       &text);
  EXPECT_EQ(status, 1) << text;
  EXPECT_NE(text.find("is also the video this command reads"), std::string::npos) << text;
  EXPECT_EQ(fs::file_size(source), size);
}

}  // namespace
}  // namespace zsm
