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

// The presentation times of the frames the decoder gives, decoding every one (no pixel
// converted): a damaged stretch whose packets do not decode gives no frame, as for the tools
// that number frames by decoding (OpenPose, the ffmpeg CLI). Slower than the packets' times.
std::vector<double> decoded_video_frame_times(const std::string& path);

// What raw ingest needs of a video when its poses come from OpenPose JSON, from one demux pass and
// no pixel: the frame times above, the stream's nominal rate and the size of the picture players
// show, on which keypoint tools that read video through OpenCV (4.5 and later) or the ffmpeg CLI
// find the poses.
struct VideoClock {
  std::vector<double> frame_times;  // presentation times, sorted, as video_frame_times gives them
  double nominal_fps = 0;           // as VideoDecoder::nominal_fps; 0 if unknown
  int rotation_degrees = 0;         // as VideoDecoder::rotation_degrees
  int width = 0, height = 0;        // as shown: the stored size, swapped by a quarter turn (media/frame_orientation.h)
};
VideoClock read_video_clock(const std::string& path);

}  // namespace zsm
