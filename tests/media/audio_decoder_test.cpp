// The audio decoder on the fixtures: PCM wav read sample-exact (checked against the wav's own
// bytes), MP2 in MPEG-PS, stereo mixed to the channel mean, resampling on the way, and the errors
// a user can cause (no audio stream, truncated file, not a media file, missing file).
#include "media/audio_decoder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

fs::path fixture(const std::string& rel) { return fs::path(testing::fixtures_dir()) / rel; }

std::vector<char> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint32_t le32(const char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}
std::uint16_t le16(const char* p) {
  std::uint16_t v;
  std::memcpy(&v, p, 2);
  return v;
}

// The PCM s16 samples of a RIFF/WAVE file, per channel interleaved, parsed from its chunks.
struct WavPcm {
  int channels = 0;
  int rate = 0;
  std::vector<std::int16_t> samples;
};
WavPcm parse_wav(const fs::path& p) {
  const auto bytes = read_bytes(p);
  WavPcm w;
  std::size_t pos = 12;
  while (pos + 8 <= bytes.size()) {
    const std::string id(bytes.data() + pos, 4);
    const std::uint32_t size = le32(bytes.data() + pos + 4);
    if (id == "fmt ") {
      EXPECT_EQ(le16(bytes.data() + pos + 8), 1) << "PCM";
      w.channels = le16(bytes.data() + pos + 10);
      w.rate = static_cast<int>(le32(bytes.data() + pos + 12));
      EXPECT_EQ(le16(bytes.data() + pos + 22), 16) << "16-bit";
    } else if (id == "data") {
      const std::size_t n = std::min<std::size_t>(size, bytes.size() - pos - 8) / 2;
      w.samples.resize(n);
      std::memcpy(w.samples.data(), bytes.data() + pos + 8, n * 2);
    }
    pos += 8 + size + (size & 1);
  }
  return w;
}

TEST(AudioDecoder, MonoWavIsSampleExact) {
  const fs::path path = fixture("audio/jfk.wav");
  const WavPcm pcm = parse_wav(path);
  ASSERT_EQ(pcm.channels, 1);
  const DecodedAudio a = decode_audio(path.string());
  EXPECT_EQ(a.sample_rate, pcm.rate);
  ASSERT_EQ(a.samples.size(), pcm.samples.size());
  for (std::size_t i = 0; i < pcm.samples.size(); ++i)
    ASSERT_EQ(a.samples[i], static_cast<float>(pcm.samples[i]) / 32768.0f) << "sample " << i;
  EXPECT_NEAR(a.duration_seconds(), 11.0, 0.01);
  EXPECT_EQ(a.start_seconds, 0.0);
}

TEST(AudioDecoder, StereoIsMixedToTheChannelMean) {
  const fs::path path = fixture("librosa/test1_22050.wav");
  const WavPcm pcm = parse_wav(path);
  ASSERT_EQ(pcm.channels, 2);
  const DecodedAudio a = decode_audio(path.string());
  EXPECT_EQ(a.sample_rate, 22050);
  ASSERT_EQ(a.samples.size(), pcm.samples.size() / 2);
  for (std::size_t i = 0; i < a.samples.size(); i += 97) {
    const float expected = (static_cast<float>(pcm.samples[2 * i]) / 32768.0f +
                            static_cast<float>(pcm.samples[2 * i + 1]) / 32768.0f) * 0.5f;
    ASSERT_NEAR(a.samples[i], expected, 1e-7f) << "sample " << i;
  }
}

TEST(AudioDecoder, Mp2InMpegProgramStream) {
  const DecodedAudio a = decode_audio(fixture("video/grid-bbaf2n.mpg").string());
  EXPECT_EQ(a.sample_rate, 44100);
  EXPECT_NEAR(a.duration_seconds(), 2.95, 0.1);  // ffprobe: 2.951833 s
  double energy = 0;
  for (float v : a.samples) {
    ASSERT_LE(std::abs(v), 1.0f);
    energy += static_cast<double>(v) * v;
  }
  EXPECT_GT(energy / static_cast<double>(a.samples.size()), 1e-6) << "speech, not silence";
}

TEST(AudioDecoder, ResamplesToTheRequestedRate) {
  const DecodedAudio native = decode_audio(fixture("video/grid-bbaf2n.mpg").string());
  const DecodedAudio a = decode_audio(fixture("video/grid-bbaf2n.mpg").string(), 16000);
  EXPECT_EQ(a.sample_rate, 16000);
  EXPECT_NEAR(a.duration_seconds(), native.duration_seconds(), 0.01);
}

void expect_input_error(const std::string& path, const std::string& fragment) {
  try {
    decode_audio(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find(fragment), std::string::npos) << e.what();
  }
}

TEST(AudioDecoder, VideoWithoutAudioNamesTheFile) {
  expect_input_error(fixture("video/signer-720p-9f.mp4").string(), "has no audio stream");
}

