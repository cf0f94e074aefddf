#pragma once
// Pose accuracy against ground truth, as Mix-StAGE computes it (Ahuja et al. 2020; its
// src/evaluation/metrics.py, classes L1 and PCK), on (T, 2J) arrays in pose/normalize pixel units
// (eval/pose_layout.h).
// - L1: the mean absolute difference over frames, evaluated joints and both coordinates
//   (torch's l1_loss over the masked joints; Mix-StAGE masks the neck, nose and eyes).
// - PCK at alpha: per frame, a joint is correct when its Euclidean distance to the truth is
//   strictly below alpha times the larger side (width or height) of the ground-truth pose's
//   bounding box in that frame, the box taken over ALL joints of the array (Mix-StAGE takes it
//   before masking); PCK is the share of correct (frame, evaluated joint) cases.
// - pck: the mean of PCK at 0.1 and at 0.2 (the paper's "averaged over alpha = 0.1 and 0.2").
#include <cstddef>
#include <vector>

#include "core/array2d.h"

namespace zsm {

// `evaluated`: joint positions (0..J-1) that count, e.g. joint_positions_except(joints, {0, 7, 8, 9}).
// Both arrays (T, 2J) with the same shape, else Error. 0 frames or no joint: NaN.
double pose_l1(const Array2D<double>& predicted, const Array2D<double>& truth, const std::vector<std::size_t>& evaluated);
double pose_pck(const Array2D<double>& predicted, const Array2D<double>& truth, const std::vector<std::size_t>& evaluated,
                double alpha);

struct PoseAccuracy {
  double l1 = 0;
  double pck_01 = 0;  // alpha 0.1
  double pck_02 = 0;  // alpha 0.2
  double pck = 0;     // (pck_01 + pck_02) / 2
};
PoseAccuracy pose_accuracy(const Array2D<double>& predicted, const Array2D<double>& truth,
                           const std::vector<std::size_t>& evaluated);

}  // namespace zsm
