#include "media/audio_decoder.h"

#include "media/audio_reader.h"

namespace zsm {

DecodedAudio decode_audio(const std::string& path, int target_rate) {
  AudioReader reader(path, target_rate);
  DecodedAudio result;
  result.sample_rate = reader.sample_rate();
  result.start_seconds = reader.start_seconds();
  while (reader.read(result.samples)) {
  }
  return result;
}

}  // namespace zsm
