#include "render/pose_track.h"

#include <cmath>
#include <filesystem>
#include <limits>

#include "core/error.h"
#include "storage/pats_h5.h"
#include "core/pats_interval.h"

namespace zsm {

double PoseTrack::seconds() const { return static_cast<double>(frames()) / kPatsFps; }

Array2D<double> absolute_pats_pose(const Array2D<double>& rel) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Array2D<double> out(rel.rows, rel.cols, kNaN);
  for (std::size_t t = 0; t < rel.rows; ++t) {
    const double* r = rel.row(t);
    double* o = out.row(t);
    const double nx = r[pats_x_column(0)], ny = r[pats_y_column(0)];
    if (!std::isfinite(nx) || !std::isfinite(ny) || (nx == 0 && ny == 0)) continue;
    o[pats_x_column(0)] = nx;
    o[pats_y_column(0)] = ny;
    for (int j = 1; j < kPatsSkeletonJoints; ++j) {
      const double dx = r[pats_x_column(j)], dy = r[pats_y_column(j)];
      if (!std::isfinite(dx) || !std::isfinite(dy) || (dx == 0 && dy == 0)) continue;
      o[pats_x_column(j)] = nx + dx;
      o[pats_y_column(j)] = ny + dy;
    }
  }
  return out;
}

PoseTrack load_pose_track(const std::string& path, const std::string& label) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) throw InputError(path, "does not exist");
  std::vector<std::string> missing;
  PatsInterval iv = read_pats_interval(path, {pats_key::kPoseData, pats_key::kPoseNormalize}, &missing);
  PoseTrack track;
  track.path = path;
  const Array2D<double>* pose = nullptr;
  if (iv.pose_data) {
    pose = &*iv.pose_data;
    track.pose_key = pats_key::kPoseData;
  } else if (iv.pose_normalize) {
    pose = &*iv.pose_normalize;
    track.pose_key = pats_key::kPoseNormalize;
  } else {
    throw InputError(path, "has neither pose/data nor pose/normalize: not a PATS-layout pose file");
  }
  if (pose->cols != static_cast<std::size_t>(kPatsPoseColumns))
    throw InputError(path, track.pose_key + " has " + std::to_string(pose->cols) + " columns, expected " +
                               std::to_string(kPatsPoseColumns) + " (52 joints: all x, then all y)");
  if (pose->rows == 0) throw InputError(path, track.pose_key + " has no frame");
  track.absolute = absolute_pats_pose(*pose);
  track.non_finite_positions.assign(pose->rows, 0);
  for (std::size_t t = 0; t < pose->rows; ++t)
    for (int j = 0; j < kPatsSkeletonJoints; ++j) {
      track.non_finite_positions[t] += !std::isfinite(pose->at(t, pats_x_column(j))) || !std::isfinite(pose->at(t, pats_y_column(j)));
      if (std::isfinite(track.absolute.at(t, pats_x_column(j)))) track.present[static_cast<std::size_t>(j)] = true;
    }

  auto attr = [&](const char* key) {
    const auto it = iv.attributes.find(key);
    return it == iv.attributes.end() ? std::string() : it->second;
  };
  // `synthesize` writes source_speaker, style_spec, checkpoint (the content hash) and
  // source_interval (nodes/synthesized_interval.h); other writers may say speaker.
  track.speaker = attr("source_speaker");
  if (track.speaker.empty()) track.speaker = attr("speaker");
  track.style_spec = attr("style_spec");
  track.checkpoint_hash = attr("checkpoint");
  if (track.checkpoint_hash.empty()) track.checkpoint_hash = attr("checkpoint_hash");
  track.source_interval = attr("source_interval");
  const fs::path p(path);
  if (track.speaker.empty() && p.parent_path().parent_path().filename() == "processed")
    track.speaker = p.parent_path().filename().string();
  // A transfer is its source speaker's speech in another style: "oliver in seth", so that it and the
  // source's own track (labelled "oliver") read apart in a legend.
  std::string own = !track.speaker.empty() ? track.speaker : p.stem().string();
  if (!track.style_spec.empty() && !track.speaker.empty()) own += " in " + track.style_spec;
  track.label = !label.empty() ? label : own;
  return track;
}

}  // namespace zsm
