// The render graph on videos made here with known content: a grey picture, a tone, a pose whose
// joints sit at known pixels. The output is decoded and checked: drawn pixels at the joints, the
// rest of the picture, frame count and times, audio and video durations.
#include "pipeline/render_graph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include "core/error.h"
#include "media/audio_decoder.h"
#include "media/video_decoder.h"
#include "media/video_encoder.h"
#include "media/video_frame_times.h"
#include "pose/pats_skeleton.h"
#include "storage/pats_h5.h"
#include "core/pats_interval.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;
using zsm::testing::TempDir;

const cv::Scalar kGrey(128, 128, 128);

// `frames` grey frames at `fps`, with a `audio_seconds` 440 Hz tone at 48 kHz (0: no audio track).
void write_cfr_video(const std::string& path, int w, int h, int fps, int frames, double audio_seconds) {
  Mp4Settings s;
  s.width = w;
  s.height = h;
  s.fps = fps;
  s.crf = 18;
  s.audio_sample_rate = audio_seconds > 0 ? 48000 : 0;
  Mp4Writer writer(path, s);
  if (audio_seconds > 0) {
    std::vector<float> tone(static_cast<std::size_t>(audio_seconds * 48000));
    for (std::size_t i = 0; i < tone.size(); ++i)
      tone[i] = 0.3f * static_cast<float>(std::sin(2 * M_PI * 440.0 * static_cast<double>(i) / 48000.0));
    writer.add_audio(tone.data(), tone.size());
  }
  const cv::Mat grey(h, w, CV_8UC3, kGrey);
  for (int i = 0; i < frames; ++i) writer.add_frame(grey);
  writer.finish();
}

// A grey video whose frames last `durations` (seconds, in turn) one after the other; the frames'
// times, and in `end` when the last one ends.
std::vector<double> write_timed_video(const std::string& path, int w, int h, const std::vector<double>& durations,
                                      double* end = nullptr) {
  Mp4Settings s;
  s.width = w;
  s.height = h;
  s.fps = 30;
  s.time_base = 90000;
  Mp4Writer writer(path, s);
  const Yuv420Image grey = make_yuv420_image(w, h, kGrey);
  std::vector<double> times;
  double t = 0;
  for (const double d : durations) {
    times.push_back(t);
    writer.add_frame(grey, t, d);
    t += d;
  }
  writer.finish();
  if (end) *end = t;
  return times;
}

// The frames of a variable-frame-rate video: durations cycle 1/30, 1/20, 1/60 s.
std::vector<double> write_vfr_video(const std::string& path, int w, int h, double seconds, double* end = nullptr) {
  const double cycle[3] = {1.0 / 30, 1.0 / 20, 1.0 / 60};
  std::vector<double> durations;
  for (double t = 0; t < seconds; t += durations.back()) durations.push_back(cycle[durations.size() % 3]);
  return write_timed_video(path, w, h, durations, end);
}

// `frames` pose frames (15 fps): the neck at (100, 80), the right shoulder 80 px right of it, the
// right elbow 100 px below the shoulder; pose/data convention (joint 0 absolute, others relative).
std::string write_arm_pose(const fs::path& path, std::size_t frames) {
  PatsInterval iv;
  iv.pose_data = Array2D<double>(frames, kPatsPoseColumns, 0.0);
  for (std::size_t t = 0; t < frames; ++t) {
    iv.pose_data->at(t, pats_x_column(0)) = 100;
    iv.pose_data->at(t, pats_y_column(0)) = 80;
    iv.pose_data->at(t, pats_x_column(pats_joint::kRShoulder)) = 80;
    iv.pose_data->at(t, pats_x_column(pats_joint::kRElbow)) = 80;
    iv.pose_data->at(t, pats_y_column(pats_joint::kRElbow)) = 100;
  }
  iv.attributes["source_speaker"] = "tester";
  write_pats_interval(path.string(), iv);
  return path.string();
}

struct Decoded {
  std::vector<double> pts;
  std::vector<cv::Mat> bgr;
  double audio_seconds = 0, audio_start = 0;
  bool has_audio = false;
};

Decoded decode_output(const std::string& path) {
  Decoded d;
  VideoDecoder dec(path);
  VideoFrame f;
  while (dec.next(f)) {
    d.pts.push_back(f.pts_seconds);
    d.bgr.push_back(f.bgr.clone());
  }
  try {
    const DecodedAudio a = decode_audio(path);
    d.audio_seconds = a.duration_seconds();
    d.audio_start = a.start_seconds;
    d.has_audio = true;
  } catch (const MissingStreamError&) {
  }
  return d;
}

bool magenta(const cv::Vec3b& px) { return px[0] > 180 && px[1] < 90 && px[2] > 180; }
bool grey(const cv::Vec3b& px) {
  return std::abs(px[0] - 128) < 8 && std::abs(px[1] - 128) < 8 && std::abs(px[2] - 128) < 8;
}

