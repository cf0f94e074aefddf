// `study` and `study score` end to end with the real binary: a small synthetic corpus (with its
// audio files), a small model trained here, a bank of its speakers, and a kit of two pairs from the
// corpus' eval_pairs.csv; hand-made answers scored; the page run in Debian's headless Chromium
// (skipped, saying so, where chromium is not installed), its own export scored, and a screenshot of
// a stimulus page checked to show the three videos' frames and the six questions.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <sstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "media/video_decoder.h"
#include "storage/catalog.h"
#include "storage/intervals_csv.h"
#include "study/study_questions.h"
#include "tests/support/headless_chromium.h"
#include "tests/support/small_model_config.h"
#include "tests/support/spawn_process.h"
#include "tests/support/temp_dir.h"

namespace zsm::testing {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct KeyRow {
  std::string id, kind, side;
  std::size_t session = 0, position = 0;
  std::string a_video, b_video, reference_video, condition;
};

std::vector<KeyRow> read_key(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  const auto header = split_csv_line(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  std::vector<KeyRow> rows;
  while (std::getline(in, line)) {
    const auto f = split_csv_line(line);
    rows.push_back({f[col["stimulus"]], f[col["kind"]], f[col["model_side"]], std::stoul(f[col["session"]]), std::stoul(f[col["position"]]),
                    f[col["a_video"]], f[col["b_video"]], f[col["reference_video"]], f[col["condition"]]});
  }
  return rows;
}

// What the study page shows, read from its pixels: the page opened on one stimulus in headless
// Chromium (DevTools over a pipe), the page's own element rectangles, then a PNG of the viewport.
// The three videos must be painted with their files' first frames (decoded here and compared where
// the page put each video, above its controls), in the order Animation A, Reference, Animation B;
// each question's text and its five choices must be dark text on the page where the DOM says they
// are, inside the screenshot. The failures are listed, one line each (none: the page shows it all).
constexpr int kShotWidth = 1280, kShotHeight = 1600;

// Waits (up to 60 s) for the stimulus page and for every video to hold its current frame (or to
// fail), two animation frames more so that they are painted, then lists the rectangles: each
// figure's video and caption, each question's legend text and each choice's text (text ranges, so
// the radio buttons are not counted as text).
const char* kStudyPageLayoutScript = R"JS(new Promise(function (resolve) {
  var t0 = Date.now();
  function box(r) { return { x: r.left, y: r.top, w: r.width, h: r.height }; }
  function textBox(node) { var range = document.createRange(); range.selectNodeContents(node); return box(range.getBoundingClientRect()); }
  function layout() {
    var app = document.getElementById("app");
    resolve({
      page: app ? app.getAttribute("data-page") : "",
      waited_ms: Date.now() - t0,
      videos: Array.prototype.map.call(document.querySelectorAll(".triplet figure"), function (f) {
        var v = f.querySelector("video"), c = f.querySelector("figcaption");
        return { src: v ? v.getAttribute("src") : "", ready: v ? v.readyState : 0, error: v && v.error ? v.error.code : 0,
                 box: v ? box(v.getBoundingClientRect()) : null, caption: c ? c.textContent : "", caption_box: c ? textBox(c) : null };
      }),
      questions: Array.prototype.map.call(document.querySelectorAll("fieldset.question"), function (f) {
        var l = f.querySelector("legend");
        return { factor: f.getAttribute("data-factor"), text: l ? l.textContent : "", box: l ? textBox(l) : null,
                 choices: Array.prototype.map.call(f.querySelectorAll("label.choice"), function (c) { return textBox(c.lastChild); }) };
      })
    });
  }
  (function poll() {
    var videos = document.querySelectorAll(".triplet video");
    var settled = document.readyState === "complete" && videos.length > 0 &&
        Array.prototype.every.call(videos, function (v) { return v.readyState >= 2 || v.error; });
    if (settled || Date.now() - t0 > 60000) requestAnimationFrame(function () { requestAnimationFrame(layout); });
    else setTimeout(poll, 50);
  })();
}))JS";

cv::Rect to_rect(const nlohmann::json& b) {
  if (b.is_null()) return {};
  const int x = static_cast<int>(std::lround(b["x"].get<double>())), y = static_cast<int>(std::lround(b["y"].get<double>()));
  return {x, y, static_cast<int>(std::lround(b["x"].get<double>() + b["w"].get<double>())) - x,
          static_cast<int>(std::lround(b["y"].get<double>() + b["h"].get<double>())) - y};
}

cv::Mat first_frame(const fs::path& video) {
  VideoDecoder decoder(video.string());
  VideoFrame frame;
  if (!decoder.next(frame)) return {};
  return frame.bgr.clone();
}

// Share of the pixels of `region` (BGR) darker than 110 in every channel: text is #222 on white.
double dark_share(const cv::Mat& region) {
  cv::Mat gray;
  cv::cvtColor(region, gray, cv::COLOR_BGR2GRAY);
  return static_cast<double>(cv::countNonZero(gray < 110)) / static_cast<double>(gray.total());
}

