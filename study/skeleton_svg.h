#pragma once
// One frame of a PATS skeleton as an SVG picture with its joints named, for the study's training
// page (what the stick figure's lines are: neck, shoulders, arms, head).
#include <string>
#include <vector>

namespace zsm {

// `frame`: one row of absolute pixel positions (104 values: x of the 52 joints, then y; NaN where
// missing); `joints`: the joints to draw (bones to their parent when both are drawn). The picture is
// fitted into width x height. Throws std::invalid_argument for a frame of the wrong size.
std::string skeleton_svg(const std::vector<double>& frame, const std::vector<int>& joints, int width = 360, int height = 300);

}  // namespace zsm
