#include "pipeline/training_job.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "core/blas_check.h"
#include "core/error.h"
#include "core/fixed_decimals.h"
#include "core/json_text.h"
#include "core/log.h"
#include "core/text_case.h"
#include "model/checkpoint_info.h"
#include "model/interval_features.h"
#include "model/model_config.h"
#include "model/style_modalities.h"
#include "model/trainer.h"
#include "storage/catalog.h"
#include "storage/speakers_manifest.h"
#include "storage/intervals_csv.h"

namespace zsm {

namespace {

namespace fs = std::filesystem;

constexpr const char* kLossesCsvHeader =
    "epoch,step,l_rec,l_adv,l_dis,dis_r2,lambda,lr,dev_l1,dev_l1_mean_pose,l_motion,dev_motion_ratio,dev_acceleration_ratio,"
    "dev_jerk_ratio,seconds";

// A losses CSV with the columns of an older version is rewritten with today's header, each row's
// values under their column's name and the columns it lacks empty, so that the rows a resumed run
// appends line up with the header (through a temporary file renamed over it).
void upgrade_losses_csv(const std::string& path) {
  std::ifstream in(path);
  std::string header;
  if (!std::getline(in, header) || header == kLossesCsvHeader) return;
  const auto old_names = split_csv_line(header), new_names = split_csv_line(kLossesCsvHeader);
  std::vector<int> from(new_names.size(), -1);
  for (std::size_t k = 0; k < new_names.size(); ++k)
    for (std::size_t j = 0; j < old_names.size(); ++j)
      if (old_names[j] == new_names[k]) from[k] = static_cast<int>(j);
  std::ostringstream out;
  out << kLossesCsvHeader << "\n";
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    const auto fields = split_csv_line(line);
    for (std::size_t k = 0; k < new_names.size(); ++k) {
      if (k) out << ",";
      if (from[k] >= 0 && static_cast<std::size_t>(from[k]) < fields.size()) out << fields[static_cast<std::size_t>(from[k])];
    }
    out << "\n";
  }
  in.close();
  const std::string tmp = path + ".tmp";
  std::ofstream(tmp, std::ios::trunc) << out.str();
  fs::rename(tmp, path);
  log_info("train: " + path + " had the columns of an older zsm-pipeline; rewritten with today's header (new columns empty in its old rows)");
}

struct TrainingSpeakers {
  std::vector<std::string> speakers;
  std::string manifest_path;  // "" when there is none
};

// The seen speakers of the manifest, or every catalogued speaker (with a warning) without one.
TrainingSpeakers choose_speakers(const Catalog& catalog, const std::string& corpus_root, const std::string& manifest_flag) {
  TrainingSpeakers chosen;
  chosen.manifest_path = manifest_flag;
  if (chosen.manifest_path.empty() && !corpus_root.empty() && fs::exists(fs::path(corpus_root) / "manifests" / "speakers.csv"))
    chosen.manifest_path = (fs::path(corpus_root) / "manifests" / "speakers.csv").string();
  if (!chosen.manifest_path.empty()) {
    const auto manifest = read_speakers_manifest(chosen.manifest_path);
    const auto in_catalog = catalog.speakers();
    for (const auto& s : in_catalog) {
      auto it = manifest.find(s);
      if (it != manifest.end() && it->second == "seen") chosen.speakers.push_back(s);
    }
    log_info("train: " + std::to_string(chosen.speakers.size()) + " seen speakers of " + std::to_string(in_catalog.size()) +
             " in the catalog (" + chosen.manifest_path + ")");
    if (chosen.speakers.empty()) throw InputError(chosen.manifest_path, "no speaker of the catalog is marked seen");
  } else {
    chosen.speakers = catalog.speakers();
    log_warn("train: no speakers manifest (" +
             (corpus_root.empty() ? std::string("catalog has no corpus_root") : corpus_root + "/manifests/speakers.csv missing") +
             "): training on all " + counted(chosen.speakers.size(), "speaker") + "; pass --speakers-manifest to choose");
  }
  return chosen;
}

struct LoadedIntervals {
  std::vector<IntervalFeatures> train, dev;
  std::vector<std::string> failures;
};

// Intervals behind the catalog's train and dev segments, each read once. The model reads text:
// only segments that text/bert covers (PATS intervals may lack text/bert or hold fewer text rows
// than pose frames).
LoadedIntervals load_intervals(const Catalog& catalog, const std::string& db, const std::vector<std::string>& speakers,
                               const ModelConfig& config) {
  CatalogFilter filter;
  filter.splits = {"train", "dev"};
  filter.speakers = speakers;
  filter.with_text = true;
  const auto segments = catalog.segments(filter);
  std::map<std::string, CatalogSegment> by_path;
  for (const auto& s : segments) by_path.emplace(s.path, s);
  if (by_path.empty()) throw InputError(db, "no train or dev segments with text for the chosen speakers (run `zsm-pipeline ingest` first)");
  LoadedIntervals loaded;
  ProgressBar bar("loading intervals", by_path.size());
  for (const auto& [path, seg] : by_path) {
    const std::string file = catalog.resolve_path(path);
    try {
      IntervalFeatures f = load_interval_features(file, config);
      f.interval_id = seg.interval_id;
      f.speaker = seg.speaker;
      f.split = seg.split;
      (seg.split == "train" ? loaded.train : loaded.dev).push_back(std::move(f));
    } catch (const InputError& e) {
      loaded.failures.push_back(e.what());
      log_warn(std::string("train: skipping interval: ") + e.what());
    }
    bar.advance();
  }
  bar.finish();
  if (loaded.train.empty()) throw InputError(db, "no readable training interval");
  if (loaded.dev.empty()) log_warn("train: no dev intervals: the dev loss and the mean-pose baseline will be empty");
  return loaded;
}

}  // namespace

