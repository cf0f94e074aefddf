// SpeechEncoder::cls_vector, the style path's [CLS]-only last layer, against the full encoder.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include <string>
#include <vector>

#include "model/model_config.h"
#include "model/zsmstm_modules.h"

namespace zsm {
namespace {

TEST(SpeechEncoder, TheClsVectorAloneIsTheFullEncodersClsAndHasItsGradients) {
  for (const int patch : {64, 16}) {  // cpu: one patch per frame; paper-like: four
    torch::manual_seed(11);
    ModelConfig c = ModelConfig::cpu();
    c.speech_freq_patch = patch;
    c.speech_layers = 2;
    SpeechEncoder encoder(c);
    const auto mel = torch::randn({3, 9, c.mel_window_frames * c.mel_bins});

    const auto want = encoder->forward(mel).second;
    (want * want).sum().backward();
    std::vector<torch::Tensor> want_grads;
    for (auto& p : encoder->parameters()) {
      want_grads.push_back(p.grad().clone());
      p.mutable_grad().zero_();
    }
    const auto got = encoder->cls_vector(mel);
    ASSERT_EQ(got.sizes(), want.sizes());
    EXPECT_LT((got - want).abs().max().item<double>(), 1e-5) << "patch " << patch;
    (got * got).sum().backward();
    const auto params = encoder->named_parameters();
    for (std::size_t i = 0; i < params.size(); ++i) {
      const auto& g = params[i].value().grad();
      ASSERT_TRUE(g.defined()) << params[i].key();
      EXPECT_LT((g - want_grads[i]).abs().max().item<double>(), 1e-4 * std::max(1.0, want_grads[i].abs().max().item<double>()))
          << params[i].key();
    }
  }
}

}  // namespace
}  // namespace zsm
