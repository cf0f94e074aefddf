#include "model/lstm_last_hidden.h"

#include "model/lstm_cell_kernels.h"

namespace zsm {
namespace {

using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

constexpr std::size_t kSavedPerLayer = 5;  // layer input X (T, B, I), gates G (T, B, 4H), C, tanh(C), H (T, B, H)

float* at(const torch::Tensor& sequence, int64_t t) { return sequence.select(0, t).data_ptr<float>(); }

class LstmLastHidden : public torch::autograd::Function<LstmLastHidden> {
 public:
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& input, torch::TensorList weights) {
    TORCH_CHECK(input.dim() == 3 && input.size(1) > 0 && input.scalar_type() == torch::kFloat && input.is_cpu(),
                "lstm_last_hidden: input must be (B, T >= 1, I) float32 on the CPU");
    TORCH_CHECK(!weights.empty() && weights.size() % 4 == 0, "lstm_last_hidden: 4 weights per layer");
    for (const auto& w : weights)
      TORCH_CHECK(w.is_cpu() && w.scalar_type() == torch::kFloat, "lstm_last_hidden: weights must be float32 on the CPU");
    auto x = input.transpose(0, 1).contiguous();  // time-major: each step's rows are contiguous
    const int64_t steps = x.size(0), batch = x.size(1);
    variable_list saved;
    for (std::size_t l = 0; l < weights.size(); l += 4) {
      const auto &w_ih = weights[l], &w_hh = weights[l + 1], &b_ih = weights[l + 2], &b_hh = weights[l + 3];
      const int64_t hidden = w_hh.size(1);
      TORCH_CHECK(w_ih.size(0) == 4 * hidden && w_ih.size(1) == x.size(2) && w_hh.size(0) == 4 * hidden,
                  "lstm_last_hidden: weight shapes do not match the input");
      // Every step's input term at once, then per step the recurrent term and the cell.
      auto gates = torch::addmm(b_ih + b_hh, x.reshape({steps * batch, x.size(2)}), w_ih.t()).view({steps, batch, 4 * hidden});
      auto c = torch::empty({steps, batch, hidden}, x.options());
      auto tanh_c = torch::empty_like(c), h = torch::empty_like(c);
      for (int64_t t = 0; t < steps; ++t) {
        auto g = gates.select(0, t);
        if (t > 0) g.addmm_(h.select(0, t - 1), w_hh.t());
        g.narrow(1, 0, 2 * hidden).sigmoid_();
        g.narrow(1, 2 * hidden, hidden).tanh_();
        g.narrow(1, 3 * hidden, hidden).sigmoid_();
        lstm_cell_state(g.data_ptr<float>(), t > 0 ? at(c, t - 1) : nullptr, static_cast<std::size_t>(batch),
                        static_cast<std::size_t>(hidden), at(c, t));
        auto tc = tanh_c.select(0, t), ht = h.select(0, t);
        at::tanh_out(tc, c.select(0, t));
        at::mul_out(ht, g.narrow(1, 3 * hidden, hidden), tc);
      }
      saved.insert(saved.end(), {x, gates, c, tanh_c, h});
      x = h;
    }
    saved.insert(saved.end(), weights.begin(), weights.end());
    ctx->save_for_backward(saved);
    return x.select(0, steps - 1).clone();
  }

  static variable_list backward(AutogradContext* ctx, variable_list grad_outputs) {
    // The products below write into buffers, which records no graph: no second derivative.
    TORCH_CHECK(!torch::GradMode::is_enabled(), "lstm_last_hidden: no double backward (create_graph)");
    const variable_list saved = ctx->get_saved_variables();
    const std::size_t layers = saved.size() / (kSavedPerLayer + 4);
    const auto weight = [&](std::size_t l, std::size_t k) { return saved[layers * kSavedPerLayer + 4 * l + k]; };
    const auto d_last = grad_outputs[0].defined() ? grad_outputs[0].contiguous()
                                                  : torch::zeros({saved[0].size(1), weight(layers - 1, 1).size(1)}, saved[0].options());
    variable_list grads(1 + 4 * layers);
    torch::Tensor d_out;  // (T, B, H): the gradient on the layer's outputs from the layer above; none for the top
    for (std::size_t l = layers; l-- > 0;) {
      const auto &x = saved[kSavedPerLayer * l], &gates = saved[kSavedPerLayer * l + 1], &c = saved[kSavedPerLayer * l + 2],
                 &tanh_c = saved[kSavedPerLayer * l + 3], &h = saved[kSavedPerLayer * l + 4];
      const auto w_ih = weight(l, 0), w_hh = weight(l, 1);
      const int64_t steps = x.size(0), batch = x.size(1), hidden = w_hh.size(1);
      auto d_preact = torch::empty_like(gates);
      auto dc = torch::zeros({batch, hidden}, x.options());
      auto dh_next = torch::empty({batch, hidden}, x.options());
      for (int64_t t = steps - 1; t >= 0; --t) {
        const float* dh_out = d_out.defined() ? at(d_out, t) : (t == steps - 1 ? d_last.data_ptr<float>() : nullptr);
        lstm_cell_backward(at(gates, t), t > 0 ? at(c, t - 1) : nullptr, at(tanh_c, t), dh_out,
                           t == steps - 1 ? nullptr : dh_next.data_ptr<float>(), static_cast<std::size_t>(batch),
                           static_cast<std::size_t>(hidden), dc.data_ptr<float>(), at(d_preact, t));
        if (t > 0) at::mm_out(dh_next, d_preact.select(0, t), w_hh);
      }
      const auto d_flat = d_preact.view({steps * batch, 4 * hidden});
      grads[1 + 4 * l] = d_flat.t().mm(x.reshape({steps * batch, x.size(2)}));
      grads[2 + 4 * l] = steps > 1 ? d_preact.narrow(0, 1, steps - 1)
                                         .reshape({(steps - 1) * batch, 4 * hidden})
                                         .t()
                                         .mm(h.narrow(0, 0, steps - 1).reshape({(steps - 1) * batch, hidden}))
                                   : torch::zeros_like(w_hh);
      grads[3 + 4 * l] = d_flat.sum(0);
      grads[4 + 4 * l] = grads[3 + 4 * l].clone();
      if (l > 0 || ctx->needs_input_grad(0)) d_out = d_flat.mm(w_ih).view({steps, batch, x.size(2)});
    }
    if (ctx->needs_input_grad(0)) grads[0] = d_out.transpose(0, 1);
    return grads;
  }
};

}  // namespace

torch::Tensor lstm_last_hidden(const torch::Tensor& input, const std::vector<torch::Tensor>& weights) {
  return LstmLastHidden::apply(input, torch::TensorList(weights));
}

bool lstm_last_hidden_fits(const torch::nn::LSTM& lstm, const torch::Tensor& input) {
  const auto& o = lstm->options;
  if (!o.batch_first() || o.bidirectional() || !o.bias() || o.proj_size() != 0 || (o.dropout() > 0 && lstm->is_training())) return false;
  if (!input.is_cpu() || input.scalar_type() != torch::kFloat) return false;
  for (const auto& w : lstm->all_weights())
    if (!w.is_cpu() || w.scalar_type() != torch::kFloat) return false;
  return true;
}

}  // namespace zsm
