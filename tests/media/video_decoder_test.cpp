// The video decoder on the fixtures: H.264 in mp4 (9 frames, 24 fps), MPEG-1 in MPEG-PS, BGR
// frames of the stated size, monotone presentation times, and the errors a user can cause.
#include "media/video_decoder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/error.h"
#include "media/audio_decoder.h"
#include "media/video_frame_times.h"
#include "tests/support/damaged_video.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

fs::path fixture(const std::string& rel) { return fs::path(testing::fixtures_dir()) / rel; }

TEST(VideoDecoder, SignerMp4HasNineBgrFramesAt24Fps) {
  VideoDecoder dec(fixture("video/signer-720p-9f.mp4").string());
  EXPECT_EQ(dec.width(), 1280);
  EXPECT_EQ(dec.height(), 720);
  EXPECT_DOUBLE_EQ(dec.nominal_fps(), 24.0);
  EXPECT_NEAR(dec.duration_seconds(), 0.375, 1e-6);
  VideoFrame f;
  std::vector<double> pts;
  while (dec.next(f)) {
    ASSERT_EQ(f.bgr.type(), CV_8UC3);
    ASSERT_EQ(f.bgr.cols, 1280);
    ASSERT_EQ(f.bgr.rows, 720);
    pts.push_back(f.pts_seconds);
  }
  ASSERT_EQ(pts.size(), 9u);
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_NEAR(pts[i], static_cast<double>(i) / 24.0, 1e-6);
  EXPECT_FALSE(dec.next(f)) << "stays at the end";
}

TEST(VideoDecoder, FramesAreNotBlankAndDifferOverTime) {
  VideoDecoder dec(fixture("video/signer-720p-9f.mp4").string());
  VideoFrame first;
  ASSERT_TRUE(dec.next(first));
  cv::Mat a = first.bgr.clone();
  VideoFrame f;
  cv::Mat last;
  while (dec.next(f)) last = f.bgr.clone();
  cv::Scalar mean, stddev;
  cv::meanStdDev(a, mean, stddev);
  EXPECT_GT(stddev[0], 10.0) << "a real picture has contrast";
  EXPECT_GT(cv::norm(a, last, cv::NORM_L1) / static_cast<double>(a.total()), 1.0) << "the man moves";
}

TEST(VideoDecoder, MpegProgramStreamTimestampsAreMonotone) {
  VideoDecoder dec(fixture("video/grid-bbaf2n.mpg").string());
  EXPECT_EQ(dec.width(), 360);
  EXPECT_EQ(dec.height(), 288);
  EXPECT_DOUBLE_EQ(dec.nominal_fps(), 25.0);
  VideoFrame f;
  int n = 0;
  double previous = -1;
  while (dec.next(f)) {
    ASSERT_GT(f.pts_seconds, previous) << "frame " << n;
    // 360 px rows: libswscale's vector stores can run past the last pixel; the buffer has a spare
    // row for them (without it this test crashed the heap about one run in eight).
    ASSERT_TRUE(has_spare_row(f.bgr)) << "frame " << n;
    previous = f.pts_seconds;
    ++n;
  }
  EXPECT_NEAR(n, 75, 1);  // 3 s at 25 fps
  EXPECT_FALSE(has_spare_row(cv::Mat(4, 4, CV_8UC3)));  // a plain image has none
  EXPECT_NEAR(previous, 3.0 - 1.0 / 25, 0.05);
}