// How the painted `shot` region matches `frame` (resized to it), over the top 60% (the controls and
// their shade cover the rest): the mean absolute difference, and the share of the frame's drawing
// (pixels far from its median colour, the canvas) that the shot reproduces within 60 levels.
struct FrameMatch {
  double mean_difference = 255, drawing_kept = 0, drawing_share = 0;
};
FrameMatch match_frame(const cv::Mat& shot, const cv::Mat& frame) {
  cv::Mat scaled;
  cv::resize(frame, scaled, shot.size(), 0, 0, cv::INTER_AREA);
  const cv::Rect top(0, 0, shot.cols, shot.rows * 60 / 100);
  const cv::Mat a = shot(top), b = scaled(top);
  FrameMatch m;
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  const cv::Scalar mean = cv::mean(diff);
  m.mean_difference = (mean[0] + mean[1] + mean[2]) / 3;
  std::vector<cv::Mat> channels;
  cv::split(b, channels);
  cv::Vec3i canvas;
  for (int c = 0; c < 3; ++c) {
    std::vector<uchar> v(channels[c].begin<uchar>(), channels[c].end<uchar>());
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    canvas[c] = v[v.size() / 2];
  }
  std::size_t drawing = 0, kept = 0;
  for (int y = 0; y < b.rows; ++y)
    for (int x = 0; x < b.cols; ++x) {
      const cv::Vec3b f = b.at<cv::Vec3b>(y, x), s = a.at<cv::Vec3b>(y, x);
      int from_canvas = 0, from_shot = 0;
      for (int c = 0; c < 3; ++c) {
        from_canvas = std::max(from_canvas, std::abs(f[c] - canvas[c]));
        from_shot = std::max(from_shot, std::abs(f[c] - s[c]));
      }
      if (from_canvas <= 60) continue;
      ++drawing;
      if (from_shot <= 60) ++kept;
    }
  m.drawing_share = static_cast<double>(drawing) / static_cast<double>(b.total());
  m.drawing_kept = drawing ? static_cast<double>(kept) / static_cast<double>(drawing) : 0;
  return m;
}

struct PageShot {
  nlohmann::json layout;
  cv::Mat png;
  std::vector<std::string> failures;
};

// The checks of one screenshot against the layout and the stimulus' videos.
std::vector<std::string> check_page_shot(const cv::Mat& png, const nlohmann::json& layout, const fs::path& videos_dir, const KeyRow& stimulus) {
  std::vector<std::string> failures;
  const cv::Rect whole(0, 0, png.cols, png.rows);
  auto inside = [&](const cv::Rect& r, const std::string& what) {
    if (r.width < 8 || r.height < 8 || (r & whole) != r) {
      failures.push_back(what + " is not inside the screenshot (" + std::to_string(r.x) + "," + std::to_string(r.y) + " " +
                         std::to_string(r.width) + "x" + std::to_string(r.height) + ")");
      return false;
    }
    return true;
  };
  if (layout.value("page", "") != "stimulus") failures.push_back("the page is not a stimulus page: " + layout.value("page", ""));
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"Animation A", stimulus.a_video}, {"Reference", stimulus.reference_video}, {"Animation B", stimulus.b_video}};
  const auto& videos = layout["videos"];
  if (videos.size() != expected.size()) failures.push_back("the page has " + std::to_string(videos.size()) + " videos, not 3");
  int last_x = -1;
  for (std::size_t i = 0; i < std::min<std::size_t>(videos.size(), expected.size()); ++i) {
    const auto& v = videos[i];
    const std::string name = expected[i].first;
    if (v.value("caption", "") != name) failures.push_back("video " + std::to_string(i + 1) + " is captioned \"" + v.value("caption", "") + "\", not " + name);
    const cv::Rect r = to_rect(v["box"]);
    if (!inside(r, name + "'s video")) continue;
    if (r.x <= last_x) failures.push_back(name + " is not to the right of the video before it");
    last_x = r.x;
    const cv::Mat frame = first_frame(videos_dir / expected[i].second);
    if (frame.empty()) {
      failures.push_back(expected[i].second + " has no frame to compare with");
      continue;
    }
    const FrameMatch m = match_frame(png(r), frame);
    if (m.drawing_share < 0.003) failures.push_back(expected[i].second + "'s first frame holds no drawing to look for");
    if (m.mean_difference > 8 || m.drawing_kept < 0.85) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "%s (%s) is not painted with its first frame: mean difference %.1f, %.0f%% of its drawing shown "
                    "(video readyState %d, error %d)", name.c_str(), expected[i].second.c_str(), m.mean_difference,
                    100 * m.drawing_kept, v.value("ready", 0), v.value("error", 0));
      failures.push_back(buf);
    }
    const cv::Rect c = to_rect(v["caption_box"]);
    if (inside(c, name + "'s caption") && dark_share(png(c)) < 0.03) failures.push_back(name + "'s caption is not drawn");
  }
  const auto& questions = layout["questions"];
  if (questions.size() != kStudyFactors.size()) failures.push_back("the page has " + std::to_string(questions.size()) + " questions, not 6");
  for (std::size_t i = 0; i < questions.size(); ++i) {
    const auto& q = questions[i];
    const std::string name = "question " + q.value("factor", "?");
    if (i < kStudyFactors.size() && q.value("text", "").find(kStudyFactors[i].question) == std::string::npos)
      failures.push_back(name + " does not ask \"" + std::string(kStudyFactors[i].question) + "\"");
    const cv::Rect r = to_rect(q["box"]);
    if (inside(r, name)) {
      const double share = dark_share(png(r));
      if (share < 0.03 || share > 0.6) failures.push_back(name + ": its text is not drawn (" + std::to_string(share) + " of its box dark)");
    }
    if (q["choices"].size() != 5) failures.push_back(name + " has " + std::to_string(q["choices"].size()) + " choices, not 5");
    for (std::size_t k = 0; k < q["choices"].size(); ++k) {
      const cv::Rect c = to_rect(q["choices"][k]);
      if (!inside(c, name + "'s choice " + std::to_string(k + 1))) continue;
      const double share = dark_share(png(c));
      if (share < 0.03 || share > 0.6) failures.push_back(name + "'s choice " + std::to_string(k + 1) + " is not drawn");
    }
  }
  return failures;
}