bool has_note(const RenderReport& r, const std::string& text) {
  return std::any_of(r.notes.begin(), r.notes.end(), [&](const std::string& n) { return n.find(text) != std::string::npos; });
}

RenderOptions options(const std::string& pose, const std::string& video, const std::string& out) {
  RenderOptions o;
  o.poses = {pose};
  o.video = video;
  o.out = out;
  o.progress = false;
  o.jobs = 2;
  return o;
}

TEST(RenderGraph, VideoLongerThanPosesRendersTheOverlapWithTheSkeletonAtItsJointsAndAudioInSync) {
  TempDir tmp;
  const std::string video = (tmp / "src.mp4").string();
  write_cfr_video(video, 320, 240, 30, 60, 2.0);  // 2 s
  const std::string pose = write_arm_pose(tmp / "pose.h5", 15);  // 1 s
  const std::string out = (tmp / "out.mp4").string();
  const RenderReport r = run_render(options(pose, video, out));

  EXPECT_EQ(r.frames, 30u);
  EXPECT_NEAR(r.video_seconds, 1.0, 1e-6);
  EXPECT_EQ(r.audio_source, video);
  EXPECT_TRUE(has_note(r, "rendered the overlap only")) << ::testing::PrintToString(r.notes);
  EXPECT_FALSE(fs::exists(out + ".tmp"));

  const Decoded d = decode_output(out);
  ASSERT_EQ(d.pts.size(), 30u);
  EXPECT_NEAR(d.pts.front(), 0.0, 1e-6);
  for (std::size_t i = 0; i < d.pts.size(); ++i) EXPECT_NEAR(d.pts[i], static_cast<double>(i) / 30, 1e-3) << i;
  ASSERT_TRUE(d.has_audio);
  EXPECT_NEAR(d.audio_start, 0.0, 1e-3);
  EXPECT_NEAR(d.audio_seconds, 1.0, 1.0 / 30) << "audio and video lengths differ by more than a frame";

  for (std::size_t i : {std::size_t{0}, std::size_t{17}, std::size_t{29}}) {
    const cv::Mat& f = d.bgr[i];
    // Bone middles: neck (100, 80) -> shoulder (180, 80) -> elbow (180, 180).
    EXPECT_TRUE(magenta(f.at<cv::Vec3b>(80, 140))) << "frame " << i << " " << f.at<cv::Vec3b>(80, 140);
    EXPECT_TRUE(magenta(f.at<cv::Vec3b>(130, 180))) << "frame " << i << " " << f.at<cv::Vec3b>(130, 180);
    // Away from the skeleton, legend and strip: the source's grey.
    EXPECT_TRUE(grey(f.at<cv::Vec3b>(150, 280))) << "frame " << i << " " << f.at<cv::Vec3b>(150, 280);
    EXPECT_TRUE(grey(f.at<cv::Vec3b>(120, 60))) << "frame " << i << " " << f.at<cv::Vec3b>(120, 60);
  }
}

TEST(RenderGraph, PosesLongerThanTheVideoRenderEveryVideoFrameAndSaySo) {
  TempDir tmp;
  const std::string video = (tmp / "src.mp4").string();
  write_cfr_video(video, 320, 240, 30, 15, 0.5);  // 0.5 s
  const std::string pose = write_arm_pose(tmp / "pose.h5", 30);  // 2 s
  const std::string out = (tmp / "out.mp4").string();
  const RenderReport r = run_render(options(pose, video, out));
  EXPECT_EQ(r.frames, 15u);
  EXPECT_TRUE(has_note(r, "run past the video's end")) << ::testing::PrintToString(r.notes);
  const Decoded d = decode_output(out);
  EXPECT_EQ(d.pts.size(), 15u);
  EXPECT_NEAR(d.audio_seconds, 0.5, 1.0 / 30);
}

TEST(RenderGraph, AOneFrameVideoLastsOneFrameOfItsRateInTheNote) {
  TempDir tmp;
  const std::string video = (tmp / "one.mp4").string();
  write_cfr_video(video, 320, 240, 15, 1, 0.0);
  const std::string pose = write_arm_pose(tmp / "pose.h5", 30);  // 2 s
  const RenderReport r = run_render(options(pose, video, (tmp / "out.mp4").string()));
  EXPECT_EQ(r.frames, 1u);
  // Its span is one frame at its 15 fps, not 0 s.
  EXPECT_TRUE(has_note(r, "the poses (2.00 s) run past the video's end (0.07 s of pose time): rendered the overlap only, 1 frame"))
      << ::testing::PrintToString(r.notes);
}