// Variable frame rate and a video stream that starts 0.5 s after the audio: times come from the
// timestamps. The file is made with the ffmpeg CLI and ffprobe's frame times are the reference.
TEST(VideoDecoder, VariableFrameRateAndLateStartFollowTimestamps) {
  std::string out;
  if (testing::run_command("ffmpeg -version", &out, true) != 0 || testing::run_command("ffprobe -version", &out, true) != 0)
    GTEST_SKIP() << "ffmpeg / ffprobe CLI not installed";
  testing::TempDir dir("zsm_media");
  const std::string file = (dir / "late_vfr.mkv").string();
  const std::string make =
      "ffmpeg -hide_banner -loglevel error -y -f lavfi -i testsrc=d=2:s=160x120:r=10 -f lavfi -i sine=d=3:r=16000 "
      "-vf \"settb=1/1000,setpts='if(lt(N,5),0.5/TB+N*0.1/TB,1.0/TB+(N-5)*0.25/TB)'\" -fps_mode passthrough "
      "-enc_time_base 1:1000 -c:v mpeg4 -bf 0 -c:a aac -t 3 '" + file + "'";
  ASSERT_EQ(testing::run_command(make, &out, true), 0) << out;
  std::string probe;
  ASSERT_EQ(testing::run_command("ffprobe -v error -select_streams v -show_entries frame=pts_time -of csv=p=0 '" +
                                     file + "'", &probe, false), 0);
  std::vector<double> expected;
  std::istringstream lines(probe);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) expected.push_back(std::stod(line));
  ASSERT_GE(expected.size(), 10u);

  VideoDecoder dec(file);
  VideoFrame f;
  std::vector<double> pts;
  while (dec.next(f)) pts.push_back(f.pts_seconds);
  ASSERT_EQ(pts.size(), expected.size());
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_NEAR(pts[i], expected[i], 1e-6) << "frame " << i;
  EXPECT_GE(pts.front(), 0.5) << "the video starts late";
  EXPECT_NEAR(pts[6] - pts[5], 0.25, 1e-6) << "frame spacing changes from 0.1 s to 0.25 s";
  EXPECT_NEAR(pts[2] - pts[1], 0.1, 1e-6);
  EXPECT_NEAR(decode_audio(file).start_seconds, 0.0, 0.03) << "while the audio starts at 0";
  const std::vector<double> fast = video_frame_times(file);
  ASSERT_EQ(fast.size(), expected.size());
  for (std::size_t i = 0; i < fast.size(); ++i) EXPECT_NEAR(fast[i], expected[i], 1e-6) << "frame " << i;
}

// Frame times from packets (no decoding) equal the decoder's, on both fixtures (mp4: packet
// timestamps; MPEG-PS: some packets carry none, so it decodes).
TEST(VideoFrameTimes, EqualTheDecodersTimes) {
  for (const char* name : {"video/signer-720p-9f.mp4", "video/grid-bbaf2n.mpg"}) {
    SCOPED_TRACE(name);
    VideoDecoderOptions o;
    o.convert_to_bgr = false;
    VideoDecoder dec(fixture(name).string(), o);
    std::vector<double> decoded;
    VideoFrame f;
    while (dec.next(f)) decoded.push_back(f.pts_seconds);
    const VideoClock clock = read_video_clock(fixture(name).string());
    const std::vector<double>& fast = clock.frame_times;
    ASSERT_EQ(fast.size(), decoded.size());
    for (std::size_t i = 0; i < fast.size(); ++i) EXPECT_EQ(fast[i], decoded[i]) << "frame " << i;  // raw ingest's bytes rest on it
    EXPECT_EQ(clock.nominal_fps, dec.nominal_fps());
    EXPECT_EQ(clock.width, dec.width());
    EXPECT_EQ(clock.height, dec.height());
    EXPECT_EQ(clock.rotation_degrees, 0);
  }
  EXPECT_THROW(video_frame_times(fixture("audio/jfk.wav").string()), InputError);
}