// Opens page_dir/index.html on `stimulus` and checks the screenshot against the first frames of
// the stimulus' videos in videos_dir (the kit as written: a test breaks a copy of it); a page whose
// videos are slow to paint gets more screenshots for up to 20 s. The last one goes to `png_out`.
PageShot shoot_study_page(const fs::path& page_dir, const fs::path& videos_dir, const KeyRow& stimulus, const fs::path& png_out,
                          const fs::path& profile) {
  PageShot shot;
  HeadlessChromium browser(kShotWidth, kShotHeight, profile.string());
  browser.navigate("file://" + fs::absolute(page_dir / "index.html").string() + "?participant=screenshot&session=" +
                   std::to_string(stimulus.session) + "&show=" + std::to_string(stimulus.position));
  shot.layout = browser.evaluate(kStudyPageLayoutScript, 90);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  for (;;) {
    const auto bytes = browser.screenshot_png();
    shot.png = cv::imdecode(bytes, cv::IMREAD_COLOR);
    if (shot.png.empty()) {
      shot.failures = {"the screenshot is not a PNG"};
      return shot;
    }
    shot.failures = check_page_shot(shot.png, shot.layout, videos_dir, stimulus);
    if (shot.failures.empty() || std::chrono::steady_clock::now() > until) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  cv::imwrite(png_out.string(), shot.png);
  return shot;
}

class StudyE2e : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("zsm_study_e2e");
    write_small_model_config((dir() / "small.json").string());
    std::string out;
    ASSERT_EQ(zsm("-q synth-corpus --out " + corpus() + " --speakers 3 --unseen 1 --minutes-per-speaker 0.4 --seed 6 --threads 2", &out), 0) << out;
    ASSERT_EQ(zsm("-q ingest " + corpus() + " --db " + db(), &out), 0) << out;
    ASSERT_EQ(zsm("-q train --db " + db() + " --config " + (dir() / "small.json").string() + " --out " + model() + " --threads 1", &out), 0)
        << out;
    std::ifstream speakers(fs::path(corpus()) / "manifests" / "speakers.csv");
    std::string line, seen, unseen;
    std::getline(speakers, line);
    while (std::getline(speakers, line)) {
      const auto comma = line.find(',');
      if (line.substr(comma + 1) == "unseen") unseen = line.substr(0, comma);
      else seen += (seen.empty() ? "" : ",") + line.substr(0, comma);
    }
    ASSERT_EQ(zsm("-q style build --db " + db() + " --model " + model() + " --bank " + bank() + " --speakers " + seen, &out), 0) << out;
    ASSERT_EQ(zsm("-q style add --bank " + bank() + " --model " + model() + " --speaker " + unseen + " --from " + corpus(), &out), 0) << out;
    // Two pairs of the corpus' own evaluation pairs: the first seen and the first unseen target.
    std::ifstream eval(fs::path(corpus()) / "manifests" / "eval_pairs.csv");
    std::string header, seen_row, unseen_row;
    std::getline(eval, header);
    while (std::getline(eval, line)) {
      if (line.find(",seen,") != std::string::npos && seen_row.empty()) seen_row = line;
      if (line.find(",unseen,") != std::string::npos && unseen_row.empty()) unseen_row = line;
    }
    ASSERT_FALSE(seen_row.empty() || unseen_row.empty());
    std::ofstream(pairs()) << header << "\n" << seen_row << "\n" << unseen_row << "\n";
    ASSERT_EQ(zsm_stdout("-q " + study("--out " + kit() + " --seed 4 --per-session 2 --json"), &report_), 0) << report_;
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path dir() { return dir_->path(); }
  static std::string corpus() { return (dir() / "corpus").string(); }
  static std::string db() { return (dir() / "catalog.db").string(); }
  static std::string model() { return (dir() / "small.zsm").string(); }
  static std::string bank() { return (dir() / "bank.db").string(); }
  static std::string pairs() { return (dir() / "pairs.csv").string(); }
  static std::string kit() { return (dir() / "kit").string(); }
  static std::string study(const std::string& rest) {
    return "study --db " + db() + " --bank " + bank() + " --model " + model() + " --pairs " + pairs() + " --threads 1 --canvas 320x240 " + rest;
  }
  static int zsm(const std::string& args, std::string* out) { return run_command(binary_path() + " " + args, out, true); }
  static int zsm_stdout(const std::string& args, std::string* out) { return run_command(binary_path() + " " + args, out, false); }
  static TempDir* dir_;
  static std::string report_;
};
TempDir* StudyE2e::dir_ = nullptr;
std::string StudyE2e::report_;