TEST(RenderGraph, VideoWithoutAudioGivesASilentVideoAndSaysSo) {
  TempDir tmp;
  const std::string video = (tmp / "src.mp4").string();
  write_cfr_video(video, 320, 240, 30, 15, 0);
  const std::string pose = write_arm_pose(tmp / "pose.h5", 8);
  const std::string out = (tmp / "out.mp4").string();
  const RenderReport r = run_render(options(pose, video, out));
  EXPECT_TRUE(r.audio_source.empty());
  EXPECT_TRUE(has_note(r, "has no audio stream: the output is silent")) << ::testing::PrintToString(r.notes);
  const Decoded d = decode_output(out);
  EXPECT_FALSE(d.has_audio);
  EXPECT_EQ(d.pts.size(), 15u);
}

// H.264 in yuv420p has no odd sizes: a 161x121 video (ffv1 in yuv444p from the ffmpeg CLI, so it
// goes through libswscale) is drawn at 160x120, cropped and not rescaled (its picture is the ffmpeg
// CLI's crop of it, not its scale), and the report says what was cut.
TEST(RenderGraph, AnOddSizedVideoIsCroppedToEvenAndSaysSo) {
  TempDir tmp;
  const std::string video = (tmp / "odd.mkv").string();
  std::string log;
  if (testing::run_command("ffmpeg -version", &log, true) != 0) GTEST_SKIP() << "ffmpeg CLI not installed";
  ASSERT_EQ(testing::run_command("ffmpeg -hide_banner -loglevel error -y -f lavfi -i testsrc=d=1:s=161x121:r=15 -c:v ffv1 "
                                 "-pix_fmt yuv444p '" + video + "'",
                                 &log, true),
            0)
      << log;
  const std::string pose = write_arm_pose(tmp / "pose.h5", 15);
  const std::string out = (tmp / "out.mp4").string();
  RenderOptions o = options(pose, video, out);
  o.crf = 0;  // lossless: what differs from the references is the decoder's crop or scale
  const RenderReport r = run_render(o);
  EXPECT_TRUE(has_note(r, "odd.mkv is 161x121: H.264 in yuv420p needs an even size, so its last column and row are cropped (output 160x120)"))
      << ::testing::PrintToString(r.notes);
  const Decoded d = decode_output(out);
  ASSERT_FALSE(d.bgr.empty());
  EXPECT_EQ(d.bgr[0].cols, 160);
  EXPECT_EQ(d.bgr[0].rows, 120);
  std::map<std::string, double> error;  // mean absolute difference away from the legend, strip and arm
  for (const char* filter : {"crop=160:120:0:0", "scale=160:120"}) {  // then 4:2:0, as the output
    const std::string raw = (tmp / "reference.bgr").string();
    ASSERT_EQ(testing::run_command("ffmpeg -hide_banner -loglevel error -y -i '" + video + "' -frames:v 1 -vf " + filter +
                                       ",format=yuv420p -f rawvideo -pix_fmt bgr24 '" + raw + "'",
                                   &log, true),
              0)
        << log;
    cv::Mat reference(120, 160, CV_8UC3);
    std::ifstream(raw, std::ios::binary).read(reinterpret_cast<char*>(reference.data), static_cast<std::streamsize>(reference.total() * 3));
    const cv::Rect away(0, 30, 90, 60);
    error[filter] = cv::norm(d.bgr[0](away), reference(away), cv::NORM_L1) / static_cast<double>(away.area() * 3);
  }
  EXPECT_LT(error["crop=160:120:0:0"], 0.5 * error["scale=160:120"]) << "crop " << error["crop=160:120:0:0"] << ", scale " << error["scale=160:120"];
}