TEST(AudioDecoder, TruncatedFilesAreReported) {
  testing::TempDir dir("zsm_media");
  // An mp4 whose index (moov) sits at the end: cut in half, it cannot even be opened.
  {
    const auto bytes = read_bytes(fixture("video/signer-720p-9f.mp4"));
    std::ofstream(dir / "cut.mp4", std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  expect_input_error((dir / "cut.mp4").string(), "truncated or damaged");
  // A wav whose header promises 11 s of samples, cut at 40 %.
  {
    const auto bytes = read_bytes(fixture("audio/jfk.wav"));
    std::ofstream(dir / "cut.wav", std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() * 2 / 5));
  }
  expect_input_error((dir / "cut.wav").string(), "truncated or damaged");
}

// Damaged AAC packets (the first 8 bytes of four in a row zeroed, in an mp4 from the ffmpeg CLI):
// the AAC decoder refuses some with EPERM rather than INVALIDDATA. They are skipped, as the ffmpeg
// CLI skips them, their time is filled with silence, and the rest of the audio keeps its time.
TEST(AudioDecoder, DamagedPacketsAreSkippedWhateverTheDecodersWordForThem) {
  testing::TempDir dir("zsm_media");
  std::string log;
  if (testing::run_command("ffmpeg -version", &log, true) != 0) GTEST_SKIP() << "ffmpeg CLI not installed";
  const std::string path = (dir / "av.mp4").string();
  ASSERT_EQ(testing::run_command("ffmpeg -hide_banner -loglevel error -y -f lavfi -i sine=f=440:d=2 -c:a aac '" + path + "'", &log, true), 0)
      << log;
  const DecodedAudio intact = decode_audio(path);
  const double intact_end = intact.start_seconds + intact.duration_seconds();
  std::string packets;  // "pos,size" of each AAC packet
  ASSERT_EQ(testing::run_command("ffprobe -v error -select_streams a -show_entries packet=pos,size -of csv=p=0 '" + path + "'", &packets), 0);
  std::vector<char> bytes = read_bytes(path);
  std::istringstream rows(packets);
  std::string row;
  for (int i = 0; std::getline(rows, row); ++i) {
    if (i < 40 || i >= 44) continue;
    const std::size_t comma = row.find(',');
    const std::size_t pos = std::stoul(row.substr(0, comma)), size = std::stoul(row.substr(comma + 1));
    ASSERT_LE(pos + size, bytes.size());
    std::fill(bytes.begin() + static_cast<std::ptrdiff_t>(pos), bytes.begin() + static_cast<std::ptrdiff_t>(pos + std::min<std::size_t>(size, 8)),
              '\0');
  }
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  // The lost stretch is silence, so what follows keeps its time: the audio ends where it did.
  const DecodedAudio damaged = decode_audio(path);
  EXPECT_NEAR(damaged.start_seconds + damaged.duration_seconds(), intact_end, 0.5 * 1024 / 44100.0);
  EXPECT_GT(damaged.duration_seconds(), intact.duration_seconds() - 2 * 1024 / 44100.0);
}

// A stream whose timestamps jump (the ffmpeg CLI moving the second second 0.5 s later, in FLAC in
// Matroska, which keeps each block's time): the jump is silence, so the speech after it stays at its
// time against the video. (The ffmpeg CLI's own decode to WAV drops the gap: 2.0 s.)
TEST(AudioDecoder, ATimestampGapIsSilenceSoWhatFollowsKeepsItsTime) {
  testing::TempDir dir("zsm_media");
  std::string log;
  if (testing::run_command("ffmpeg -version", &log, true) != 0) GTEST_SKIP() << "ffmpeg CLI not installed";
  const std::string path = (dir / "gap.mkv").string();
  ASSERT_EQ(testing::run_command("ffmpeg -hide_banner -loglevel error -y -f lavfi -i sine=f=440:d=2 -af "
                                 "\"asetpts='if(gte(T,1),PTS+0.5/TB,PTS)'\" -c:a flac '" + path + "'",
                                 &log, true),
            0)
      << log;
  const DecodedAudio a = decode_audio(path);
  ASSERT_EQ(a.sample_rate, 44100);
  EXPECT_NEAR(a.start_seconds + a.duration_seconds(), 2.5, 0.01);
  const auto at = [&](double t) { return a.samples.at(static_cast<std::size_t>((t - a.start_seconds) * a.sample_rate)); };
  double gap = 0, after = 0;
  for (int i = 0; i < 441; ++i) {
    gap = std::max(gap, static_cast<double>(std::abs(at(1.2 + i / 44100.0))));
    after = std::max(after, static_cast<double>(std::abs(at(1.8 + i / 44100.0))));
  }
  EXPECT_EQ(gap, 0.0);
  EXPECT_GT(after, 0.05);
}

// ffmpeg (and sox) writing a WAV to a pipe cannot go back to fill in its sizes: RIFF and data say
// 0xFFFFFFFF. The samples run to the end of the file, and the last block is short (jfk.wav's
// 352000 bytes are no whole number of the demuxer's 4096-byte blocks): that is not a truncation.
TEST(AudioDecoder, AWavOfUnstatedLengthIsReadToTheEndOfTheFile) {
  testing::TempDir dir("zsm_media");
  auto bytes = read_bytes(fixture("audio/jfk.wav"));
  const unsigned char unknown[4] = {0xff, 0xff, 0xff, 0xff};
  std::memcpy(bytes.data() + 4, unknown, 4);
  std::size_t pos = 12;
  while (pos + 8 <= bytes.size() && std::string(bytes.data() + pos, 4) != "data") pos += 8 + le32(bytes.data() + pos + 4);
  ASSERT_LT(pos + 8, bytes.size());
  std::memcpy(bytes.data() + pos + 4, unknown, 4);
  const auto path = (dir / "piped.wav").string();
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  const DecodedAudio piped = decode_audio(path), original = decode_audio(fixture("audio/jfk.wav").string());
  ASSERT_EQ(piped.samples.size(), original.samples.size());
  EXPECT_EQ(piped.samples, original.samples);
  // A data size of 0 (a writer that never filled it in; the RIFF size may be anything) reads the same.
  bytes = read_bytes(fixture("audio/jfk.wav"));
  std::memset(bytes.data() + pos + 4, 0, 4);
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  EXPECT_EQ(decode_audio(path).samples, original.samples);
  // Only both sizes unknown say so: an exact data size cut short is still a truncation.
  bytes = read_bytes(fixture("audio/jfk.wav"));
  std::memcpy(bytes.data() + 4, unknown, 4);
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() * 2 / 5));
  expect_input_error(path, "truncated or damaged");
}