TEST_F(StudyE2e, KitHoldsTheVideosTheKeyAndThePage) {
  const fs::path k(kit());
  const auto key = read_key(k / "key.csv");
  std::size_t transfers = 0, checks = 0;
  std::string sides;
  for (const auto& r : key) {
    if (r.kind == "transfer") {
      ++transfers;
      sides += r.side;
      EXPECT_TRUE(r.side == "A" || r.side == "B") << r.id;
      for (const char* part : {"A", "B", "reference", "triplet"}) {
        const fs::path video = k / "kit" / "videos" / (r.id + "_" + part + ".mp4");
        ASSERT_TRUE(fs::exists(video)) << video;
        EXPECT_GT(fs::file_size(video), 1000u) << video;
      }
    } else {
      ++checks;
      EXPECT_EQ(r.kind, "attention");
      EXPECT_EQ(r.side, "-");
    }
  }
  EXPECT_EQ(transfers, 2u);
  EXPECT_EQ(checks, 2u);  // one session of two: a check at its start and one in its middle
  EXPECT_EQ(key.front().kind, "attention");
  // The two transfers' models: one on each side (balanced).
  EXPECT_TRUE(sides == "AB" || sides == "BA") << sides;
  for (const char* f : {"index.html", "study.js", "study.css", "stimuli.js"}) EXPECT_TRUE(fs::exists(k / "kit" / f)) << f;
  const std::string stimuli = slurp(k / "kit" / "stimuli.js");
  EXPECT_EQ(stimuli.find("model"), std::string::npos);
  EXPECT_NE(stimuli.find("<svg"), std::string::npos);  // the training picture
  for (const auto& e : fs::directory_iterator(k / "poses")) EXPECT_EQ(e.path().extension(), ".h5");
  const auto j = nlohmann::json::parse(report_);
  EXPECT_EQ(j["pairs"], 2);
  EXPECT_EQ(j["videos"], 8);
  EXPECT_TRUE(j["problems"].empty()) << report_;
  // The same seed makes the same key, and a rerun of it over its own kit (after a kill, say) is no
  // other design: it completes.
  std::string out;
  fs::copy(k, dir() / "kit_again", fs::copy_options::recursive);
  ASSERT_EQ(zsm(study("--out " + (dir() / "kit_again").string() + " --seed 4 --per-session 2"), &out), 0) << out;
  EXPECT_EQ(slurp(k / "key.csv"), slurp(dir() / "kit_again" / "key.csv"));
  // Another seed is another design: refused before anything is written (answers may exist).
  EXPECT_EQ(zsm(study("--out " + (dir() / "kit_again").string() + " --seed 5 --per-session 2"), &out), 1) << out;
  EXPECT_NE(out.find("holds a study of another design (other pairs, seed or sessions)"), std::string::npos) << out;
  EXPECT_EQ(slurp(k / "key.csv"), slurp(dir() / "kit_again" / "key.csv"));
  EXPECT_FALSE(fs::exists(dir() / "kit_again" / "kit-files.txt"));
}