// A phone's portrait video is stored landscape with a display matrix that players apply. Its frames
// are drawn turned as players show them: the output's first frame matches the ffmpeg CLI's own
// autorotated decode of the source (away from the drawn pose), and not the other turns.
TEST(RenderGraph, AVideoThatAsksToBeRotatedIsDrawnAsPlayersShowIt) {
  TempDir tmp;
  std::string log;
  if (testing::run_command("ffmpeg -version", &log, true) != 0) GTEST_SKIP() << "ffmpeg CLI not installed";
  const std::string plain = (tmp / "plain.mp4").string();
  ASSERT_EQ(testing::run_command("ffmpeg -hide_banner -loglevel error -y -f lavfi -i testsrc=d=1:s=160x120:r=15 -c:v libx264 -crf 10 "
                                 "-pix_fmt yuv420p '" + plain + "'",
                                 &log, true),
            0)
      << log;
  const std::string pose = write_arm_pose(tmp / "pose.h5", 15);
  const RenderReport as_stored = run_render(options(pose, plain, (tmp / "plain_out.mp4").string()));
  EXPECT_FALSE(has_note(as_stored, "asks players to")) << ::testing::PrintToString(as_stored.notes);

  // rotate=N tags ask players to turn the picture; the angle is ffprobe's (counterclockwise: 90 for
  // rotate=90 with Debian's FFmpeg 5.1, whose CLI shows the stored top-left corner at the bottom left).
  for (const int rotate : {90, 180, 270}) {
    SCOPED_TRACE("rotate=" + std::to_string(rotate));
    const std::string tag = std::to_string(rotate);
    const std::string video = (tmp / ("rotated" + tag + ".mp4")).string(), shown = (tmp / ("shown" + tag + ".bgr")).string();
    ASSERT_EQ(testing::run_command("ffmpeg -hide_banner -loglevel error -y -i '" + plain + "' -c copy -metadata:s:v:0 rotate=" + tag +
                                       " '" + video + "' && ffmpeg -hide_banner -loglevel error -y -i '" + video +
                                       "' -frames:v 1 -f rawvideo -pix_fmt bgr24 '" + shown + "'",
                                   &log, true),
              0)
        << log;
    std::string probed;
    ASSERT_EQ(testing::run_command("ffprobe -v error -select_streams v -show_entries stream_side_data=rotation -of csv=p=0 '" + video + "'",
                                   &probed, false),
              0)
        << probed;
    if (probed.find_first_of("0123456789") == std::string::npos) GTEST_SKIP() << "this ffmpeg CLI writes no display matrix for a rotate tag";
    const int angle = ((std::stoi(probed) % 360) + 360) % 360;
    ASSERT_TRUE(angle == 90 || angle == 180 || angle == 270) << probed;
    const bool swaps = angle != 180;
    const int w = swaps ? 120 : 160, h = swaps ? 160 : 120;
    std::ifstream in(shown, std::ios::binary);
    cv::Mat reference(h, w, CV_8UC3);
    in.read(reinterpret_cast<char*>(reference.data), static_cast<std::streamsize>(reference.total() * reference.elemSize()));
    ASSERT_EQ(in.gcount(), static_cast<std::streamsize>(reference.total() * 3)) << "ffmpeg's autorotated frame is not " << w << "x" << h;

    const std::string out = (tmp / ("out" + tag + ".mp4")).string();
    const RenderReport r = run_render(options(pose, video, out));
    const std::string turn = angle == 90 ? "a 90-degree counterclockwise turn" : angle == 180 ? "a 180-degree turn" : "a 90-degree clockwise turn";
    EXPECT_TRUE(has_note(r, "rotated" + tag + ".mp4 asks players to show it with " + turn +
                                ": its frames are turned so, as players show them, before the poses are drawn "
                                "(pose coordinates are read on the shown picture, " + std::to_string(w) + "x" + std::to_string(h) + ")"))
        << ::testing::PrintToString(r.notes);
    EXPECT_EQ(r.width, w);
    EXPECT_EQ(r.height, h);
    const Decoded d = decode_output(out);
    ASSERT_FALSE(d.bgr.empty());
    ASSERT_EQ(d.bgr[0].size(), reference.size());
    // Away from what is drawn: the legend (top left), the time strip (bottom) and the arm (from the
    // neck at (100, 80) rightwards and down).
    const cv::Rect away(0, 30, 90, h - 60);
    const double shown_error = cv::norm(d.bgr[0](away), reference(away), cv::NORM_L1) / static_cast<double>(away.area() * 3);
    EXPECT_LT(shown_error, 6.0) << "mean absolute difference to ffmpeg's autorotated frame";
    // The other turn of the same size (270 for 90, 90 for 270, none for 180) is the picture turned by 180.
    cv::Mat wrong;
    cv::rotate(reference, wrong, cv::ROTATE_180);
    const double wrong_error = cv::norm(d.bgr[0](away), wrong(away), cv::NORM_L1) / static_cast<double>(away.area() * 3);
    EXPECT_GT(wrong_error, 4 * shown_error) << "the output matches the picture turned by another 180 degrees as well";
  }
}

