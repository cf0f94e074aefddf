#pragma once
// Every size and training setting of ZS-MSTM in one object (docs/model-spec.md). Two named
// configs ship: "paper" (the paper's sizes, for GPU users) and "cpu" (small enough for the main
// job on 2 cores); configs/<name>.json holds the same values as a file users can copy and edit.
// Torch-free: the CLI and later commands include it.
#include <string>
#include <vector>

namespace zsm {

struct ModelConfig {
  std::string name = "cpu";

  // Inputs per pose frame (PATS: 64-frame segments at 15 fps).
  int segment_frames = 64;
  int text_dim = 768;          // text/bert width
  int mel_bins = 64;           // audio/log_mel_400 bins
  int mel_window_frames = 7;   // mel frames (100/s) taken from the start of each pose frame's window
  std::vector<int> joints;     // PATS joint subset; pose input is x of each joint, then y

  // Speech encoder (AST-like: patch embedding, positional embedding, [CLS], transformer encoder).
  int speech_dim = 128;
  int speech_layers = 2;
  int speech_heads = 4;
  int speech_ff_dim = 256;
  int speech_freq_patch = 64;  // mel bins per patch; tokens per pose frame = mel_bins / this

  // Content encoder: concat(speech_t, text_t) -> self-attention.
  int text_proj_dim = 64;      // 0: raw BERT (the paper); otherwise a Linear to this width first
  int content_heads = 4;

  // Style encoder: pose LSTM, [CLS] speech, pooled text -> attention -> concat pose again.
  int style_lstm_layers = 2;
  int style_lstm_hidden = 128;
  int style_heads = 4;

  // Generator: Dense(d_model) -> transformer decoder (causal) -> Linear(pose).
  int d_model = 128;
  int decoder_layers = 1;
  int decoder_heads = 2;
  int decoder_ff_dim = 256;

  // Fader discriminator: MLP from pooled h_content to h_style.
  int dis_hidden = 128;

  double dropout = 0.0;

  // Training.
  int batch_size = 32;
  int epochs = 24;
  int train_hop = 10;          // frames between training segments (catalog segments are subsampled)
  double lr = 1e-3;
  int warmup_steps = 100;      // linear warm-up from 0 to lr, then constant
  double adam_beta1 = 0.95;
  double adam_beta2 = 0.999;
  double dis_lr = 1e-3;
  double lambda_step = 0.01;   // adversarial weight: 0, +lambda_step per step, up to lambda_max
  double lambda_max = 0.5;
  // The fader (model/README.md "Fader"). The discriminator regresses h_style, standardised by
  // running per-dimension statistics, from pooled h_content standardised over the batch, and the
  // encoders minimise the variance of its predictions over the batch. "linear": the discriminator
  // is a ridge regression fitted in closed form to running moments of the recent batches;
  // "confusion": the MLP (dis_hidden, dis_lr, dis_steps) trained by Adam; "paper_clamp": the MLP
  // on raw vectors with MSE over the batch's own variance and L_adv = 1 - clamp(error, 0, 1).
  std::string fader_loss = "linear";
  int dis_steps = 1;           // MLP discriminator updates per generator step
  double fader_ridge = 1.0;    // linear: ridge of the closed-form read-out (moments of standardised inputs)
  double grad_clip = 1.0;      // max global gradient norm
  std::string rec_loss = "l1"; // l1 | smooth_l1
  // Weight of the motion loss added to the reconstruction loss (model/README.md "Motion"): the L1
  // between the predicted and the true segment's mean absolute first, second, ... frame
  // differences (velocity, acceleration, jerk), per pose column. Pose L1 alone regresses to the
  // conditional median, which moves far less than people do. 0 = none (what configs and
  // checkpoints without the key mean).
  double motion_loss = 0.0;
  // How many orders of differences the motion loss matches, 1..3, each weighted 1/orders: 3 =
  // velocity, acceleration and jerk (since 2026-12-21); 2 (what configs and checkpoints without
  // the key mean) = velocity and acceleration.
  int motion_orders = 3;
  // Our addition (model/README.md "Motion"): the motion loss also matches, per pose column, the
  // mean |p[t + k] - p[t]| / k at lags k = 2, 4, ..., 2^motion_lags frames: how far a segment moves
  // over a quarter or half second, which frame-to-frame jitter cannot fake (its displacement does
  // not grow with the lag), unlike the magnitudes of the frame differences. 0 = none (what configs
  // and checkpoints without the key mean).
  int motion_lags = 0;
  // Our addition (model/README.md "Style statistics"): h_style also carries the style reference
  // poses' per-column mean, standard deviation and mean absolute frame difference (normalised
  // units) beside the LSTM's state, and the generator adds that mean pose to its output, so it
  // predicts the deviation from the target's own rest position. The position and the amplitude
  // are then read, not learnt, and hold for speakers the LSTM never saw. false = the paper's
  // style encoder and generator (what configs and checkpoints without the key mean).
  bool style_pose_statistics = false;
  // Our addition (model/README.md "Output smoothing"): passes of a [1 2 1] / 4 filter over time on
  // the generator's output (edges repeated), so that the frame-to-frame jitter of a per-frame
  // output layer does not add jerk the data does not have. 0 = none (what configs and checkpoints
  // without the key mean).
  int output_smoothing = 0;

  // Derived sizes.
  int pose_dim() const { return 2 * static_cast<int>(joints.size()); }
  int text_width() const { return text_proj_dim > 0 ? text_proj_dim : text_dim; }
  int content_dim() const { return speech_dim + text_width(); }          // d_att
  // h_style = [attention pool (d_att) | LSTM state (hidden) | statistics: mean pose, spread, speed (3 x 2J)].
  int style_statistics_offset() const { return content_dim() + style_lstm_hidden; }
  int style_statistics_dim() const { return style_pose_statistics ? 3 * pose_dim() : 0; }
  int style_dim() const { return style_statistics_offset() + style_statistics_dim(); }  // h_style width
  int speech_tokens_per_frame() const { return mel_bins / speech_freq_patch; }

  // Throws zsm::Error naming the setting when sizes do not fit together.
  void validate(const std::string& origin) const;

  static ModelConfig cpu();
  static ModelConfig paper();
};

bool operator==(const ModelConfig& a, const ModelConfig& b);
// Keys whose values differ ("d_model: 128 vs 64"), in table order.
std::vector<std::string> model_config_differences(const ModelConfig& a, const ModelConfig& b);

// JSON text of a config (every key, stable order) and back. Parse errors are InputError naming
// `origin` (the file) and the key.
std::string model_config_to_json(const ModelConfig& config);
ModelConfig model_config_from_json(const std::string& json_text, const std::string& origin);

// "cpu" or "paper" -> the named config; anything else is read as a JSON file.
ModelConfig load_model_config(const std::string& name_or_path);

}  // namespace zsm