// Ctrl-C while the kit's videos are rendered: the video being written goes with the process (no
// videos/X.mp4.tmp is left), which ends of the signal; a rerun then completes the kit.
TEST_F(StudyE2e, AnInterruptedKitLeavesNoPartialVideoAndARerunCompletesIt) {
  const fs::path k = dir() / "kit_interrupted", videos = k / "kit" / "videos";
  auto partial_videos = [&] {
    std::vector<std::string> found;
    std::error_code ec;
    for (fs::directory_iterator it(videos, ec), end; !ec && it != end; it.increment(ec))
      if (it->path().extension() == ".tmp") found.push_back(it->path().filename().string());
    return found;
  };
  const pid_t pid = spawn_process({binary_path(), "-q", "study", "--db", db(), "--bank", bank(), "--model", model(), "--pairs", pairs(),
                                   "--threads", "1", "--canvas", "320x240", "--out", k.string(), "--seed", "4", "--per-session", "2"});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (partial_videos().empty() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_FALSE(partial_videos().empty()) << "the study never started writing a video";
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << (WIFEXITED(status) ? WEXITSTATUS(status) : -1) << " (finished first?)";
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  EXPECT_TRUE(partial_videos().empty()) << partial_videos().front();
  EXPECT_FALSE(fs::exists(k / "key.csv"));  // no key passes the partial kit off as finished
  std::string out;
  ASSERT_EQ(zsm(study("--out " + k.string() + " --seed 4 --per-session 2"), &out), 0) << out;
  EXPECT_EQ(slurp(k / "key.csv"), slurp(fs::path(kit()) / "key.csv"));
  EXPECT_FALSE(fs::exists(k / "kit-files.txt"));
  EXPECT_FALSE(fs::exists(k / "poses" / ".pending"));
}

TEST_F(StudyE2e, ScoresHandMadeAnswersFromTheKitsKey) {
  const auto key = read_key(fs::path(kit()) / "key.csv");
  // P1 and P2 always pick the model's side, "very similar" (oriented 5); P3 the source's (1); P4
  // fails the attention check.
  const fs::path responses = dir() / "hand.csv";
  std::ofstream out_file(responses);
  out_file << "participant,session,stimulus,overall_resemblance,arms_gesturing,body_orientation,gesture_amplitude,gesture_frequency,gesture_velocity\n";
  for (const std::string p : {"P1", "P2", "P3", "P4"})
    for (const auto& r : key) {
      int answer = 3;
      if (r.kind == "transfer") answer = (r.side == "B") == (p != "P3") ? 5 : 1;
      else if (p == "P4") answer = 1;
      out_file << p << "," << r.session << "," << r.id;
      for (int f = 0; f < 6; ++f) out_file << "," << answer;
      out_file << "\n";
    }
  out_file.close();
  std::string out;
  ASSERT_EQ(zsm_stdout("-q study score --key " + kit() + "/key.csv --responses " + responses.string() + " --json", &out), 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["ok"], true);
  EXPECT_EQ(j["participants"]["total"], 4);
  EXPECT_EQ(j["participants"]["included"], 3);
  EXPECT_EQ(j["participants"]["excluded_attention"], 1);
  ASSERT_EQ(j["factors"].size(), 6u);
  for (const auto& f : j["factors"]) {
    EXPECT_NEAR(f["mean"].get<double>(), (5.0 + 5.0 + 1.0) / 3, 1e-9) << f.dump();
    EXPECT_EQ(f["n"], 3);
    EXPECT_LT(f["ci_low"].get<double>(), f["mean"].get<double>());
  }
  EXPECT_EQ(j["paired_t_tests"].size(), 15u);
  // The kit's two pairs are one seen and one unseen target: each condition has its own figures,
  // here the same as overall since every participant answers every stimulus alike.
  ASSERT_EQ(j["conditions"].size(), 2u);
  EXPECT_EQ(j["conditions"][0]["condition"], "seen");
  EXPECT_EQ(j["conditions"][1]["condition"], "unseen");
  for (const auto& c : j["conditions"]) {
    EXPECT_EQ(c["stimuli"], 1);
    EXPECT_EQ(c["participants"], 3);
    for (const auto& f : c["factors"]) EXPECT_NEAR(f["mean"].get<double>(), (5.0 + 5.0 + 1.0) / 3, 1e-9) << c.dump();
  }
  // Text output names the exclusion; no participant at all is a failure.
  ASSERT_EQ(zsm("-q study score --key " + kit() + "/key.csv --responses " + responses.string(), &out), 0) << out;
  EXPECT_NE(out.find("P4: failed the attention check"), std::string::npos) << out;
  EXPECT_NE(out.find("condition unseen: 1 stimulus, rated by 3"), std::string::npos) << out;
  // A row with an answer outside 1-5 is left out and named: the rest is scored, exit 1.
  const fs::path with_bad = dir() / "with_bad.csv";
  std::ofstream(with_bad) << slurp(responses) << "P5,1," << key.front().id << ",7,3,3,3,3,3\n";
  EXPECT_EQ(zsm("-q study score --key " + kit() + "/key.csv --responses " + with_bad.string(), &out), 1) << out;
  EXPECT_NE(out.find("overall_resemblance \"7\" is not an answer from 1 to 5"), std::string::npos) << out;
  EXPECT_NE(out.find("condition unseen: 1 stimulus, rated by 3"), std::string::npos) << out;
  // A second file that lacks a column is that file's problem: the first is scored, exit 1.
  const fs::path cut = dir() / "no_velocity.csv";
  std::ofstream(cut) << "participant,session,stimulus,overall_resemblance\nP9,1," << key.front().id << ",3\n";
  EXPECT_EQ(zsm("-q study score --key " + kit() + "/key.csv --responses " + responses.string() + " " + cut.string(), &out), 1) << out;
  EXPECT_NE(out.find(cut.string() + ": no column arms_gesturing"), std::string::npos) << out;
  EXPECT_NE(out.find("condition unseen: 1 stimulus, rated by 3"), std::string::npos) << out;
  const fs::path empty = dir() / "empty.csv";
  std::ofstream(empty) << "participant,session,stimulus,overall_resemblance,arms_gesturing,body_orientation,gesture_amplitude,gesture_frequency,gesture_velocity\n";
  EXPECT_EQ(zsm("-q study score --key " + kit() + "/key.csv --responses " + empty.string(), &out), 1) << out;
  // A kit's option given to score is a usage error, not ignored; -q after the command is fine.
  EXPECT_EQ(zsm("study score --key " + kit() + "/key.csv --responses " + responses.string() + " --seed 3", &out), 2) << out;
  EXPECT_NE(out.find("--seed: is an option of `study`"), std::string::npos) << out;
  EXPECT_EQ(zsm("study score --key " + kit() + "/key.csv --responses " + responses.string() + " -q", &out), 0) << out;
}

TEST_F(StudyE2e, HeadlessChromiumAnswersExportsAndTheExportIsScored) {
  std::string where;
  if (run_command("command -v chromium", &where) != 0)
    GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it): the study page is not tested in a browser here";
  const std::string page = "file://" + (fs::absolute(kit()) / "kit" / "index.html").string();
  const std::string browser = "timeout 120 chromium --headless --disable-gpu --no-sandbox --virtual-time-budget=5000 --dump-dom ";
  std::string dom;
  ASSERT_EQ(run_command(browser + "'" + page + "?autofill=1&participant=browser&session=1' 2>/dev/null", &dom), 0) << dom;
  const auto open = dom.find("<pre id=\"export\">"), close = dom.find("</pre>", open);
  ASSERT_NE(open, std::string::npos) << dom;
  const std::string csv = dom.substr(open + 17, close - open - 17);
  const fs::path exported = dir() / "browser.csv";
  std::ofstream(exported) << csv;
  // What the page's autofill answers: 3 where A and B are the same video, else ((k + q) % 5) + 1
  // for the session's k-th stimulus (0-based) and question q; oriented by the key.
  const auto key = read_key(fs::path(kit()) / "key.csv");
  std::vector<double> expected(6, 0.0);
  std::size_t transfers = 0;
  for (const auto& r : key) {
    if (r.session != 1 || r.kind != "transfer") continue;
    ++transfers;
    for (std::size_t q = 0; q < 6; ++q) {
      const int answer = static_cast<int>((r.position - 1 + q) % 5) + 1;
      expected[q] += r.side == "B" ? answer : 6 - answer;
    }
  }
  std::string out;
  ASSERT_EQ(zsm_stdout("-q study score --key " + kit() + "/key.csv --responses " + exported.string() + " --json", &out), 0) << out << csv;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["participants"]["included"], 1);
  for (std::size_t q = 0; q < 6; ++q) EXPECT_NEAR(j["factors"][q]["mean"].get<double>(), expected[q] / static_cast<double>(transfers), 1e-9) << q;
  // A stimulus page shows the three videos and the six questions.
  ASSERT_EQ(run_command(browser + "'" + page + "?participant=browser&session=1&show=2' 2>/dev/null", &dom), 0);
  std::size_t videos = 0, questions = 0;
  for (std::size_t at = 0; (at = dom.find("<video", at)) != std::string::npos; ++at) ++videos;
  for (std::size_t at = 0; (at = dom.find("class=\"question\"", at)) != std::string::npos; ++at) ++questions;
  EXPECT_EQ(videos, 3u);
  EXPECT_EQ(questions, 6u);
  EXPECT_NE(dom.find("Animation A"), std::string::npos);
  EXPECT_NE(dom.find("Reference"), std::string::npos);
}

