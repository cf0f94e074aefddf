#include "synth/synthetic_corpus.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "core/log.h"
#include "media/audio_encoder.h"
#include "media/pats_features.h"
#include "media/resample.h"
#include "pose/pose_normalization.h"
#include "storage/intervals_csv.h"
#include "storage/pats_h5.h"
#include "synth/content_random.h"
#include "synth/evaluation_pairs.h"
#include "synth/gesture_synthesis.h"
#include "synth/interval_video.h"
#include "synth/speaker_style.h"
#include "synth/spoken_interval.h"
#include "synth/synthetic_text_features.h"

namespace zsm::synth {
namespace fs = std::filesystem;
namespace {

constexpr int kMinIntervalsPerSpeaker = 3;
constexpr int kMaxIntervalsPerSpeaker = 1000;  // ids are 100000 + 1000 * speaker + index
constexpr int kMaxSpeakers = 899;
constexpr int kLogMel400Rate = 16000;

struct IntervalJob {
  int speaker = 0;
  int index = 0;
  std::string id;
  SpokenInterval spoken;
};

// What the later phases need of an interval once its files are written.
struct IntervalRecord {
  int speaker = 0;
  int index = 0;
  std::string id;
  std::string transcript;
  ContentTimeline timeline;
};

std::string interval_id(int speaker, int index) { return std::to_string(100000 + 1000 * speaker + index); }

void write_text_file(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError(path.string(), "cannot be written (check the folder's permissions)");
    out << text;
    if (!out) throw InputError(path.string(), "write failed (disk full?)");
  }
  fs::rename(tmp, path);
}

std::map<std::string, std::string> common_attributes(const SynthCorpusOptions& o, const SpeakerStyle& style) {
  return {{"generator", "zsm-pipeline synth-corpus"},
          {"synthetic", "true"},
          {"corpus_seed", std::to_string(o.seed)},
          {"speaker", style.name},
          {"text/bert:note", kSyntheticBertNote},
          {"text/w2v:note", kSyntheticW2vNote}};
}

void write_interval(const SynthCorpusOptions& o, const SpeakerStyle& style, const IntervalJob& job) {
  const SpokenInterval& sp = job.spoken;
  PatsInterval iv;
  SynthesizedPose pose = synthesize_gestures(sp.timeline, style);
  iv.pose_normalize = normalize_pats_pose(pose.data);
  iv.log_mel_400 = compute_log_mel_400(resample_audio(sp.audio, sp.sample_rate, kLogMel400Rate), kLogMel400Rate);
  iv.log_mel_512 = compute_log_mel_512(sp.audio, sp.sample_rate);
  iv.silence = silence_mask(sp.audio, sp.sample_rate, sp.timeline.frames);
  SyntheticTextFeatures text = synthetic_text_features(sp.timeline);
  iv.text_bert = std::move(text.bert);
  iv.text_tokens = std::move(text.tokens);
  iv.text_w2v = std::move(text.w2v);
  iv.attributes = common_attributes(o, style);
  iv.attributes["interval_id"] = job.id;
  iv.attributes["content_seed"] = std::to_string(sp.timeline.content_seed);
  iv.attributes["transcript"] = sp.transcript;
  iv.attributes["audio_sample_rate"] = std::to_string(sp.sample_rate);
  iv.attributes["text/tokens:note"] = "synthetic vocabulary ids (1000 + word index), 0 = [PAD]; not BERT's";
  iv.attributes["audio/silence:note"] = "energy-based (35 dB below the loudest 1/30 s), not webrtcvad";
  const fs::path root(o.out_dir);
  const fs::path h5 = root / "processed" / style.name / (job.id + ".h5");
  fs::create_directories(h5.parent_path());
  const fs::path raw = root / "raw" / (style.name + "_cropped");
  if (o.audio_files || o.video) fs::create_directories(raw);
  if (o.video) write_interval_video((raw / (job.id + ".mp4")).string(), pose.data, sp.audio, sp.sample_rate);
  iv.pose_data = std::move(pose.data);
  iv.pose_confidence = std::move(pose.confidence);
  write_pats_interval(h5.string(), iv);
  if (o.audio_files) write_audio_file((raw / (job.id + ".mp3")).string(), sp.audio, sp.sample_rate);
}

// The speakers whose folders an unfinished run may have left: kept from the start of a run until
// its sweep of stale files is done, so that a run killed in between still has the earlier corpus'
// speakers when it is rerun (style_params.csv names the new ones by then).
constexpr const char* kSweepSpeakersFile = ".synth-corpus-speakers";

// A speaker name that is one folder name (no separator, not . or ..): the sweep never leaves the corpus.
bool plain_folder_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find_first_of("/\\") == std::string::npos;
}

