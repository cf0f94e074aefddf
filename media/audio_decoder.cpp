#include "media/audio_decoder.h"

#include "core/error.h"
#include "media/audio_reader.h"
#include "media/video_decoder.h"

namespace zsm {

namespace {

DecodedAudio read_all(AudioReader& reader) {
  DecodedAudio result;
  result.sample_rate = reader.sample_rate();
  result.start_seconds = reader.start_seconds();
  while (reader.read(result.samples)) {
  }
  return result;
}

}  // namespace

DecodedAudio decode_audio(const std::string& path, int target_rate) {
  AudioReader reader(path, target_rate);
  return read_all(reader);
}

DecodedAudio decode_audio_and_video_start(const std::string& path, VideoStart& video) {
  AudioReader reader(path, 0, /*watch_video=*/true);
  DecodedAudio result = read_all(reader);
  const AudioReader::VideoPackets packets = reader.video_packets();
  video = {};
  if (!packets.has_stream) return result;
  if (packets.all_timed) {
    video.first_seconds = packets.first_seconds;
    video.duration_seconds = packets.duration_seconds;
    return result;
  }
  // Packets without times: the decoder's first frame says when the video starts.
  try {
    VideoDecoderOptions o;
    o.threads = 1;
    o.convert_to_bgr = false;
    VideoDecoder decoder(path, o);
    VideoFrame f;
    if (decoder.next(f)) video.first_seconds = f.pts_seconds;
    video.duration_seconds = decoder.duration_seconds();
  } catch (const InputError&) {
    video = {};
  }
  return result;
}

}  // namespace zsm
