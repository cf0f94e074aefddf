#pragma once
// The arithmetic of one LSTM time step on plain buffers, for model/lstm_last_hidden (no torch
// headers). Rows of `batch` cells; a row of gates holds 4 x hidden values in PyTorch's order
// i, f, g, o, already activated: i, f and o through the sigmoid, g through tanh.
#include <cstddef>

namespace zsm {

// c = f * c_prev + i * g. `c_prev` null: the zero initial state.
void lstm_cell_state(const float* gates, const float* c_prev, std::size_t batch, std::size_t hidden, float* c);

// One step back through h = o * tanh(c), c = f * c_prev + i * g and the gate activations.
// `dh_out`: the loss' gradient on this step's h from outside the recurrence (null: none);
// `dh_next`: on this step's h from the next step (null: none, the last step). `dc` holds the
// gradient on this step's c from the next step (zeros at the last step) and gets the one on c_prev.
// `d_preact` gets the gradient on the gates before their activations (batch x 4 hidden).
void lstm_cell_backward(const float* gates, const float* c_prev, const float* tanh_c, const float* dh_out, const float* dh_next,
                        std::size_t batch, std::size_t hidden, float* dc, float* d_preact);

}  // namespace zsm
