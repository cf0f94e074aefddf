// zsm-pipeline features FILE --kind log_mel_400|log_mel_512|fbank --out OUT.npy [--mel-bins N] [--rate HZ]
// Decodes the audio of any file FFmpeg reads and writes one feature as a float32 .npy of shape
// (frames, bins) that numpy.load reads:
//   log_mel_400  PATS audio/log_mel_400 (16 kHz, 100 frames/s, 64 bands; docs/pats-format.md)
//   log_mel_512  PATS audio/log_mel_512 (native rate, rate/512 frames/s, 128 bands)
//   fbank        Kaldi-compatible log mel filter bank, as an Audio Spectrogram Transformer takes
//                (--mel-bins bands, 25 ms Povey window, 10 ms shift, at --rate Hz)
#include <CLI/CLI.hpp>

#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "core/error.h"
#include "core/log.h"
#include "core/output_over_input.h"
#include "media/audio_decoder.h"
#include "media/kaldi_fbank.h"
#include "media/npy.h"
#include "media/pats_features.h"

namespace zsm::cli {
namespace {

enum class FeatureKind { kLogMel400, kLogMel512, kFbank };

struct FeaturesArgs {
  std::string input;
  std::string output;
  std::string kind_text = "log_mel_400";
  FeatureKind kind = FeatureKind::kLogMel400;
  int mel_bins = 128;
  int rate = 16000;
};

const char* kind_name(FeatureKind k) {
  switch (k) {
    case FeatureKind::kLogMel400: return "log_mel_400";
    case FeatureKind::kLogMel512: return "log_mel_512";
    case FeatureKind::kFbank: return "fbank";
  }
  return "?";
}

void run(const FeaturesArgs& args, int& exit_status) {
  try {
    // log_mel_400 resamples to 16 kHz itself (one resampling of the whole signal); fbank is taken
    // at --rate; log_mel_512 is defined on the native rate.
    const int decode_rate = args.kind == FeatureKind::kFbank ? args.rate : 0;
    const DecodedAudio audio = decode_audio(args.input, decode_rate);
    Array2D<float> features;
    switch (args.kind) {
      case FeatureKind::kLogMel400: features = compute_log_mel_400(audio.samples, audio.sample_rate); break;
      case FeatureKind::kLogMel512: features = compute_log_mel_512(audio.samples, audio.sample_rate); break;
      case FeatureKind::kFbank: {
        KaldiFbankOptions options;
        options.num_mel_bins = args.mel_bins;
        features = kaldi_fbank(audio.samples, audio.sample_rate, options);
        break;
      }
    }
    if (features.empty())
      throw InputError(args.input, "is too short for " + std::string(kind_name(args.kind)) + " (" +
                                       std::to_string(audio.duration_seconds()) + " s of audio gives no frame)");
    refuse_output_over_inputs(args.output, {{"audio", args.input}});
    write_npy_float32(args.output, features);
    char duration[32];
    std::snprintf(duration, sizeof duration, "%.2f s", audio.duration_seconds());
    log_info("features: wrote " + args.output + " (" + std::to_string(features.rows) + " frames x " +
             std::to_string(features.cols) + " " + kind_name(args.kind) + ") from " + args.input + " (" + duration +
             " at " + std::to_string(audio.sample_rate) + " Hz)");
    exit_status = kExitOk;
  } catch (const Error& e) {
    log_error("features: " + std::string(e.what()));
    exit_status = kExitFailures;
  } catch (const std::invalid_argument& e) {
    log_error("features: " + std::string(e.what()));
    exit_status = kExitUsage;
  }
}

}  // namespace

void add_features_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<FeaturesArgs>();
  auto* cmd = app.add_subcommand(
      "features",
      "Write one audio feature of any media file (wav, mp3, mp4, mpg, webm, ...) as a float32 .npy of shape "
      "(frames, bins)");
  cmd->add_option("FILE", args->input, "Audio or video file; its best audio stream is used, mixed to mono")
      ->required();
  cmd->add_option("--kind", args->kind_text,
                  "log_mel_400: PATS 16 kHz log mel, 64 bands, 100 frames/s; log_mel_512: PATS native-rate log mel, "
                  "128 bands, rate/512 frames/s; fbank: Kaldi-compatible log mel filter bank (AST input)")
      ->check(CLI::IsMember({"log_mel_400", "log_mel_512", "fbank"}))
      ->capture_default_str();
  cmd->add_option("-o,--out", args->output, "Output .npy path (written atomically)")->required();
  cmd->add_option("--mel-bins", args->mel_bins, "fbank only: number of mel bands")
      ->check(CLI::Range(3, 1024))
      ->capture_default_str();
  cmd->add_option("--rate", args->rate, "fbank only: resample the audio to this rate in Hz first (0 = native)")
      ->check(CLI::Range(0, 384000))
      ->capture_default_str();
  cmd->callback([args, &exit_status] {
    static const std::map<std::string, FeatureKind> kinds{{"log_mel_400", FeatureKind::kLogMel400},
                                                          {"log_mel_512", FeatureKind::kLogMel512},
                                                          {"fbank", FeatureKind::kFbank}};
    args->kind = kinds.at(args->kind_text);
    run(*args, exit_status);
  });
}

}  // namespace zsm::cli