// An odd width turned: counterclockwise, the cropped stored last column is the shown first row (the
// poses drawn 1 px up, said); clockwise it is the shown last row (nothing moved, nothing said). A
// 45-degree matrix is no quarter turn: drawn as stored, said.
TEST(RenderGraph, AnOddSizedTurnedVideoSaysWhenThePictureIsOffAndOtherAnglesAreDrawnAsStored) {
  TempDir tmp;
  std::string log;
  if (testing::run_command("ffmpeg -version", &log, true) != 0) GTEST_SKIP() << "ffmpeg CLI not installed";
  const std::string plain = (tmp / "odd.mov").string();
  ASSERT_EQ(testing::run_command("ffmpeg -hide_banner -loglevel error -y -f lavfi -i testsrc=d=1:s=161x120:r=15 -c:v ffv1 -pix_fmt yuv420p '" +
                                     plain + "'",
                                 &log, true),
            0)
      << log;
  const std::string pose = write_arm_pose(tmp / "pose.h5", 15);
  std::map<int, RenderReport> reports;
  for (const int rotate : {90, 270, 45}) {
    const std::string video = (tmp / ("odd" + std::to_string(rotate) + ".mov")).string();
    ASSERT_EQ(testing::run_command("ffmpeg -hide_banner -loglevel error -y -i '" + plain + "' -c copy -metadata:s:v:0 rotate=" +
                                       std::to_string(rotate) + " '" + video + "'",
                                   &log, true),
              0)
        << log;
    std::string probed;
    ASSERT_EQ(testing::run_command("ffprobe -v error -select_streams v -show_entries stream_side_data=rotation -of csv=p=0 '" + video + "'",
                                   &probed, false),
              0);
    if (probed.find_first_of("0123456789") == std::string::npos) GTEST_SKIP() << "this ffmpeg CLI writes no display matrix for a rotate tag";
    reports[rotate] = run_render(options(pose, video, (tmp / ("out" + std::to_string(rotate) + ".mp4")).string()));
  }
  const std::string off = "turned or mirrored, that stored edge is the shown picture's first row, so the poses are drawn 1 px up to "
                          "stay on the picture they were found on";
  EXPECT_TRUE(has_note(reports[90], "odd90.mov is 161x120 as stored: H.264 in yuv420p needs an even size, so its last column is cropped (output "
                                    "120x160); " + off))
      << ::testing::PrintToString(reports[90].notes);
  EXPECT_TRUE(has_note(reports[270], "odd270.mov is 161x120 as stored")) << ::testing::PrintToString(reports[270].notes);
  EXPECT_FALSE(has_note(reports[270], off)) << ::testing::PrintToString(reports[270].notes);
  EXPECT_TRUE(has_note(reports[45], "odd45.mov has a display matrix that is no quarter turn or mirror (a rotation of about 45 degrees): its "
                                    "frames are drawn as stored"))
      << ::testing::PrintToString(reports[45].notes);
  EXPECT_EQ(reports[45].width, 160);
  EXPECT_EQ(reports[45].height, 120);
}

// The same grey picture, 161 and 160 px wide as stored, turned counterclockwise: the odd one's shown
// first row is cropped, so its arm is drawn one row higher than the even one's.
TEST(RenderGraph, AnOddSizedTurnedVideosPosesMoveWithItsCroppedFirstRow) {
  TempDir tmp;
  std::string log;
  if (testing::run_command("ffmpeg -version", &log, true) != 0) GTEST_SKIP() << "ffmpeg CLI not installed";
  const std::string pose = write_arm_pose(tmp / "pose.h5", 15);  // a horizontal arm at y = 80 from x = 100
  std::map<int, double> arm_row;
  for (const int width : {161, 160}) {
    const std::string plain = (tmp / ("grey" + std::to_string(width) + ".mov")).string(), video = plain + ".turned.mov";
    ASSERT_EQ(testing::run_command("ffmpeg -hide_banner -loglevel error -y -f lavfi -i 'color=c=gray:d=1:s=" + std::to_string(width) +
                                       "x120:r=15,format=rgb24' -c:v ffv1 -pix_fmt yuv420p '" + plain +
                                       "' && ffmpeg -hide_banner -loglevel error -y -i '" + plain + "' -c copy -metadata:s:v:0 rotate=90 '" +
                                       video + "'",
                                   &log, true),
              0)
        << log;
    ASSERT_EQ(VideoDecoder(video).width(), width);  // (lavfi's color in yuv420p would round 161 to 160)
    RenderOptions o = options(pose, video, (tmp / ("out" + std::to_string(width) + ".mp4")).string());
    o.crf = 0;
    const RenderReport r = run_render(o);
    ASSERT_EQ(r.height, 160);
    // Where the arm lies: the mean row of the picture's departure from the grey around it, in luma
    // (full resolution; the 4:2:0 chroma smears a 1 px move over its 2 x 2 blocks).
    const cv::Mat near_arm = decode_output(o.out).bgr.at(0)(cv::Rect(100, 60, 18, 40));
    const auto luma = [&](int y, int x) {
      const cv::Vec3b& px = near_arm.at<cv::Vec3b>(y, x);
      return 0.114 * px[0] + 0.587 * px[1] + 0.299 * px[2];
    };
    double weight = 0, row = 0;
    for (int y = 0; y < near_arm.rows; ++y)
      for (int x = 0; x < near_arm.cols; ++x) {
        const double w = std::abs(luma(y, x) - luma(0, 0));
        weight += w;
        row += w * (60 + y);
      }
    ASSERT_GT(weight, 0);
    arm_row[width] = row / weight;
  }
  EXPECT_NEAR(arm_row[160], 80.5, 0.5);
  EXPECT_NEAR(arm_row[160] - arm_row[161], 1.0, 0.25) << "rows " << arm_row[160] << " and " << arm_row[161];
}

