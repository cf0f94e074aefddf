#pragma once
// What a rendered frame holds and where: the panels (one for every track side by side, or one for
// all tracks overlaid), how pose pixels map to each panel's pixels, each track's colour and joints,
// and the legend and annotation strip. Computed once per render from the tracks; plain data that
// the drawing kernel (render/overlay_drawing.h) reads for every frame.
#include <cstddef>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "render/pose_track.h"
#include "render/skeleton_drawing.h"

namespace zsm {

enum class RenderLayout { kOverlay, kSideBySide };
enum class PoseFit {
  kIdentity,  // image pixel = pose pixel (drawing over the source video, or a canvas of its size)
  kBox,       // the tracks' joint bounding box (all frames, all tracks) scaled uniformly to fill the
              // panel less a margin (5 % of each side, the annotation strip kept clear), centred;
              // one mapping for every panel, so that side-by-side tracks compare in size
  kBoxPerPanel,  // the same, each panel fitted to its own tracks: side-by-side tracks of different
                 // recordings (a study's triplet, whose Reference is another video's, of another size)
};

struct OverlayPlanOptions {
  RenderLayout layout = RenderLayout::kOverlay;
  cv::Size panel{1280, 720};  // the source video's size, or the canvas' (even)
  PoseFit fit = PoseFit::kIdentity;
  bool fingers = false;       // draw the 40 finger joints where a track has them
  // Blind (perceptual studies): every track in the first track's colour, the legend and the strip
  // show the labels only (no speaker, style or checkpoint that would tell which track is which).
  bool blind = false;
};

struct PlannedTrack {
  const PoseTrack* track = nullptr;
  SkeletonDrawStyle style;   // colour, widths, joints, and the pose-to-panel mapping
  cv::Scalar colour;         // the track's colour (BGR)
  std::size_t panel = 0;
};

struct PlannedPanel {
  cv::Rect area;                     // in the output frame
  std::vector<std::size_t> tracks;   // indices into OverlayPlan::tracks
  cv::Rect legend;                   // in panel coordinates (even-aligned)
  cv::Rect strip;                    // the annotation strip, in panel coordinates (even-aligned)
  std::string strip_text;            // speaker, style, checkpoint of its tracks; the time is prefixed per frame
};

struct OverlayPlan {
  cv::Size frame;                    // the output frame: panel size, or N panels wide
  std::vector<PlannedTrack> tracks;
  std::vector<PlannedPanel> panels;
  double font_scale = 0.5;
  int line_height = 20;              // of a legend or strip line, pixels
  int pad = 4;                       // space around the legend's and the strip's text, pixels
  std::size_t box_outliers = 0;      // PoseFit::kBox: joint positions left out of the fit (fit_box)
};

// The colour of track i (BGR): magenta, cyan, yellow, green, orange, blue, then around again.
cv::Scalar track_colour(std::size_t i);

// The joints a track draws: the neck and the model's joints (pose/pats_skeleton.h
// default_model_joints), plus the finger joints when `fingers`; only those the track has.
std::vector<int> track_joints(const PoseTrack& track, bool fingers);

// Scale and offset that fit the joints' bounding box over every frame of `tracks` into `target`
// (kept aspect ratio, centred); identity when no joint is known. A joint position more than three
// figure sizes from its track's median position (in x or in y; the size is the median frame's span,
// or the central 80 % of the positions when that is larger) is no pose and is left out of the box,
// so that one wild value (a 1e5 in a file) does not shrink the figure to a dot, while a gesture,
// which reaches about one size out, stays in; so is a position beyond kNoPicturePixels, which in
// every frame would be the span itself. `left_out` gets their count.
void fit_box(const std::vector<const PoseTrack*>& tracks, const std::vector<std::vector<int>>& joints,
             const cv::Rect& target, double& scale, cv::Point2d& offset, std::size_t* left_out = nullptr);

// Throws std::invalid_argument on an empty track list or an odd panel size.
OverlayPlan make_overlay_plan(const std::vector<PoseTrack>& tracks, const OverlayPlanOptions& options);

}  // namespace zsm