// The names in the first column of a CSV with a header (style_params.csv), or one a line (the
// sweep file). Empty when the file does not exist.
std::set<std::string> speakers_listed(const fs::path& file, bool has_header) {
  std::set<std::string> out;
  std::ifstream in(file);
  std::string line;
  if (has_header && !std::getline(in, line)) return out;
  while (std::getline(in, line)) {
    const std::string speaker = line.substr(0, line.find(','));
    if (plain_folder_name(speaker)) out.insert(speaker);
  }
  return out;
}

// The files an earlier synthetic corpus in `root` left that this one did not write: interval files,
// counterfactuals and audio/video of other ids or speakers (an earlier, larger corpus), which the
// PATS ingest would fail as files without a row. Only synth-corpus' own folders are looked in: the
// speaker folders of this corpus' and the earlier one's speakers (`speakers`), and counterfactuals/.
// A speaker folder a user added beside them is no file of theirs, and stays.
std::size_t remove_stale_corpus_files(const fs::path& root, const std::vector<IntervalRecord>& records,
                                      const std::vector<SpeakerStyle>& styles, const std::vector<EvaluationPair>& pairs,
                                      const std::set<std::string>& speakers) {
  std::set<fs::path> written;
  for (const auto& r : records) {
    const std::string& speaker = styles[static_cast<std::size_t>(r.speaker)].name;
    written.insert(root / "processed" / speaker / (r.id + ".h5"));
    written.insert(root / "raw" / (speaker + "_cropped") / (r.id + ".mp4"));
    written.insert(root / "raw" / (speaker + "_cropped") / (r.id + ".mp3"));
  }
  for (const auto& p : pairs)
    written.insert(root / counterfactual_file(records[p.source].id, styles[static_cast<std::size_t>(p.target_speaker)].name));
  std::size_t removed = 0;
  const auto sweep = [&](const fs::path& folder, const std::set<std::string>& extensions) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(folder, ec)) {
      if (!e.is_regular_file() || !extensions.count(e.path().extension().string()) || written.count(e.path())) continue;
      if (fs::remove(e.path(), ec)) ++removed;
    }
    if (fs::is_empty(folder, ec) && !ec) fs::remove(folder, ec);
  };
  for (const std::string& speaker : speakers) {
    std::error_code ec;
    if (fs::is_directory(root / "processed" / speaker, ec)) sweep(root / "processed" / speaker, {".h5"});
    if (fs::is_directory(root / "raw" / (speaker + "_cropped"), ec)) sweep(root / "raw" / (speaker + "_cropped"), {".mp4", ".mp3"});
  }
  std::error_code ec;
  if (fs::is_directory(root / "counterfactuals", ec)) sweep(root / "counterfactuals", {".h5"});
  return removed;
}

void validate(const SynthCorpusOptions& o) {
  if (o.out_dir.empty()) throw Error("synth-corpus: --out is required");
  if (o.speakers < 2 || o.speakers > kMaxSpeakers)
    throw Error("synth-corpus: --speakers must be between 2 and " + std::to_string(kMaxSpeakers));
  if (o.unseen < 0 || o.unseen >= o.speakers - 1)
    throw Error("synth-corpus: --unseen must be at least 0 and leave at least 2 seen speakers (got " +
                std::to_string(o.unseen) + " of " + std::to_string(o.speakers) + ")");
  if (!(o.minutes_per_speaker > 0) || o.minutes_per_speaker * 60 / o.max_interval_seconds > kMaxIntervalsPerSpeaker - 10)
    throw Error("synth-corpus: --minutes-per-speaker must be above 0 and at most about 120");
  if (!(o.min_interval_seconds >= 5) || o.max_interval_seconds < o.min_interval_seconds)
    throw Error("synth-corpus: interval lengths must be at least 5 s, min <= max");
}

}  // namespace

