#pragma once
// The presentation times of a video's frames without decoding them: the demuxer's packet
// timestamps, sorted (B-frames come out of order), relative to the container's start as
// VideoDecoder reports them. Much faster than decoding when only the clock is needed (aligning
// pose frames, checking frame rates). Falls back to decoding (VideoDecoder, decode only) when the
// container leaves some packets without a timestamp (MPEG-PS, raw streams).
#include <string>
#include <vector>

namespace zsm {

// Throws zsm::InputError naming the file, as VideoDecoder does.
std::vector<double> video_frame_times(const std::string& path);

}  // namespace zsm