// Pose pixels are the video's pixels: a pose that mostly misses the picture (found on a picture of
// another size) is noted with its span; one inside it is not.
TEST(RenderGraph, PosesOutsideTheVideosPictureAreNoted) {
  TempDir tmp;
  const std::string small = (tmp / "small.mp4").string(), large = (tmp / "large.mp4").string();
  write_cfr_video(small, 160, 120, 15, 15, 0);
  write_cfr_video(large, 320, 240, 15, 15, 0);
  const std::string pose = write_arm_pose(tmp / "pose.h5", 15);  // neck (100, 80), shoulder (180, 80): one of two outside 160x120
  const RenderReport missed = run_render(options(pose, small, (tmp / "out_small.mp4").string()));
  EXPECT_TRUE(has_note(missed, "pose.h5: 50% of its head and shoulder positions lie outside the 160x120 picture (they span x 100..180, "
                               "y 80..80): pose/data must be in this video's pixels"))
      << ::testing::PrintToString(missed.notes);
  const RenderReport inside = run_render(options(pose, large, (tmp / "out_large.mp4").string()));
  EXPECT_FALSE(has_note(inside, "lie outside")) << ::testing::PrintToString(inside.notes);
}

// Every frame keeps its time, and the last one its own duration (to the stream's stated end: 1/60 s
// where the nominal rate says 1/30 and the frame before lasted 1/20).
TEST(RenderGraph, VariableFrameRateSourceKeepsEveryFrameAtItsOwnTime) {
  TempDir tmp;
  const std::string video = (tmp / "vfr.mp4").string();
  double end = 0;
  const std::vector<double> src = write_vfr_video(video, 320, 240, 1.0, &end);
  ASSERT_NEAR(end - src.back(), 1.0 / 60, 1e-9);
  const std::string pose = write_arm_pose(tmp / "pose.h5", 16);
  const std::string out = (tmp / "out.mp4").string();
  const RenderReport r = run_render(options(pose, video, out));
  const std::vector<double> times = video_frame_times(out);
  ASSERT_EQ(times.size(), src.size());
  for (std::size_t i = 0; i < times.size(); ++i) EXPECT_NEAR(times[i], src[i], 1e-3) << i;
  EXPECT_NEAR(r.video_seconds, end, 1e-3);
  const Decoded d = decode_output(out);
  ASSERT_FALSE(d.bgr.empty());
  EXPECT_TRUE(magenta(d.bgr.back().at<cv::Vec3b>(80, 140)));
}

// A stated end far after the last frame (0.4 s at 30 fps: a tail short enough not to call the file
// truncated) holds the last frame for 4 frames, not to that end.
TEST(RenderGraph, ALastFrameIsHeldToTheStatedEndForAtMostFourFrames) {
  TempDir tmp;
  const std::string video = (tmp / "long_last.mp4").string();
  std::vector<double> durations(9, 1.0 / 30);
  durations.push_back(0.4);
  write_timed_video(video, 160, 120, durations);
  ASSERT_NEAR(VideoDecoder(video).declared_end_seconds().value_or(0), 9 / 30.0 + 0.4, 1e-3);
  const RenderReport r = run_render(options(write_arm_pose(tmp / "pose.h5", 15), video, (tmp / "out.mp4").string()));
  EXPECT_NEAR(r.video_seconds, 13 / 30.0, 1e-3);
}

// The ffmpeg CLI's variable-rate mp4 (30 fps for 1 s, then 10 fps, and a longer tone) gives its
// frames no durations, a nominal rate of 30 and a video track that its edit list ends before the
// last frame: the last frame lasts as long as the one before it, 0.1 s, not 1/30, and the source's
// audio is kept to its end.
TEST(RenderGraph, AVariableRateVideosLastFrameWithoutADurationLastsAsLongAsTheOneBefore) {
  TempDir tmp;
  const std::string video = (tmp / "vfr.mp4").string();
  std::string log;
  if (testing::run_command("ffmpeg -version", &log, true) != 0) GTEST_SKIP() << "ffmpeg CLI not installed";
  ASSERT_EQ(testing::run_command("ffmpeg -hide_banner -loglevel error -y -f lavfi -i testsrc=d=1:s=160x120:r=30 -f lavfi -i "
                                 "testsrc=d=1:s=160x120:r=10 -f lavfi -i sine=f=440:d=3 -filter_complex '[0][1]concat=n=2:v=1[v]' "
                                 "-map '[v]' -map 2 -fps_mode vfr -c:v libx264 -pix_fmt yuv420p -c:a aac '" + video + "'",
                                 &log, true),
            0)
      << log;
  const std::vector<double> src = video_frame_times(video);
  ASSERT_GE(src.size(), 30u);
  ASSERT_NEAR(src.back() - src[src.size() - 2], 0.1, 1e-3);
  const std::optional<double> stated_end = VideoDecoder(video).declared_end_seconds();
  ASSERT_TRUE(stated_end.has_value());
  ASSERT_LT(*stated_end, src.back());
  const std::string pose = write_arm_pose(tmp / "pose.h5", 45);  // 3 s: the video ends first
  const std::string out = (tmp / "out.mp4").string();
  const RenderReport r = run_render(options(pose, video, out));
  ASSERT_EQ(video_frame_times(out).size(), src.size());
  EXPECT_NEAR(r.video_seconds, src.back() + 0.1, 1e-3);
  const Decoded d = decode_output(out);
  ASSERT_TRUE(d.has_audio);
  EXPECT_NEAR(d.audio_seconds, src.back() + 0.1, 0.03);  // to an AAC frame (21 ms)
}

