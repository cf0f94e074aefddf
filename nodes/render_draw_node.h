#pragma once
// The render graph's drawing node (runs in parallel on many frames): composes a source frame into
// the output frame's panels and draws every track's pose frame covering the frame's time, the
// legend and the annotation strip (render/overlay_drawing.h).
#include "nodes/render_frame.h"
#include "render/overlay_plan.h"

namespace zsm {

class RenderDrawNode {
 public:
  explicit RenderDrawNode(const OverlayPlan& plan) : plan_(&plan) {}
  RenderFrame operator()(RenderFrame frame) const;

 private:
  const OverlayPlan* plan_;
};

}  // namespace zsm
