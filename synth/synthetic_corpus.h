#pragma once
// The synthetic PATS-layout corpus with known styles (docs/synthetic-corpus.md): speakers with
// style parameters, intervals of espeak-ng speech with gestures made from content and style,
// every PATS key, manifests for the later commands, and counterfactual ground truth for the
// evaluation pairs. Speech synthesis runs on one thread (espeak-ng is process-global); features,
// gestures and writing run in parallel (oneTBB parallel_pipeline with bounded tokens).
//
// Choices (docs/synthetic-corpus.md leaves them open):
// - Audio stays at espeak-ng's native 22050 Hz: log_mel_512 is computed at that rate (43 frames/s),
//   log_mel_400 after resampling to 16 kHz; raw/*.mp3 are 22050 Hz mono.
// - audio/silence is energy-based (a 1/30 s half-frame more than 35 dB below the loudest), not
//   webrtcvad; text/bert is not BERT and text/w2v not word2vec (see synthetic_text_features.h).
// - Each interval is its own "video": cmu_intervals_df.csv has start 0, end T / 15 s, video_fn
//   <interval>.mp4. Ids are 100000 + 1000 * speaker + index.
// - espeak-ng carries a little state from one utterance to the next (its pitch-flutter phase), so
//   the same text spoken twice in one process is not sample-identical. The corpus is byte-for-byte
//   reproducible because speech is synthesized in one fixed order from a fresh espeak-ng (the
//   serial first stage); counterfactuals reuse the source's timeline in memory, so they are exact.
#include <cstdint>
#include <string>
#include <vector>

namespace zsm::synth {

struct SynthCorpusOptions {
  std::string out_dir;
  // The default corpus: the paper's 16 seen and 6 unseen speakers (its Table 2), 1.4 minutes each
  // (32.4 minutes of speech generated, against 30.6 for 10 x 3 minutes: training takes about as long). With 7 seen
  // speakers the style space did not generalise to unseen ones (model/README.md "Corpus").
  int speakers = 22;
  int unseen = 6;
  double minutes_per_speaker = 1.4;
  std::uint64_t seed = 1;
  bool video = false;        // raw/<speaker>_cropped/<interval>.mp4: the figure with its speech
  bool audio_files = true;   // raw/<speaker>_cropped/<interval>.mp3
  int targets_per_condition = 1;  // per test interval: this many seen and this many unseen targets
  double min_interval_seconds = 8.0;   // intervals are drawn between these lengths (they end after
  double max_interval_seconds = 10.5;  // a sentence, so a little longer)
  int threads = 0;           // 0: oneTBB's default
  bool progress = true;      // a progress bar on stderr
  // Only the manifests (the speech is still synthesized, to know each interval's length): no
  // interval, audio, video or counterfactual files. Seconds for the default corpus.
  bool manifests_only = false;
};

struct SynthCorpusReport {
  std::size_t speakers = 0;
  std::size_t unseen_speakers = 0;
  std::size_t intervals = 0;
  std::size_t frames = 0;
  double audio_seconds = 0;
  std::size_t counterfactuals = 0;
  std::size_t videos = 0;
  std::size_t audio_files = 0;
  double wall_seconds = 0;
  std::size_t stale_files_removed = 0;  // an earlier synthetic corpus' files in out_dir this one did not write
  std::vector<std::string> manifests;  // paths written, relative to out_dir
};

// Throws zsm::Error naming what is wrong with the options (counts, lengths): the CLI's usage errors.
void validate_synth_corpus_options(const SynthCorpusOptions& options);

// Throws zsm::Error on bad options (validate_synth_corpus_options) or when the output folder cannot
// be written, and InputError when it holds a PATS corpus synth-corpus did not write. An earlier
// synthetic corpus there is replaced: its files this one does not write are removed.
SynthCorpusReport generate_synthetic_corpus(const SynthCorpusOptions& options);

// Paths inside a synthetic corpus, relative to its root.
inline constexpr const char* kSpeakersManifest = "manifests/speakers.csv";
inline constexpr const char* kEvalPairsManifest = "manifests/eval_pairs.csv";
inline constexpr const char* kTranscriptsManifest = "manifests/transcripts.csv";
// Ground-truth word timings from the synthesis events: interval_id,speaker,word,start,end,
// word_class,stressed,energy (seconds from the interval's start).
inline constexpr const char* kWordTimingsManifest = "manifests/word_timings.csv";
inline constexpr const char* kStyleParamsFile = "style_params.csv";
inline constexpr const char* kCounterfactualsFile = "counterfactuals.csv";

// Seed of interval `index` of speaker `speaker` in a corpus made with `seed`: everything about
// that interval's content (words, pauses, per-word gesture draws, jitter) comes from it.
std::uint64_t interval_content_seed(std::uint64_t seed, int speaker, int index);

// The length the generator aims at for the interval with that content seed (it then ends after
// the sentence that reaches it).
double interval_target_seconds(const SynthCorpusOptions& options, std::uint64_t content_seed);

}  // namespace zsm::synth
