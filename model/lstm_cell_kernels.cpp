#include "model/lstm_cell_kernels.h"

namespace zsm {

void lstm_cell_state(const float* gates, const float* c_prev, std::size_t batch, std::size_t hidden, float* c) {
  for (std::size_t b = 0; b < batch; ++b) {
    const float* i = gates + b * 4 * hidden;
    const float* f = i + hidden;
    const float* g = f + hidden;
    float* cb = c + b * hidden;
    const float* cp = c_prev ? c_prev + b * hidden : nullptr;
    for (std::size_t j = 0; j < hidden; ++j) cb[j] = (cp ? f[j] * cp[j] : 0.0f) + i[j] * g[j];
  }
}

void lstm_cell_backward(const float* gates, const float* c_prev, const float* tanh_c, const float* dh_out, const float* dh_next,
                        std::size_t batch, std::size_t hidden, float* dc, float* d_preact) {
  for (std::size_t b = 0; b < batch; ++b) {
    const std::size_t row = b * hidden;
    const float* i = gates + 4 * row;
    const float* f = i + hidden;
    const float* g = f + hidden;
    const float* o = g + hidden;
    float* di = d_preact + 4 * row;
    float* df = di + hidden;
    float* dg = df + hidden;
    float* d_o = dg + hidden;
    for (std::size_t j = 0; j < hidden; ++j) {
      const float dh = (dh_out ? dh_out[row + j] : 0.0f) + (dh_next ? dh_next[row + j] : 0.0f);
      const float tc = tanh_c[row + j];
      const float dcj = dc[row + j] + dh * o[j] * (1.0f - tc * tc);
      const float cp = c_prev ? c_prev[row + j] : 0.0f;
      d_o[j] = dh * tc * o[j] * (1.0f - o[j]);
      di[j] = dcj * g[j] * i[j] * (1.0f - i[j]);
      df[j] = dcj * cp * f[j] * (1.0f - f[j]);
      dg[j] = dcj * i[j] * (1.0f - g[j] * g[j]);
      dc[row + j] = dcj * f[j];
    }
  }
}

}  // namespace zsm