// Frames with nothing to draw (NaN in the file) are said: all of them, or how many.
TEST(RenderGraph, FramesWithoutAJointPositionAreNoted) {
  TempDir tmp;
  const std::string some = write_arm_pose(tmp / "some.h5", 15), none = (tmp / "none.h5").string();
  PatsInterval iv = read_pats_interval(some);
  for (std::size_t t = 0; t < 4; ++t) iv.pose_data->at(t, pats_x_column(0)) = std::numeric_limits<double>::quiet_NaN();  // the neck
  iv.pose_data->at(8, pats_y_column(pats_joint::kRElbow)) = std::numeric_limits<double>::infinity();  // one joint of a drawn frame
  write_pats_interval(some, iv);
  for (auto& v : iv.pose_data->values) v = std::numeric_limits<double>::quiet_NaN();
  write_pats_interval(none, iv);
  RenderOptions o = options(some, "", (tmp / "out.mp4").string());
  o.poses.push_back(none);
  o.canvas = {320, 240};
  const RenderReport r = run_render(o);
  EXPECT_TRUE(has_note(r, some + ": 4 of its 15 frames have no joint position (pose/data is NaN, infinite or all at the neck there)"))
      << ::testing::PrintToString(r.notes);
  EXPECT_TRUE(has_note(r, none + " has no joint position in any of its 15 frames (pose/data is NaN, infinite or all at the neck): nothing "
                              "is drawn for it"))
      << ::testing::PrintToString(r.notes);
  // Single joints too, in frames that are drawn: the elbow (the 4 necks' frames have their note);
  // the file with nothing drawn gets its one note.
  EXPECT_TRUE(has_note(r, some + ": 1 joint position of pose/data is NaN or infinite in frames that are drawn: those joints are left out there"))
      << ::testing::PrintToString(r.notes);
  EXPECT_FALSE(std::any_of(r.notes.begin(), r.notes.end(), [&](const std::string& n) {
    return n.find(none) != std::string::npos && n.find("joint positions of") != std::string::npos;
  })) << ::testing::PrintToString(r.notes);
}

TEST(RenderGraph, CanvasSideBySideGivesOnePanelPerTrackAndAnAudioFileOnThePosesClock) {
  TempDir tmp;
  const std::string a = write_arm_pose(tmp / "a.h5", 15);
  const std::string b = write_arm_pose(tmp / "b.h5", 15);
  const std::string speech = (tmp / "speech.mp4").string();
  write_cfr_video(speech, 64, 64, 30, 45, 1.5);
  RenderOptions o = options(a, "", (tmp / "out.mp4").string());
  o.poses.push_back(b);
  o.labels = {"source", "transfer"};
  o.canvas = {320, 240};
  o.layout = RenderLayout::kSideBySide;
  o.audio = speech;
  const RenderReport r = run_render(o);
  EXPECT_EQ(r.width, 640);
  EXPECT_EQ(r.height, 240);
  EXPECT_EQ(r.frames, 15u);  // the canvas at 15 fps, one frame per pose frame
  ASSERT_EQ(r.tracks.size(), 2u);
  EXPECT_EQ(r.tracks[1].label, "transfer");
  const Decoded d = decode_output(o.out);
  ASSERT_EQ(d.bgr.size(), 15u);
  EXPECT_NEAR(d.audio_seconds, 1.0, 1.0 / 15);
  // The speech is 1.5 s, the poses 1 s: the rest is cut, and said.
  EXPECT_TRUE(has_note(r, "the audio goes on past the video's end: 0.5")) << ::testing::PrintToString(r.notes);
  // Each panel has a skeleton in the middle of its canvas (box fit), in the track's colour: the
  // left panel magenta, the right one cyan; the canvas elsewhere is its light grey.
  const cv::Mat& f = d.bgr[7];
  auto count = [&](int x0, auto&& is) {
    int n = 0;
    for (int y = 0; y < 240; ++y)
      for (int x = x0; x < x0 + 320; ++x) n += is(f.at<cv::Vec3b>(y, x)) ? 1 : 0;
    return n;
  };
  auto is_cyan = [](const cv::Vec3b& px) { return px[0] > 180 && px[1] > 180 && px[2] < 90; };
  EXPECT_GT(count(0, magenta), 200);
  EXPECT_EQ(count(320, magenta), 0);
  EXPECT_GT(count(320, is_cyan), 200);
  EXPECT_NEAR(f.at<cv::Vec3b>(10, 300)[1], 236, 8);
}