// The audio pass's view of the video's start (its packets demuxed beside the audio, not decoded)
// equals what a decoder says: first frame time and duration, exactly, since raw ingest's audio
// alignment rests on it. Files made with the ffmpeg CLI: a late-starting VFR mkv, mp4 with
// B-frames and edit lists (MPEG-4 part 2, and H.264 when the CLI has libx264), MPEG-PS (packets
// without times: decoded), and the audio samples are those decode_audio gives. One exception: an
// mp4 with B-frames and gaps between frames (ffmpeg's select filter, -fps_mode vfr) has a header
// duration that ends before its last frames (11.07 s, frames up to 11.5 s); there the duration is
// the frames' own span, or the audio would be cut short of the poses.
TEST(DecodeAudioAndVideoStart, EqualsTheDecodersFirstFrameAndDuration) {
  std::string out;
  if (testing::run_command("ffmpeg -version", &out, true) != 0) GTEST_SKIP() << "ffmpeg CLI not installed";
  testing::TempDir dir("zsm_media");
  const std::string src = "-f lavfi -i testsrc=d=2:s=160x120:r=25 -f lavfi -i sine=d=2:r=44100 ";
  std::vector<std::string> files = {fixture("video/grid-bbaf2n.mpg").string()};
  const std::vector<std::pair<std::string, std::string>> made = {
      {"late_vfr.mkv", "-f lavfi -i testsrc=d=2:s=160x120:r=10 -f lavfi -i sine=d=3:r=16000 "
                       "-vf \"settb=1/1000,setpts='if(lt(N,5),0.5/TB+N*0.1/TB,1.0/TB+(N-5)*0.25/TB)'\" "
                       "-fps_mode passthrough -enc_time_base 1:1000 -c:v mpeg4 -bf 0 -c:a aac -t 3"},
      {"bframes.mp4", src + "-c:v mpeg4 -bf 2 -c:a aac"},
      {"h264.mp4", src + "-c:v libx264 -preset veryfast -bf 2 -c:a aac -pix_fmt yuv420p"},
      {"offset.mp4", "-f lavfi -i sine=d=2:r=44100 -itsoffset 0.4 -f lavfi -i testsrc=d=1:s=160x120:r=25 "
                     "-map 0:a -map 1:v -c:v mpeg4 -bf 2 -c:a aac"},
      {"gaps.mp4", "-f lavfi -i testsrc=d=12:s=160x120:r=30 -f lavfi -i sine=d=12 "
                   "-vf \"select='lt(n\\,30)+not(mod(n\\,15))'\" -fps_mode vfr -c:v mpeg4 -bf 2 -c:a aac"},
  };
  for (const auto& [name, args] : made) {
    const std::string file = (dir / name).string();
    if (testing::run_command("ffmpeg -hide_banner -loglevel error -y " + args + " '" + file + "'", &out, true) == 0)
      files.push_back(file);
    else
      ASSERT_EQ(name, "h264.mp4") << out;  // only libx264 may be missing
  }
  for (const auto& file : files) {
    SCOPED_TRACE(file);
    VideoStart start;
    const DecodedAudio audio = decode_audio_and_video_start(file, start);
    VideoDecoderOptions o;
    o.threads = 1;
    o.convert_to_bgr = false;
    VideoDecoder dec(file, o);
    VideoFrame f;
    ASSERT_TRUE(dec.next(f));
    ASSERT_TRUE(start.first_seconds.has_value());
    EXPECT_EQ(*start.first_seconds, f.pts_seconds);
    double last = f.pts_seconds;
    while (dec.next(f)) last = std::max(last, f.pts_seconds);
    if (file.find("gaps.mp4") == std::string::npos) {
      EXPECT_EQ(start.duration_seconds, dec.duration_seconds());
    } else {
      ASSERT_LT(dec.duration_seconds(), last - *start.first_seconds) << "the header no longer ends early";
      EXPECT_NEAR(start.duration_seconds, last - *start.first_seconds + 1.0 / 30, 1e-3);
    }
    const DecodedAudio alone = decode_audio(file);
    EXPECT_EQ(audio.start_seconds, alone.start_seconds);
    EXPECT_EQ(audio.sample_rate, alone.sample_rate);
    EXPECT_EQ(audio.samples, alone.samples);
  }
  VideoStart none;
  decode_audio_and_video_start(fixture("audio/jfk.wav").string(), none);
  EXPECT_FALSE(none.first_seconds.has_value()) << "no video stream";
  EXPECT_EQ(none.duration_seconds, 0.0);
}

TEST(VideoDecoder, DecodeOnlyModeLeavesFramesEmpty) {
  VideoDecoderOptions o;
  o.convert_to_bgr = false;
  VideoDecoder dec(fixture("video/signer-720p-9f.mp4").string(), o);
  VideoFrame f;
  int n = 0;
  while (dec.next(f)) {
    EXPECT_TRUE(f.bgr.empty());
    ++n;
  }
  EXPECT_EQ(n, 9);
}

void expect_input_error(const std::string& path, const std::string& fragment) {
  try {
    VideoDecoder dec(path);
    VideoFrame f;
    while (dec.next(f)) {
    }
    ADD_FAILURE() << "no error for " << path;
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(e.problem().find(fragment), std::string::npos) << e.what();
  }
}

TEST(VideoDecoder, ErrorsNameTheFile) {
  testing::TempDir dir("zsm_media");
  std::ifstream in(fixture("video/signer-720p-9f.mp4"), std::ios::binary);
  const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  std::ofstream(dir / "cut.mp4", std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() * 3 / 4));
  expect_input_error((dir / "cut.mp4").string(), "truncated or damaged");
  std::ofstream(dir / "a.wav", std::ios::binary) << "RIFF";  // four bytes of a header, nothing else
  expect_input_error((dir / "a.wav").string(), "");
  expect_input_error(fixture("audio/jfk.wav").string(), "has no video stream");
  expect_input_error((dir / "none.mp4").string(), "does not exist");
}

