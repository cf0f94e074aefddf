#pragma once
// A video with a stretch of damaged bytes inside its data, as a bad copy or a failing disk leaves
// one: made with the ffmpeg CLI (4 s of testsrc, 320x240 at 25 fps, H.264 with a keyframe every 10
// frames: 100 packets), then bytes of its video data overwritten by a fixed pseudo-random stream,
// so every run damages the same packets: 6000 bytes a third of the way in (kMiddle), or 3000 bytes
// from the first packet on (kStart: the first keyframe, so the video's first second decodes to
// nothing). Their timestamps survive; they decode to nothing.
#include <cstddef>
#include <optional>
#include <string>

namespace zsm::testing {

enum class Damage { kMiddle, kStart };

struct DamagedVideo {
  std::size_t packets = 0, decoded_frames = 0;  // as ffprobe -count_packets / -count_frames reads them
};

// Writes the video to `path`; nullopt when the ffmpeg or ffprobe CLI is not installed (the caller
// skips). Fails the test (ADD_FAILURE) and returns nullopt when the CLI runs but gives no video.
std::optional<DamagedVideo> write_damaged_video(const std::string& path, Damage where = Damage::kMiddle);

}  // namespace zsm::testing
