#pragma once
// How a video's stored frames become the picture players show: the axis-aligned part of its
// display matrix (libavutil/display.h: a point (x, y) of the stored frame shows at
// (a x + c y, b x + d y), with a, b, c, d the matrix's entries 0, 1, 3 and 4). Quarter turns and
// mirrors, which is what phones and editors write; any other angle is no FrameOrientation.
#include <cstdint>
#include <optional>
#include <string>

namespace zsm {

struct FrameOrientation {
  bool transpose = false;  // first swap x and y (every quarter turn has one)
  bool flip_x = false;     // then mirror left-right
  bool flip_y = false;     // then mirror top-bottom
  bool identity() const { return !transpose && !flip_x && !flip_y; }
  bool mirrored() const { return transpose != (flip_x != flip_y); }  // a reflection, not a turn
};

// The orientation of a display matrix (9 values, 16.16 fixed point as FFmpeg stores them);
// nullopt when it is not a quarter turn or a mirror (a 45-degree rotation, which the ffmpeg CLI
// turns with its rotate filter, corners filled; a zero matrix). For the turns and for mirrors after
// a turn of 90 or 270 degrees it matches the ffmpeg CLI's autorotation (transpose, hflip, vflip
// filters); the CLI leaves a pure top-bottom mirror out, which this applies.
std::optional<FrameOrientation> orientation_of_display_matrix(const std::int32_t* matrix);

// In words, for messages: "a 90-degree counterclockwise turn", "a left-right mirror", ...
std::string describe(const FrameOrientation& o);

}  // namespace zsm
