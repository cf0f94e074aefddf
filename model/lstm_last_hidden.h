#pragma once
// INTERNAL (includes torch): the style encoder's pose LSTM, read where it is used: the last layer's
// hidden state after the last frame. Computes exactly what torch::nn::LSTM computes (PyTorch's
// equations, gates i, f, g, o, zero initial state, no dropout between layers; tested against it),
// with a hand-written backward: one matrix product per step each way, the weight gradients of all
// steps in one product per layer, and each step's element-wise arithmetic in one pass
// (model/lstm_cell_kernels.h). libtorch's CPU LSTM records some twenty autograd nodes per step and
// layer and multiplies the weight gradients step by step: with it the style encoder's forward and
// backward took 46 ms of a 193 ms training step of the `cpu` config, with this 30 ms
// (model/README.md "Training time").
#include <torch/torch.h>

#include <vector>

namespace zsm {

// `input` (B, T, I) float32 on the CPU, T >= 1; `weights` as torch::nn::LSTM::all_weights() gives
// them for a unidirectional LSTM with biases: per layer w_ih (4H, I_l), w_hh (4H, H), b_ih (4H),
// b_hh (4H). Returns (B, H). Differentiable (first order) in the input and every weight.
torch::Tensor lstm_last_hidden(const torch::Tensor& input, const std::vector<torch::Tensor>& weights);

// Whether lstm_last_hidden computes what `lstm` does for `input`: CPU float32, batch first,
// unidirectional, with biases, no projection, no dropout between layers while training. Otherwise
// the caller runs `lstm`.
bool lstm_last_hidden_fits(const torch::nn::LSTM& lstm, const torch::Tensor& input);

}  // namespace zsm