// The clock raw ingest reads without decoding refuses a cut-off file as the decoder does.
TEST(VideoFrameTimes, ACutOffFileIsAnErrorNamingIt) {
  testing::TempDir dir("zsm_media");
  std::ifstream in(fixture("video/signer-720p-9f.mp4"), std::ios::binary);
  const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::string cut = (dir / "cut.mp4").string();
  std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() * 3 / 4));
  try {
    (void)read_video_clock(cut);
    ADD_FAILURE() << "no error for " << cut;
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), cut);
    EXPECT_NE(e.problem().find("truncated or damaged"), std::string::npos) << e.what();
  }
}

// A stretch of damaged bytes inside the video data (a bad copy, a failing disk): its packets keep
// their timestamps but do not decode. The decoded frames are what the ffmpeg CLI (ffprobe
// -count_frames) decodes, the packets what it counts as packets, and the decoder goes on past them.
TEST(VideoFrameTimes, DamagedPacketsKeepTheirTimesButDecodeToNoFrame) {
  testing::TempDir dir("zsm_media");
  const std::string damaged = (dir / "damaged.mp4").string();
  const auto video = testing::write_damaged_video(damaged);
  if (!video) GTEST_SKIP() << "ffmpeg/ffprobe CLI not installed";
  if (video->decoded_frames == video->packets) GTEST_SKIP() << "this FFmpeg decodes every damaged packet";
  EXPECT_EQ(video->packets, 100u);
  EXPECT_EQ(video_frame_times(damaged).size(), video->packets);
  const std::vector<double> decoded = decoded_video_frame_times(damaged);
  EXPECT_EQ(decoded.size(), video->decoded_frames);
  EXPECT_TRUE(std::is_sorted(decoded.begin(), decoded.end()));
}

// A phone's portrait video: stored 160x120 with a display matrix (made by the ffmpeg CLI's rotate
// tag, whose rotation ffprobe prints). The decoder gives its frames as stored; the clock raw
// ingest reads gives the size of the picture players show, on which keypoint tools find poses.
TEST(VideoFrameTimes, ARotatedVideosSizeIsThePictureShown) {
  std::string out;
  if (testing::run_command("ffmpeg -version", &out, true) != 0 || testing::run_command("ffprobe -version", &out, true) != 0)
    GTEST_SKIP() << "ffmpeg/ffprobe CLI not installed";
  testing::TempDir dir("zsm_media_rotated");
  const std::string plain = (dir / "plain.mp4").string();
  ASSERT_EQ(testing::run_command("ffmpeg -hide_banner -loglevel error -y -f lavfi -i testsrc=d=0.5:s=160x120:r=10 -c:v libx264 -pix_fmt yuv420p '" +
                                     plain + "'",
                                 &out, true),
            0)
      << out;
  for (const int rotate : {90, 180, 270}) {
    SCOPED_TRACE(rotate);
    const std::string video = (dir / ("rotated" + std::to_string(rotate) + ".mp4")).string();
    ASSERT_EQ(testing::run_command("ffmpeg -hide_banner -loglevel error -y -i '" + plain + "' -c copy -metadata:s:v:0 rotate=" +
                                       std::to_string(rotate) + " '" + video + "'",
                                   &out, true),
              0)
        << out;
    out.clear();
    ASSERT_EQ(testing::run_command("ffprobe -v error -select_streams v -show_entries stream_side_data=rotation -of csv=p=0 '" + video + "'",
                                   &out, false),
              0)
        << out;
    if (out.find_first_of("0123456789") == std::string::npos) GTEST_SKIP() << "this ffmpeg CLI writes no display matrix for a rotate tag";
    const int ffprobe_rotation = ((std::stoi(out) % 360) + 360) % 360;  // ffprobe prints 180 as -180
    const VideoDecoder dec(video);
    EXPECT_EQ(dec.rotation_degrees(), ffprobe_rotation);
    EXPECT_EQ(dec.width(), 160);
    const VideoClock clock = read_video_clock(video);
    EXPECT_EQ(clock.rotation_degrees, ffprobe_rotation);
    EXPECT_EQ(clock.width, ffprobe_rotation == 180 ? 160 : 120);
    EXPECT_EQ(clock.height, ffprobe_rotation == 180 ? 120 : 160);
    EXPECT_EQ(clock.frame_times.size(), 5u);
  }
}

TEST(VideoDecoder, MovesKeepTheStream) {
  VideoDecoder a(fixture("video/signer-720p-9f.mp4").string());
  VideoFrame f;
  ASSERT_TRUE(a.next(f));
  VideoDecoder b(std::move(a));
  int n = 1;
  while (b.next(f)) ++n;
  EXPECT_EQ(n, 9);
  EXPECT_EQ(b.path(), fixture("video/signer-720p-9f.mp4").string());
}

}  // namespace
}  // namespace zsm