// The first transfer stimulus of session 1 (A and B differ, so a swapped pair shows).
KeyRow first_transfer(const std::vector<KeyRow>& key) {
  for (const auto& r : key)
    if (r.session == 1 && r.kind == "transfer") return r;
  ADD_FAILURE() << "no transfer stimulus in session 1";
  return {};
}

std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  return text;
}

TEST_F(StudyE2e, ScreenshotOfAStimulusPageShowsTheThreeVideosAndTheSixQuestions) {
  if (!chromium_available()) GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it): no screenshot of the study page";
  const fs::path k(kit());
  const KeyRow stimulus = first_transfer(read_key(k / "key.csv"));
  const PageShot shot = shoot_study_page(k / "kit", k / "kit", stimulus, dir() / "stimulus.png", dir() / "profile_shot");
  EXPECT_TRUE(shot.failures.empty()) << joined(shot.failures) << "screenshot: " << (dir() / "stimulus.png") << "\nlayout: " << shot.layout.dump();
  ASSERT_EQ(shot.layout["videos"].size(), 3u);
  for (const auto& v : shot.layout["videos"]) EXPECT_GE(v["ready"].get<int>(), 2) << v.dump();
}

// The check itself: a kit whose Animation A is not a video, whose Animation B is missing and whose
// questions are drawn white on white fails on exactly those; one whose A and B are swapped fails on
// both (each video is compared with its own file's first frame).
TEST_F(StudyE2e, ScreenshotCheckFailsOnUnpaintedVideosAndUndrawnQuestions) {
  if (!chromium_available()) GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it): no screenshot of the study page";
  const fs::path k(kit());
  const KeyRow stimulus = first_transfer(read_key(k / "key.csv"));
  const fs::path broken = dir() / "broken_kit";
  fs::copy(k / "kit", broken, fs::copy_options::recursive);
  std::ofstream(broken / stimulus.a_video, std::ios::binary | std::ios::trunc) << std::string(50000, 'x');
  fs::remove(broken / stimulus.b_video);
  std::ofstream(broken / "study.css", std::ios::app) << "fieldset.question legend, label.choice { color: #fff; }\n";
  const PageShot shot = shoot_study_page(broken, k / "kit", stimulus, dir() / "broken.png", dir() / "profile_broken");
  const std::string text = joined(shot.failures);
  EXPECT_NE(text.find("Animation A (" + stimulus.a_video + ") is not painted"), std::string::npos) << text;
  EXPECT_NE(text.find("Animation B (" + stimulus.b_video + ") is not painted"), std::string::npos) << text;
  EXPECT_EQ(text.find("Reference ("), std::string::npos) << text;
  for (const auto& f : kStudyFactors) {
    EXPECT_NE(text.find("question " + std::string(f.key) + ": its text is not drawn"), std::string::npos) << text;
    EXPECT_NE(text.find("question " + std::string(f.key) + "'s choice 5 is not drawn"), std::string::npos) << text;
  }
  const fs::path swapped = dir() / "swapped_kit";
  fs::copy(k / "kit", swapped, fs::copy_options::recursive);
  fs::copy_file(k / "kit" / stimulus.a_video, swapped / stimulus.b_video, fs::copy_options::overwrite_existing);
  fs::copy_file(k / "kit" / stimulus.b_video, swapped / stimulus.a_video, fs::copy_options::overwrite_existing);
  const PageShot swapped_shot = shoot_study_page(swapped, k / "kit", stimulus, dir() / "swapped.png", dir() / "profile_swapped");
  const std::string swapped_text = joined(swapped_shot.failures);
  EXPECT_NE(swapped_text.find("Animation A (" + stimulus.a_video + ") is not painted"), std::string::npos) << swapped_text;
  EXPECT_NE(swapped_text.find("Animation B (" + stimulus.b_video + ") is not painted"), std::string::npos) << swapped_text;
  EXPECT_EQ(swapped_text.find("question"), std::string::npos) << swapped_text;
}