// A float WAV can hold NaN or infinity, which would make every feature over it NaN.
TEST(AudioDecoder, ASampleThatIsNotANumberIsRefusedWithItsTime) {
  testing::TempDir dir("zsm_media");
  const std::uint32_t rate = 16000, n = rate;  // 1 s, mono, 32-bit float
  std::vector<float> samples(n);
  for (std::uint32_t i = 0; i < n; ++i) samples[i] = 0.5f * static_cast<float>(std::sin(0.05 * i));
  samples[rate / 2] = std::nanf("");
  const auto put32 = [](std::string& s, std::uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); };
  const auto put16 = [](std::string& s, std::uint16_t v) { s.append(reinterpret_cast<const char*>(&v), 2); };
  std::string wav = "RIFF";
  put32(wav, 36 + n * 4);
  wav += "WAVEfmt ";
  put32(wav, 16);
  put16(wav, 3);  // WAVE_FORMAT_IEEE_FLOAT, as torchaudio writes float tensors
  put16(wav, 1);
  put32(wav, rate);
  put32(wav, rate * 4);
  put16(wav, 4);
  put16(wav, 32);
  wav += "data";
  put32(wav, n * 4);
  wav.append(reinterpret_cast<const char*>(samples.data()), n * 4);
  const auto path = (dir / "nan.wav").string();
  std::ofstream(path, std::ios::binary) << wav;
  expect_input_error(path, "has a sample that is not a number (NaN or infinity) at 0.500 s");
  samples[rate / 2] = 0.0f;  // the same file without it decodes
  std::memcpy(wav.data() + 44 + (rate / 2) * 4, &samples[rate / 2], 4);
  std::ofstream(path, std::ios::binary) << wav;
  EXPECT_EQ(decode_audio(path).samples.size(), n);
}

TEST(AudioDecoder, UnknownCodecNamesTheFile) {
  testing::TempDir dir("zsm_media");
  // A RIFF/WAVE header whose format tag 0x1234 no FFmpeg decoder handles, then 4 KiB of data.
  const unsigned char header[] = {'R', 'I', 'F', 'F', 0x24, 0x10, 0, 0, 'W', 'A', 'V', 'E', 'f', 'm', 't', ' ',
                                  16, 0, 0, 0, 0x34, 0x12, 1, 0, 0x80, 0x3e, 0, 0, 0, 0x7d, 0, 0,
                                  2, 0, 16, 0, 'd', 'a', 't', 'a', 0, 0x10, 0, 0};
  {
    std::ofstream out(dir / "odd.wav", std::ios::binary);
    out.write(reinterpret_cast<const char*>(header), sizeof header);
    const std::vector<char> data(4096, 1);
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
  }
  expect_input_error((dir / "odd.wav").string(), "is not supported by this FFmpeg build");
}

TEST(AudioDecoder, NonMediaAndMissingFiles) {
  testing::TempDir dir("zsm_media");
  std::ofstream(dir / "notes.mp4") << "these are notes, not a video\n";
  expect_input_error((dir / "notes.mp4").string(), "not a media file");
  expect_input_error((dir / "missing.wav").string(), "does not exist");
}

}  // namespace
}  // namespace zsm
