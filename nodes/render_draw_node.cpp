#include "nodes/render_draw_node.h"

#include "nodes/render_frame_source.h"
#include "render/overlay_drawing.h"

namespace zsm {

RenderFrame RenderDrawNode::operator()(RenderFrame frame) const {
  const std::ptrdiff_t k = pose_frame_at(frame.pose_time);
  std::vector<std::ptrdiff_t> pose_frames;
  for (const auto& t : plan_->tracks)
    pose_frames.push_back(k >= 0 && static_cast<std::size_t>(k) < t.track->frames() ? k : -1);
  frame.image = compose_panels(frame.image, *plan_);
  draw_overlay(frame.image, *plan_, pose_frames, frame.pts);
  return frame;
}

}  // namespace zsm