TEST_F(StudyE2e, BadPairsAreReportedAndNoPairAtAllIsAFailure) {
  const fs::path bad = dir() / "bad_pairs.csv";
  // The third pair's target is its source's own speaker: no transfer to judge (as evaluate says).
  std::ifstream first_pairs(pairs());
  std::string first_line;
  std::getline(first_pairs, first_line);
  std::getline(first_pairs, first_line);
  const auto first = split_csv_line(first_line);  // source_interval,source_speaker,target_speaker,...
  std::ofstream(bad) << "source,target_speaker\n999999,nobody\n888888,nobody\n" << first[0] << "," << first[1] << "\n";
  std::string out;
  EXPECT_EQ(zsm("study --db " + db() + " --bank " + bank() + " --model " + model() + " --pairs " + bad.string() + " --out " +
                    (dir() / "bad_kit").string() + " --threads 1 --json",
                &out),
            1)
      << out;
  // Every reason, not only the first: in the error line itself.
  const auto error_line = out.substr(out.find("no pair of the study could be made"));
  EXPECT_NE(error_line.find("999999"), std::string::npos) << out;
  EXPECT_NE(error_line.find("888888"), std::string::npos) << out;
  EXPECT_NE(error_line.find("the source's own speaker is the target: no style transfer to judge"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir() / "bad_kit"));  // nothing written
  EXPECT_EQ(zsm("study --db " + db() + " --out x", &out), 2) << out;  // usage: --bank, --model, --pairs missing
  EXPECT_NE(out.find("--bank is required"), std::string::npos) << out;

  // No condition column: each pair takes its target's from the bank, so the key (and the scores)
  // can be split by condition; the same pair twice is one stimulus and a problem (exit 1).
  std::ifstream in(pairs());
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  const auto seen = split_csv_line(line);  // source_interval,source_speaker,target_speaker,condition,...
  const fs::path plain = dir() / "plain_pairs.csv";
  std::ofstream(plain) << "source,target_speaker\n" << seen[0] << "," << seen[2] << "\n" << seen[0] << "," << seen[2] << "\n";
  // A condition that contradicts the bank (seen means trained on) leaves the pair out, as in evaluate.
  // A source the model trained on is kept (a pilot may want it) with a warning saying so.
  std::string train_source;
  for (const auto& iv : Catalog::open_read_only(db()).intervals())
    if (iv.split == "train" && iv.speaker == seen[1]) train_source = iv.interval_id;
  ASSERT_FALSE(train_source.empty());
  const fs::path contradicting = dir() / "contradicting_pairs.csv";
  std::ofstream(contradicting) << "source,target_speaker,condition\n"
                               << seen[0] << "," << seen[2] << ",unseen\n"
                               << train_source << "," << seen[2] << ",seen\n";
  EXPECT_EQ(zsm("-q study --db " + db() + " --bank " + bank() + " --model " + model() + " --pairs " + contradicting.string() + " --out " +
                    (dir() / "contradicting_kit").string() + " --canvas 160x120",
                &out),
            1)
      << out;
  EXPECT_NE(out.find("line 2: condition unseen, but the bank's " + seen[2] + " is seen (the model trained on it): left out"), std::string::npos)
      << out;
  EXPECT_NE(out.find("the source is in the train split of " + seen[1] + ", whose gestures the model trained on"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir() / "contradicting_kit" / "key.csv"));

  // A key.csv in --out that is no study's key is refused before anything is written, and kept.
  const fs::path foreign = dir() / "foreign_out";
  fs::create_directories(foreign);
  std::ofstream(foreign / "key.csv") << "my,notes\n1,2\n";
  EXPECT_EQ(zsm("-q study --db " + db() + " --bank " + bank() + " --model " + model() + " --pairs " + pairs() + " --out " + foreign.string(),
                &out),
            1)
      << out;
  EXPECT_NE(out.find((foreign / "key.csv").string() + ": is not a study's key"), std::string::npos) << out;
  EXPECT_EQ(slurp(foreign / "key.csv"), "my,notes\n1,2\n");
  EXPECT_FALSE(fs::exists(foreign / "kit"));

  // A run of the kit's two pairs and one more looks like a rerun of that kit until its synthesis
  // is done, then is refused as another design: the kit's transfers are as they were, no new one
  // is in poses/, and nothing is left aside.
  const fs::path grown_kit = dir() / "grown_kit";
  fs::copy(kit(), grown_kit, fs::copy_options::recursive);
  const fs::path grown_pairs = dir() / "grown_pairs.csv";
  // A third pair: another interval of the seen pair's source speaker in its target's style.
  std::ofstream(grown_pairs) << slurp(pairs()) << train_source << "," << seen[1] << "," << seen[2] << ",seen,\n";
  const auto files_of = [](const fs::path& d) {  // every file under d with a hash of its bytes
    std::map<std::string, std::size_t> files;
    for (const auto& e : fs::recursive_directory_iterator(d))
      if (e.is_regular_file()) files[e.path().string()] = std::hash<std::string>{}(slurp(e.path()));
    return files;
  };
  const auto grown_before = files_of(grown_kit);
  EXPECT_EQ(zsm("-q study --db " + db() + " --bank " + bank() + " --model " + model() + " --pairs " + grown_pairs.string() + " --out " +
                    grown_kit.string() + " --threads 1 --canvas 320x240 --seed 4 --per-session 2",
                &out),
            1)
      << out;
  EXPECT_NE(out.find("holds a study of another design (other pairs than this run made"), std::string::npos) << out;
  EXPECT_EQ(files_of(grown_kit), grown_before);

  // Written over the two-pair kit as a run killed while rendering its own design could leave it
  // (kit-files.txt lists a video of that run, its page is gone): what the earlier key and the list
  // name and this one-pair kit does not use goes; files neither names stay, and so do files out
  // of the kit that a key row or a list line points at.
  const fs::path kit_dir = dir() / "plain_kit";
  fs::copy(kit(), kit_dir, fs::copy_options::recursive);
  fs::remove(kit_dir / "kit" / "index.html");
  std::ofstream(kit_dir / "key.csv", std::ios::app)
      << "check9-9,9,1,attention,-,x,y,z,w,,../../victim.mp4,../../victim.mp4,../../victim.mp4,../../victim.mp4\n";
  std::ofstream(dir() / "victim.mp4") << "the user's\n";
  std::ofstream(kit_dir / "kit" / "videos" / "p09_A.mp4") << "a killed run's\n";
  std::ofstream(kit_dir / "kit-files.txt") << "kit/videos/p09_A.mp4\n../victim.mp4\n";
  std::ofstream(kit_dir / "kit" / "videos" / "README.txt") << "the researchers' own file\n";
  std::ofstream(kit_dir / "kit" / "videos" / "mine.mp4") << "not the kit's\n";
  std::ofstream(kit_dir / "poses" / "mine.h5") << "not the kit's\n";
  // Answers may have been collected with the two-pair key: a kit of another design is refused,
  // and nothing is touched, unless --replace-key says so.
  const std::string key_before = slurp(kit_dir / "key.csv");
  EXPECT_EQ(zsm("-q study --db " + db() + " --bank " + bank() + " --model " + model() + " --pairs " + plain.string() + " --out " +
                    kit_dir.string() + " --threads 1 --canvas 160x120",
                &out),
            1)
      << out;
  EXPECT_NE(out.find((kit_dir / "key.csv").string() + ": holds a study of another design"), std::string::npos) << out;
  EXPECT_EQ(slurp(kit_dir / "key.csv"), key_before);
  EXPECT_EQ(slurp(kit_dir / "kit" / "videos" / "p09_A.mp4"), "a killed run's\n");
  EXPECT_TRUE(fs::exists(kit_dir / "kit-files.txt"));
  EXPECT_EQ(zsm("-q study --db " + db() + " --bank " + bank() + " --model " + model() + " --pairs " + plain.string() + " --out " +
                    kit_dir.string() + " --threads 1 --canvas 160x120 --replace-key",
                &out),
            1)
      << out;
  EXPECT_NE(out.find("repeats the pair of line 2"), std::string::npos) << out;
  const auto key = read_key(kit_dir / "key.csv");
  std::size_t transfers = 0;
  for (const auto& r : key)
    if (r.kind == "transfer") {
      ++transfers;
      EXPECT_EQ(r.condition, seen[3]) << r.id;
    }
  EXPECT_EQ(transfers, 1u);
  EXPECT_NE(out.find("removed 5 video(s) and 1 transfer(s) that an earlier run in " + kit_dir.string() + " wrote and this kit does not use"),
            std::string::npos)
      << out;
  EXPECT_TRUE(fs::exists(dir() / "victim.mp4"));
  EXPECT_FALSE(fs::exists(kit_dir / "kit-files.txt"));
  EXPECT_TRUE(fs::exists(kit_dir / "kit" / "index.html"));
  std::set<std::string> named;
  for (const auto& r : key)
    if (r.kind == "transfer")
      for (const char* part : {"A", "B", "reference", "triplet"}) named.insert(r.id + "_" + part + ".mp4");
  std::set<std::string> videos;
  for (const auto& e : fs::directory_iterator(kit_dir / "kit" / "videos")) videos.insert(e.path().filename().string());
  named.insert("README.txt");
  named.insert("mine.mp4");
  EXPECT_EQ(videos, named);
  std::set<std::string> poses;
  for (const auto& e : fs::directory_iterator(kit_dir / "poses")) poses.insert(e.path().filename().string());
  EXPECT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses.count("mine.h5"), 1u);
}

}  // namespace
}  // namespace zsm::testing
