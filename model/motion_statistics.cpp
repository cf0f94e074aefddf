#include "model/motion_statistics.h"

#include <cstdint>
#include <vector>

namespace zsm {

torch::Tensor frame_differences(const torch::Tensor& x) { return x.narrow(1, 1, x.size(1) - 1) - x.narrow(1, 0, x.size(1) - 1); }

torch::Tensor motion_per_segment(const torch::Tensor& poses, int orders, int lags) {
  std::vector<torch::Tensor> magnitudes;
  torch::Tensor d = poses;
  for (int k = 0; k < orders; ++k) {
    d = frame_differences(d);
    magnitudes.push_back(d.abs().mean(1));
  }
  const std::int64_t T = poses.size(1);
  for (int l = 1; l <= lags; ++l) {
    const std::int64_t k = std::int64_t{1} << l;
    magnitudes.push_back((poses.narrow(1, k, T - k) - poses.narrow(1, 0, T - k)).abs().mean(1) / static_cast<double>(k));
  }
  return torch::cat(magnitudes, 1);
}

}  // namespace zsm