std::string losses_csv_path(const std::string& model) { return fs::path(model).replace_extension(".losses.csv").string(); }

TrainingJobResult run_training_job(const TrainingJobOptions& a) {
  const auto started = std::chrono::steady_clock::now();
  warn_if_reference_blas();
  const int threads = a.threads > 0 ? a.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  set_torch_threads(threads);
  check_torch_device(a.device);
  // The kernels, and the variable that may have chosen them (OpenBLAS falls back to its own choice
  // when it does not know the value): "OpenBLAS Haswell kernels, OPENBLAS_CORETYPE=Haswell".
  const std::string blas_core = openblas_core_name();
  const char* coretype = std::getenv("OPENBLAS_CORETYPE");
  log_info("train: " + std::to_string(threads) + " threads, device " + a.device + " (" + torch_build_summary() +
           (blas_core.empty() ? std::string()
                              : ", OpenBLAS " + blas_core + " kernels" + (coretype ? ", OPENBLAS_CORETYPE=" + std::string(coretype) : "")) +
           ")");
  // Data-parallel: joined first, so that a rank that fails later (a catalog it cannot read) breaks
  // the others' collectives at once instead of leaving them waiting for the timeout.
  std::shared_ptr<DataParallelGroup> group;
  const DataParallelOptions& dp = a.data_parallel;
  if (dp.world_size > 1) {
    log_info("train: data-parallel rank " + std::to_string(dp.rank) + " of " + std::to_string(dp.world_size) + ", joining through " +
             dp.master_addr + ":" + std::to_string(dp.master_port) + " (timeout " + std::to_string(dp.timeout.count()) + " s)");
    group = DataParallelGroup::connect(dp);
    // The other ranks read and compute the same: they report errors only.
    if (dp.rank != 0 && log_level() == LogLevel::kInfo) set_log_level(LogLevel::kQuiet);
  }
  const bool writer = dp.rank == 0;
  // A new run over a checkpoint would replace it, and with it what every style bank built with it
  // refers to: only --resume continues one.
  if (writer && !a.resume && fs::exists(a.out))
    throw InputError(a.out, "exists: --resume continues its run; to train anew, remove it or give another --out (style banks "
                            "built with it hold its vectors only)");

  ModelConfig config = load_model_config(a.config);
  if (a.epochs >= 0) config.epochs = a.epochs;
  StyleModalities modalities = parse_style_modalities(a.style_modalities);
  // A resumed run goes on with its own modalities and seed: others given are refused (as another
  // --config is), not silently dropped.
  if (a.resume && fs::exists(a.out)) {
    const CheckpointInfo info = read_checkpoint_info(a.out);
    if (a.style_modalities_given && !(modalities == info.style_modalities))
      throw InputError(a.out, "--resume: the checkpoint's style encoder reads " + style_modalities_to_string(info.style_modalities) +
                                  ", not " + style_modalities_to_string(modalities) +
                                  ": resume without --style-modalities, or train a new model with another --out");
    if (a.seed_given && info.seed && a.seed != *info.seed)
      throw InputError(a.out, "--resume: the checkpoint was trained with --seed " + std::to_string(*info.seed) + ", not " +
                                  std::to_string(a.seed) + ": resume without --seed, or train a new model with another --out");
    modalities = info.style_modalities;
  }

  Catalog catalog = Catalog::open_read_only(a.db);
  if (!a.corpus_root.empty()) catalog.set_corpus_root(a.corpus_root);
  const std::string corpus_root = catalog.corpus_root();  // InputError when the corpus has moved
  const TrainingSpeakers chosen = choose_speakers(catalog, corpus_root, a.speakers_manifest);
  LoadedIntervals loaded = load_intervals(catalog, a.db, chosen.speakers, config);

  TrainingJobResult result;
  result.model = a.out;
  result.skipped_intervals = loaded.failures;
  nlohmann::ordered_json manifest;
  manifest["db"] = fs::absolute(a.db).string();
  manifest["corpus_root"] = corpus_root;
  manifest["speakers_manifest"] = chosen.manifest_path;
  manifest["speakers"] = chosen.speakers;
  manifest["train_intervals"] = loaded.train.size();
  manifest["dev_intervals"] = loaded.dev.size();
  manifest["skipped_intervals"] = loaded.failures;
  manifest["seed"] = a.seed;
  manifest["epochs"] = config.epochs;
  manifest["style_modalities"] = style_modalities_to_string(modalities);
  manifest["device"] = a.device;
  manifest["threads"] = threads;
  if (dp.world_size > 1) manifest["world_size"] = dp.world_size;  // absent: one process

  const fs::path csv_path = losses_csv_path(a.out);
  result.losses_csv = csv_path.string();
  Trainer trainer = [&] {
    if (a.resume) {
      if (!fs::exists(a.out))
        throw InputError(a.out, std::string("--resume: no checkpoint to resume (train without --resume first") +
                                    (group ? "; every rank reads it: a folder all ranks share)" : ")"));
      ModelConfig expected = config;
      return Trainer::resume(a.out, expected, std::move(loaded.train), std::move(loaded.dev), a.device, group);
    }
    TrainerOptions o;
    o.config = config;
    o.style_modalities = modalities;
    o.seed = a.seed;
    o.device = a.device;
    o.manifest_json = json_text(manifest);
    o.group = group;
    return Trainer(o, std::move(loaded.train), std::move(loaded.dev));
  }();
  if (writer && !fs::path(a.out).parent_path().empty()) fs::create_directories(fs::path(a.out).parent_path());
  if (writer && (!a.resume || !fs::exists(csv_path))) {
    std::ofstream csv(csv_path, std::ios::trunc);
    csv << kLossesCsvHeader << "\n";
  } else if (writer) {
    upgrade_losses_csv(csv_path);  // a run resumed from a checkpoint an older zsm-pipeline wrote
  }

  const double baseline = trainer.mean_pose_dev_l1();
  const std::size_t spe = trainer.steps_per_epoch();
  log_info("train: config " + config.name + ", " + std::to_string(trainer.train_segments()) + " training segments, " +
           std::to_string(trainer.dev_segments()) + " dev segments, " + counted(spe, "step") + " per epoch, " +
           counted(static_cast<std::size_t>(config.epochs), "epoch") + "; style from " + style_modalities_to_string(modalities) +
           (trainer.dev_segments() > 0 ? "; mean-pose baseline dev L1 " + fixed_decimals(baseline, 3) : std::string()));
  const int first_epoch = trainer.epochs_done();
  if (first_epoch >= config.epochs) log_info("train: the checkpoint already has " + std::to_string(first_epoch) + " epochs");
  double last_dev = std::nan("");
  std::string hash;
  {
    ProgressBar bar("train", static_cast<std::size_t>(std::max(0, config.epochs - first_epoch)) * spe);
    for (int epoch = first_epoch; epoch < config.epochs; ++epoch) {
      StepLosses sum, last;
      StepSeconds seconds_sum;
      // Finish a partly done epoch first (a checkpoint is written at epoch ends, so normally none).
      const std::size_t done_in_epoch = static_cast<std::size_t>(trainer.steps_done()) % spe;
      for (std::size_t s = done_in_epoch; s < spe; ++s) {
        last = trainer.step();
        sum.l_rec += last.l_rec;
        sum.l_motion += last.l_motion;
        sum.l_adv += last.l_adv;
        sum.l_dis += last.l_dis;
        sum.dis_r2 += last.dis_r2;
        seconds_sum.forward += last.seconds.forward;
        seconds_sum.backward += last.seconds.backward;
        seconds_sum.all_reduce += last.seconds.all_reduce;
        seconds_sum.optimiser += last.seconds.optimiser;
        std::ostringstream status;
        status << "epoch " << epoch + 1 << "/" << config.epochs << " l_rec " << fixed_decimals(last.l_rec, 3) << " l_adv " << fixed_decimals(last.l_adv, 3)
               << " l_dis " << fixed_decimals(last.l_dis, 3) << " lambda " << fixed_decimals(last.lambda, 2);
        bar.advance(1, status.str());
      }
      const double n = static_cast<double>(spe - done_in_epoch);
      last_dev = trainer.dev_l1();
      const auto ms = [&](double s) { return fixed_decimals(1000 * s / n, 1); };
      log_debug("train: mean step (ms): forward " + ms(seconds_sum.forward) + ", backward " + ms(seconds_sum.backward) + ", all-reduce " +
                ms(seconds_sum.all_reduce) + ", optimiser " + ms(seconds_sum.optimiser));
      if (!writer) continue;
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      {
        std::ofstream csv(csv_path, std::ios::app);
        csv << epoch + 1 << "," << trainer.steps_done() << "," << fixed_decimals(sum.l_rec / n, 6) << "," << fixed_decimals(sum.l_adv / n, 6) << ","
            << fixed_decimals(sum.l_dis / n, 6) << "," << fixed_decimals(sum.dis_r2 / n, 6) << "," << fixed_decimals(last.lambda, 4) << "," << last.lr << ","
            << fixed_decimals(last_dev, 4) << "," << fixed_decimals(baseline, 4) << "," << fixed_decimals(sum.l_motion / n, 6) << ","
            << fixed_decimals(trainer.dev_motion_ratio(), 4) << "," << fixed_decimals(trainer.dev_acceleration_ratio(), 4) << ","
            << fixed_decimals(trainer.dev_jerk_ratio(), 4) << "," << fixed_decimals(seconds, 1) << "\n";
      }
      hash = trainer.save(a.out);
      log_info("train: epoch " + std::to_string(epoch + 1) + "/" + std::to_string(config.epochs) + " l_rec " + fixed_decimals(sum.l_rec / n, 4) +
               ", fader: discriminator R^2 " + fixed_decimals(sum.dis_r2 / n, 3) + ", L_adv " + fixed_decimals(sum.l_adv / n, 4) + " (lambda " +
               fixed_decimals(last.lambda, 3) + ")" +
               (trainer.dev_segments() > 0
                    ? "; dev L1 " + fixed_decimals(last_dev, 3) + ", dev motion " + fixed_decimals(trainer.dev_motion_ratio(), 3) +
                          "x the data's (acceleration " + fixed_decimals(trainer.dev_acceleration_ratio(), 3) + "x, jerk " +
                          fixed_decimals(trainer.dev_jerk_ratio(), 3) + "x)"
                    : std::string()));
      log_debug("train: checkpoint " + hash);
    }
    bar.finish();
  }
  if (std::isnan(last_dev)) last_dev = trainer.dev_l1();
  // Nothing trained (a resume of a finished run): the checkpoint is left as it is, byte for byte, so
  // that style banks built with it stay valid.
  if (writer && hash.empty()) hash = a.resume ? read_checkpoint_info(a.out).content_hash : trainer.save(a.out);
  // The other ranks end once rank 0 has its checkpoint: a rank 0 that fails to write it fails them too.
  if (group) group->barrier("the end of training (rank 0 writes the checkpoint)");
  if (!writer) {
    TrainingJobResult other;
    other.wrote_outputs = false;
    other.skipped_intervals = result.skipped_intervals;
    other.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return other;
  }
  const FaderProbeResult probe = trainer.fader_probe();
  result.hash = hash;
  result.dev_l1 = last_dev;
  result.dev_motion_ratio = trainer.dev_motion_ratio();
  result.dev_acceleration_ratio = trainer.dev_acceleration_ratio();
  result.dev_jerk_ratio = trainer.dev_jerk_ratio();
  result.mean_pose_dev_l1 = baseline;
  result.fader_r2_content = probe.r2_from_content;
  result.fader_r2_style = probe.r2_from_style;
  result.fader_probe_segments = probe.segments;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace zsm
