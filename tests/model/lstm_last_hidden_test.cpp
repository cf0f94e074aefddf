// model/lstm_last_hidden against torch::nn::LSTM, the computation it replaces: the same last hidden
// state and the same gradients on the input and every weight.
#include "model/lstm_last_hidden.h"

#include <gtest/gtest.h>

#include <torch/torch.h>

#include <sstream>
#include <string>

namespace zsm {
namespace {

struct Case {
  int64_t batch, steps, input, hidden, layers;
};

void expect_close(const torch::Tensor& got, const torch::Tensor& want, const std::string& what) {
  ASSERT_EQ(got.sizes(), want.sizes()) << what;
  const double scale = std::max(1.0, want.abs().max().item<double>());
  EXPECT_LT((got - want).abs().max().item<double>(), 2e-5 * scale) << what;
}

TEST(LstmLastHidden, GivesTorchsLstmLastHiddenStateAndItsGradients) {
  torch::manual_seed(7);
  for (const Case k : {Case{3, 7, 5, 4, 2}, Case{1, 1, 3, 6, 1}, Case{4, 2, 2, 3, 3}, Case{5, 20, 22, 16, 2}}) {
    std::ostringstream label;
    label << "B" << k.batch << " T" << k.steps << " L" << k.layers;
    const std::string name = label.str();
    torch::nn::LSTM lstm(torch::nn::LSTMOptions(k.input, k.hidden).num_layers(k.layers).batch_first(true));
    // Weights away from PyTorch's small default, so that the gates saturate in places.
    {
      torch::NoGradGuard no_grad;
      for (auto& w : lstm->all_weights()) w.uniform_(-1.2, 1.2);
    }
    const auto x = torch::randn({k.batch, k.steps, k.input}) * 2;
    const auto upstream = torch::randn({k.batch, k.hidden});  // a loss' gradient on the result

    auto x_ref = x.clone().requires_grad_(true);
    const auto want = std::get<0>(std::get<1>(lstm->forward(x_ref))).select(0, -1);
    (want * upstream).sum().backward();
    std::vector<torch::Tensor> want_grads;
    for (auto& w : lstm->all_weights()) {
      want_grads.push_back(w.grad().clone());
      w.mutable_grad().zero_();
    }

    auto x_got = x.clone().requires_grad_(true);
    const auto got = lstm_last_hidden(x_got, lstm->all_weights());
    expect_close(got, want.detach(), name + " h");
    (got * upstream).sum().backward();
    expect_close(x_got.grad(), x_ref.grad(), name + " d input");
    const auto weights = lstm->all_weights();
    for (std::size_t i = 0; i < weights.size(); ++i)
      expect_close(weights[i].grad(), want_grads[i], name + " d weight " + std::to_string(i));
  }
}

TEST(LstmLastHidden, AnInputWithoutGradientGetsNoneAndTheWeightsStillDo) {
  torch::manual_seed(3);
  torch::nn::LSTM lstm(torch::nn::LSTMOptions(4, 5).num_layers(2).batch_first(true));
  const auto x = torch::randn({2, 6, 4});  // data: no gradient wanted
  lstm_last_hidden(x, lstm->all_weights()).sum().backward();
  EXPECT_FALSE(x.grad().defined());
  for (const auto& w : lstm->all_weights()) {
    ASSERT_TRUE(w.grad().defined());
    EXPECT_GT(w.grad().abs().sum().item<double>(), 0.0);
  }
}

// The layouts it does not compute are told apart, so that the style encoder runs libtorch's LSTM
// for them.
TEST(LstmLastHidden, FitsOnlyTheLayoutItComputes) {
  const auto x = torch::randn({2, 5, 4});
  EXPECT_TRUE(lstm_last_hidden_fits(torch::nn::LSTM(torch::nn::LSTMOptions(4, 3).num_layers(2).batch_first(true)), x));
  EXPECT_FALSE(lstm_last_hidden_fits(torch::nn::LSTM(torch::nn::LSTMOptions(4, 3).bidirectional(true).batch_first(true)), x));
  EXPECT_FALSE(lstm_last_hidden_fits(torch::nn::LSTM(torch::nn::LSTMOptions(4, 3)), x));  // time first
  EXPECT_FALSE(lstm_last_hidden_fits(torch::nn::LSTM(torch::nn::LSTMOptions(4, 3).bias(false).batch_first(true)), x));
  EXPECT_FALSE(lstm_last_hidden_fits(torch::nn::LSTM(torch::nn::LSTMOptions(4, 3).proj_size(2).batch_first(true)), x));
  torch::nn::LSTM dropping(torch::nn::LSTMOptions(4, 3).num_layers(2).dropout(0.5).batch_first(true));
  EXPECT_FALSE(lstm_last_hidden_fits(dropping, x));  // training: dropout between the layers
  dropping->eval();
  EXPECT_TRUE(lstm_last_hidden_fits(dropping, x));
  EXPECT_FALSE(lstm_last_hidden_fits(torch::nn::LSTM(torch::nn::LSTMOptions(4, 3).batch_first(true)), x.to(torch::kDouble)));
}

}  // namespace
}  // namespace zsm
