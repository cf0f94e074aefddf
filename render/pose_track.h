#pragma once
// One pose track to render: a PATS-layout interval file (a catalog interval, a raw-ingest output or
// a synthesized file) read into absolute pixel positions, with the root attributes an annotation
// shows. Every file this project writes has pose/data (joint 0 the neck's absolute pixel position,
// the others relative to it; docs/pats-format.md); a file with only pose/normalize is read from that
// (same convention, shoulder width 167).
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "pose/pats_skeleton.h"
#include "core/array2d.h"

namespace zsm {

struct PoseTrack {
  std::string path;
  std::string label;           // legend text: --label, else "<speaker> in <style>" (a transfer), the speaker, or the file name
  std::string pose_key;        // "pose/data" or "pose/normalize"
  Array2D<double> absolute;    // (T, 104) absolute pixels; NaN where the joint is missing
  std::array<bool, kPatsSkeletonJoints> present{};  // joint has a position in at least one frame
  // Per frame, how many joint positions (x, y pairs) of the file's pose are NaN or infinite: drawn
  // as missing, which PATS itself never means so (it stores a missing joint as (0, 0)).
  std::vector<std::size_t> non_finite_positions;
  // Root attributes (`synthesize`: source_speaker, style_spec, checkpoint, source_interval), empty
  // when the file does not have them. speaker falls back to the folder name when the file lies in
  // processed/<speaker>/.
  std::string speaker, style_spec, checkpoint_hash, source_interval;

  std::size_t frames() const { return absolute.rows; }
  double seconds() const;  // frames / 15
};

// (T, 104) PATS pose/data -> absolute positions: neck + relative for joints 1..51, the neck as is.
// A joint is missing (NaN) when its value is not finite, or when it lies exactly on the neck
// (relative (0, 0): how raw ingest and the synthesizer store joints they do not know), and every
// joint of a frame whose neck is exactly (0, 0) or not finite is missing.
Array2D<double> absolute_pats_pose(const Array2D<double>& relative);

// Reads `path`. Throws InputError naming the file: not an HDF5 file, no pose/data nor
// pose/normalize, a pose of the wrong width, no frame at all.
PoseTrack load_pose_track(const std::string& path, const std::string& label = "");

}  // namespace zsm