// A recording whose video starts 0.5 s after its audio (a camera's late first frame): raw ingest
// starts its poses and speech at the first video frame, so --audio with that recording puts pose
// time 0 there too, and says so. Its 1 kHz beep at 3.0 s of the container is at 2.5 s of the poses.
TEST(RenderGraph, AnAudioFileWithAVideoStreamStartsThePosesAtItsFirstVideoFrame) {
  TempDir tmp;
  const std::string recording = (tmp / "late.mp4").string();
  {
    Mp4Settings s;
    s.width = 64;
    s.height = 64;
    s.fps = 15;
    s.time_base = 90000;
    s.audio_sample_rate = 48000;
    Mp4Writer writer(recording, s);
    std::vector<float> audio(static_cast<std::size_t>(4.0 * 48000), 0.0f);
    for (std::size_t i = 3 * 48000; i < 3 * 48000 + 4800; ++i)
      audio[i] = 0.5f * static_cast<float>(std::sin(2 * M_PI * 1000.0 * static_cast<double>(i) / 48000.0));
    writer.add_audio(audio.data(), audio.size());
    const Yuv420Image grey = make_yuv420_image(64, 64, kGrey);
    for (int i = 0; i < 52; ++i) writer.add_frame(grey, 0.5 + i / 15.0, 1 / 15.0);
    writer.finish();
  }
  ASSERT_NEAR(video_frame_times(recording).front(), 0.5, 1e-3);
  RenderOptions o = options(write_arm_pose(tmp / "p.h5", 52), "", (tmp / "out.mp4").string());
  o.canvas = {160, 120};
  o.audio = recording;
  const RenderReport r = run_render(o);
  EXPECT_TRUE(has_note(r, recording + " has a video stream, whose first frame is at 0.50 s and its audio at 0.00 s: pose time 0 is that first frame"))
      << ::testing::PrintToString(r.notes);
  const DecodedAudio out = decode_audio(o.out);
  std::size_t onset = 0;
  while (onset < out.samples.size() && std::abs(out.samples[onset]) < 0.1f) ++onset;
  ASSERT_LT(onset, out.samples.size()) << "no beep in the output";
  EXPECT_NEAR(out.start_seconds + static_cast<double>(onset) / out.sample_rate, 2.5, 0.03);
}

// H.264 frames are at most 16384 px wide: a side-by-side wider than that is refused with its width,
// before any frame is drawn; 16384 itself is rendered.
TEST(RenderGraph, ASideBySideWiderThanH264TakesIsRefusedWithItsWidth) {
  TempDir tmp;
  const std::string a = write_arm_pose(tmp / "a.h5", 3);
  RenderOptions o = options(a, "", (tmp / "wide.mp4").string());
  o.poses = {a, a, a};
  o.canvas = {6000, 64};
  o.layout = RenderLayout::kSideBySide;
  try {
    run_render(o);
    ADD_FAILURE() << "rendered 18000 px wide";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), o.out);
    EXPECT_NE(e.problem().find("a side-by-side of 3 panels 6000 px wide is 18000 px wide; H.264 frames are at most 16384"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(o.out));
  o.poses = {a, a};
  o.canvas = {8192, 64};
  EXPECT_EQ(run_render(o).width, 16384);
}

TEST(RenderGraph, UnreadableInputsNameTheFileAndLeaveNoOutput) {
  TempDir tmp;
  const std::string video = (tmp / "src.mp4").string();
  write_cfr_video(video, 320, 240, 30, 15, 0);
  const std::string pose = write_arm_pose(tmp / "pose.h5", 8);
  const std::string out = (tmp / "out.mp4").string();
  const std::string text = (tmp / "not_media.mp4").string();
  std::ofstream(text) << "this is not a video";

  auto fails_naming = [&](RenderOptions o, const std::string& file) {
    try {
      run_render(o);
      ADD_FAILURE() << "no error for " << file;
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), file) << e.what();
    }
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(out + ".tmp"));
  };
  fails_naming(options((tmp / "missing.h5").string(), video, out), (tmp / "missing.h5").string());
  fails_naming(options(text, video, out), text);
  fails_naming(options(pose, text, out), text);
  fails_naming(options(pose, (tmp / "missing.mp4").string(), out), (tmp / "missing.mp4").string());
  RenderOptions bad_audio = options(pose, video, out);
  bad_audio.audio = text;
  fails_naming(bad_audio, text);
  // Poses that start after the video ends: nothing overlaps.
  RenderOptions late = options(pose, video, out);
  late.pose_start = 10;
  fails_naming(late, video);
  // A folder where the output file should be: said before anything is drawn, and left as it is.
  const fs::path folder = tmp / "folder.mp4";
  fs::create_directories(folder);
  try {
    run_render(options(pose, video, folder.string()));
    ADD_FAILURE() << "rendered into a folder";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), folder.string());
    EXPECT_EQ(e.problem(), "is a folder: give the output .mp4 file's name");
  }
  EXPECT_TRUE(fs::is_empty(folder));
}

}  // namespace
}  // namespace zsm