std::uint64_t interval_content_seed(std::uint64_t seed, int speaker, int index) {
  return derive_seed(derive_seed(derive_seed(seed, label_key("content")), static_cast<std::uint64_t>(speaker)),
                     static_cast<std::uint64_t>(index));
}

double interval_target_seconds(const SynthCorpusOptions& o, std::uint64_t content_seed) {
  return ContentRandom(content_seed, "length").uniform(o.min_interval_seconds, o.max_interval_seconds);
}

void validate_synth_corpus_options(const SynthCorpusOptions& o) { validate(o); }

SynthCorpusReport generate_synthetic_corpus(const SynthCorpusOptions& o) {
  validate(o);
  const auto started = std::chrono::steady_clock::now();
  const fs::path root(o.out_dir);
  std::error_code ec;
  // Another corpus in --out would be mixed with this one (its files without rows, or rows of both):
  // a PATS corpus synth-corpus did not write is refused; an earlier synthetic corpus is replaced,
  // its files this run does not write removed once the manifests are written.
  if (fs::exists(root / "cmu_intervals_df.csv", ec) && !fs::exists(root / kStyleParamsFile, ec))
    throw InputError(o.out_dir, "holds a PATS corpus synth-corpus did not write (cmu_intervals_df.csv without " +
                                    std::string(kStyleParamsFile) + "): give --out a folder of its own");
  // Nor a folder with the corpus' own folders or files that no synth-corpus run wrote (a PATS
  // download without its CSV yet): their files would be overwritten or removed as stale.
  if (!fs::exists(root / kStyleParamsFile, ec))
    for (const char* name : {"processed", "raw", "counterfactuals", "manifests", "counterfactuals.csv"})
      if (fs::exists(root / name, ec))
        throw InputError(o.out_dir, std::string("holds ") + name + " but no " + kStyleParamsFile +
                                        ": no synthetic corpus wrote it; give --out a new or empty folder");
  // The earlier corpus' speakers (its style_params.csv, and an unfinished run's list), read before
  // this run overwrites them.
  std::set<std::string> sweep_speakers = speakers_listed(root / kStyleParamsFile, true);
  for (const auto& s : speakers_listed(root / kSweepSpeakersFile, false)) sweep_speakers.insert(s);
  fs::create_directories(root, ec);
  if (ec || !fs::is_directory(root))
    throw InputError(o.out_dir, "cannot create the output folder" + (ec ? ": " + ec.message() : std::string()));

  std::optional<tbb::global_control> limit;
  if (o.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(o.threads));

  const std::vector<SpeakerStyle> styles = sample_speaker_styles(o.speakers, o.unseen, o.seed);
  for (const auto& s : styles) sweep_speakers.insert(s.name);
  if (!o.manifests_only) {
    std::ostringstream list;
    for (const auto& s : sweep_speakers) list << s << '\n';
    write_text_file(root / kSweepSpeakersFile, list.str());
  }
  {  // First: it marks the folder as a synthetic corpus (the guard above), so a run killed before
     // its manifests is rerun, not refused.
    std::ostringstream style_csv;
    style_csv << style_params_csv_header() << '\n';
    for (const SpeakerStyle& s : styles) style_csv << style_params_csv_row(s) << '\n';
    write_text_file(root / kStyleParamsFile, style_csv.str());
  }
  const double target_seconds = o.minutes_per_speaker * 60.0;
  const auto expected = static_cast<std::size_t>(
      o.speakers * std::max<double>(kMinIntervalsPerSpeaker,
                                    std::ceil(target_seconds / (0.5 * (o.min_interval_seconds + o.max_interval_seconds) + 1.5))));
  std::optional<ProgressBar> progress;
  if (o.progress) progress.emplace("synth-corpus", expected);

  // Phase 1: intervals. Speech (espeak-ng, one at a time) in order; the rest in parallel.
  std::vector<IntervalRecord> records;
  int speaker = 0, index = 0;
  double speaker_seconds = 0;
  const auto tokens = static_cast<std::size_t>(2 * std::max(1u, std::thread::hardware_concurrency()) + 2);
  tbb::parallel_pipeline(
      tokens,
      tbb::make_filter<void, std::shared_ptr<IntervalJob>>(
          tbb::filter_mode::serial_in_order,
          [&](tbb::flow_control& fc) -> std::shared_ptr<IntervalJob> {
            if (speaker < o.speakers && index >= kMinIntervalsPerSpeaker && speaker_seconds >= target_seconds) {
              ++speaker;
              index = 0;
              speaker_seconds = 0;
            }
            if (speaker >= o.speakers) {
              fc.stop();
              return nullptr;
            }
            auto job = std::make_shared<IntervalJob>();
            job->speaker = speaker;
            job->index = index;
            job->id = interval_id(speaker, index);
            const std::uint64_t content_seed = interval_content_seed(o.seed, speaker, index);
            job->spoken = speak_interval(content_seed, styles[static_cast<std::size_t>(speaker)],
                                         interval_target_seconds(o, content_seed));
            speaker_seconds += static_cast<double>(job->spoken.timeline.frames) / kPatsFps;
            ++index;
            return job;
          }) &
          tbb::make_filter<std::shared_ptr<IntervalJob>, std::shared_ptr<IntervalJob>>(
              tbb::filter_mode::parallel,
              [&](std::shared_ptr<IntervalJob> job) {
                if (!o.manifests_only) write_interval(o, styles[static_cast<std::size_t>(job->speaker)], *job);
                job->spoken.audio.clear();
                job->spoken.audio.shrink_to_fit();
                return job;
              }) &
          tbb::make_filter<std::shared_ptr<IntervalJob>, void>(
              tbb::filter_mode::serial_in_order, [&](std::shared_ptr<IntervalJob> job) {
                records.push_back({job->speaker, job->index, job->id, job->spoken.transcript, job->spoken.timeline});
                if (progress) progress->advance(1);
              }));
  if (progress) progress->finish();

  // Splits: per speaker about 80/10/10, at least one dev and one test interval, chosen by the seed.
  std::vector<CorpusIntervalEntry> entries(records.size());
  for (std::size_t i = 0; i < records.size(); ++i) entries[i] = {records[i].id, records[i].speaker, "train"};
  for (int s = 0; s < o.speakers; ++s) {
    std::vector<std::size_t> mine;
    for (std::size_t i = 0; i < records.size(); ++i)
      if (records[i].speaker == s) mine.push_back(i);
    ContentRandom r(derive_seed(o.seed, static_cast<std::uint64_t>(s)), "split");
    for (std::size_t i = mine.size(); i > 1; --i) std::swap(mine[i - 1], mine[r.below(i)]);
    const auto n = static_cast<double>(mine.size());
    const auto held = static_cast<std::size_t>(std::max(1.0, std::round(0.1 * n)));
    for (std::size_t k = 0; k < mine.size(); ++k)
      entries[mine[k]].split = k < held ? "test" : (k < 2 * held ? "dev" : "train");
  }

  // Phase 2: counterfactuals of the evaluation pairs.
  const std::vector<EvaluationPair> pairs = choose_evaluation_pairs(entries, styles, o.seed, o.targets_per_condition);
  if (!o.manifests_only) fs::create_directories(root / "counterfactuals");
  tbb::parallel_for(std::size_t{0}, o.manifests_only ? 0 : pairs.size(), [&](std::size_t p) {
    const IntervalRecord& src = records[pairs[p].source];
    const SpeakerStyle& target = styles[static_cast<std::size_t>(pairs[p].target_speaker)];
    const SpeakerStyle& source = styles[static_cast<std::size_t>(src.speaker)];
    SynthesizedPose pose = synthesize_gestures(src.timeline, target);
    PatsInterval iv;
    iv.pose_normalize = normalize_pats_pose(pose.data);
    iv.pose_data = std::move(pose.data);
    iv.pose_confidence = std::move(pose.confidence);
    iv.attributes = common_attributes(o, target);
    iv.attributes.erase("text/bert:note");
    iv.attributes.erase("text/w2v:note");
    iv.attributes["counterfactual"] = "the source interval's content (words, timing, audio energy, per-word draws) in "
                                      "the target speaker's gesture style";
    iv.attributes["source_interval"] = src.id;
    iv.attributes["source_speaker"] = source.name;
    iv.attributes["target_speaker"] = target.name;
    iv.attributes["condition"] = target.unseen ? "unseen" : "seen";
    write_pats_interval((root / counterfactual_file(src.id, target.name)).string(), iv);
  });

  // Manifests.
  SynthCorpusReport report;
  std::vector<IntervalRow> rows;
  for (std::size_t i = 0; i < records.size(); ++i) {
    IntervalRow row;
    row.interval_id = records[i].id;
    row.speaker = styles[static_cast<std::size_t>(records[i].speaker)].name;
    row.start_time = 0;
    row.end_time = static_cast<double>(records[i].timeline.frames) / kPatsFps;
    row.video_link = "synthetic:" + row.speaker + "/" + row.interval_id;
    row.video_fn = row.interval_id + ".mp4";
    row.split = entries[i].split;
    rows.push_back(row);
    report.frames += records[i].timeline.frames;
  }
  write_intervals_csv((root / "cmu_intervals_df.csv").string(), rows);

  std::ostringstream speakers_csv, pairs_csv, transcripts_csv;
  speakers_csv << "speaker,condition\n";
  for (const SpeakerStyle& s : styles) speakers_csv << s.name << ',' << (s.unseen ? "unseen" : "seen") << '\n';
  pairs_csv << "source_interval,source_speaker,target_speaker,condition,file\n";
  for (const EvaluationPair& p : pairs) {
    const IntervalRecord& src = records[p.source];
    const SpeakerStyle& target = styles[static_cast<std::size_t>(p.target_speaker)];
    pairs_csv << src.id << ',' << styles[static_cast<std::size_t>(src.speaker)].name << ',' << target.name << ','
              << (target.unseen ? "unseen" : "seen") << ',' << counterfactual_file(src.id, target.name) << '\n';
  }
  std::ostringstream words_csv;
  words_csv << "interval_id,speaker,word,start,end,word_class,stressed,energy\n";
  words_csv.setf(std::ios::fixed);
  words_csv.precision(4);
  for (const IntervalRecord& r : records)
    for (const TimedWord& w : r.timeline.words)
      words_csv << r.id << ',' << styles[static_cast<std::size_t>(r.speaker)].name << ','
                << vocabulary()[static_cast<std::size_t>(w.vocabulary_index)].text << ',' << w.start_s << ',' << w.end_s
                << ',' << word_class_name(w.word_class) << ',' << (w.stressed ? 1 : 0) << ',' << w.energy << '\n';
  write_text_file(root / kWordTimingsManifest, words_csv.str());
  transcripts_csv << "interval_id,speaker,transcript\n";
  for (const IntervalRecord& r : records)
    transcripts_csv << r.id << ',' << styles[static_cast<std::size_t>(r.speaker)].name << ',' << csv_quote(r.transcript) << '\n';
  write_text_file(root / kSpeakersManifest, speakers_csv.str());
  write_text_file(root / kCounterfactualsFile, pairs_csv.str());
  write_text_file(root / kEvalPairsManifest, pairs_csv.str());
  write_text_file(root / kTranscriptsManifest, transcripts_csv.str());

  if (!o.manifests_only) {
    report.stale_files_removed = remove_stale_corpus_files(root, records, styles, pairs, sweep_speakers);
    fs::remove(root / kSweepSpeakersFile, ec);
  }

  report.speakers = styles.size();
  report.unseen_speakers = static_cast<std::size_t>(std::count_if(styles.begin(), styles.end(), [](const SpeakerStyle& s) { return s.unseen; }));
  report.intervals = records.size();
  report.audio_seconds = static_cast<double>(report.frames) / kPatsFps;
  report.counterfactuals = pairs.size();
  report.videos = o.video && !o.manifests_only ? records.size() : 0;
  report.audio_files = o.audio_files && !o.manifests_only ? records.size() : 0;
  if (o.manifests_only) report.counterfactuals = 0;
  report.manifests = {"cmu_intervals_df.csv", kStyleParamsFile, kCounterfactualsFile, kSpeakersManifest,
                      kEvalPairsManifest, kTranscriptsManifest, kWordTimingsManifest};
  report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return report;
}

}  // namespace zsm::synth
