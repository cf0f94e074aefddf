// zsm-pipeline train: trains ZS-MSTM on the segments of a catalog (written by `ingest`).
// Only speakers marked seen in <corpus_root>/manifests/speakers.csv (or --speakers-manifest) are
// trained on. Writes MODEL (one checkpoint file, rewritten after every epoch) and
// <MODEL without extension>.losses.csv (one row per epoch).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "cli/commands.h"
#include "core/blas_check.h"
#include "core/error.h"
#include "core/log.h"
#include "model/checkpoint_info.h"
#include "model/interval_features.h"
#include "model/model_config.h"
#include "model/style_modalities.h"
#include "model/trainer.h"
#include "storage/catalog.h"
#include "storage/intervals_csv.h"

namespace zsm::cli {

namespace {

namespace fs = std::filesystem;

struct TrainArgs {
  std::string db, config = "cpu", out, device = "cpu", style_modalities = "text,speech,pose", speakers_manifest, corpus_root;
  int epochs = -1;
  int threads = 0;
  bool resume = false;
  std::uint64_t seed = 1;
};

// speaker -> condition (seen|unseen) from a speakers.csv manifest.
std::map<std::string, std::string> read_speakers_manifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot read speakers manifest");
  std::string line;
  if (!std::getline(in, line)) throw InputError(path, "empty speakers manifest (expected header speaker,condition)");
  const auto header = split_csv_line(line);
  int speaker_col = -1, condition_col = -1;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "speaker") speaker_col = static_cast<int>(i);
    if (header[i] == "condition") condition_col = static_cast<int>(i);
  }
  if (speaker_col < 0 || condition_col < 0)
    throw InputError(path, "speakers manifest needs the columns speaker and condition (seen|unseen)");
  std::map<std::string, std::string> out;
  std::size_t number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const auto fields = split_csv_line(line);
    if (fields.size() <= static_cast<std::size_t>(std::max(speaker_col, condition_col)))
      throw InputError(path, "line " + std::to_string(number) + ": too few fields");
    const auto& condition = fields[static_cast<std::size_t>(condition_col)];
    if (condition != "seen" && condition != "unseen")
      throw InputError(path, "line " + std::to_string(number) + ": condition \"" + condition + "\" is not seen or unseen");
    out[fields[static_cast<std::size_t>(speaker_col)]] = condition;
  }
  return out;
}

std::string fmt(double v, int digits = 4) {
  if (std::isnan(v)) return "";
  std::ostringstream s;
  s.precision(digits);
  s << std::fixed << v;
  return s.str();
}

fs::path losses_csv_path(const std::string& model) { return fs::path(model).replace_extension(".losses.csv"); }

int run_train(const TrainArgs& a) {
  const auto started = std::chrono::steady_clock::now();
  warn_if_reference_blas();
  const int threads = a.threads > 0 ? a.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  set_torch_threads(threads);
  check_torch_device(a.device);
  log_info("train: " + std::to_string(threads) + " threads, device " + a.device + " (" + torch_build_summary() + ")");

  ModelConfig config = load_model_config(a.config);
  if (a.epochs >= 0) config.epochs = a.epochs;
  const StyleModalities modalities = parse_style_modalities(a.style_modalities);

  // Which speakers: the seen ones of the manifest.
  Catalog catalog = Catalog::open_read_only(a.db);
  if (!a.corpus_root.empty()) catalog.set_corpus_root(a.corpus_root);
  const std::string corpus_root = catalog.corpus_root();  // InputError when the corpus has moved
  std::string manifest_path = a.speakers_manifest;
  if (manifest_path.empty() && !corpus_root.empty() && fs::exists(fs::path(corpus_root) / "manifests" / "speakers.csv"))
    manifest_path = (fs::path(corpus_root) / "manifests" / "speakers.csv").string();
  std::vector<std::string> speakers;
  if (!manifest_path.empty()) {
    const auto manifest = read_speakers_manifest(manifest_path);
    const auto in_catalog = catalog.speakers();
    for (const auto& s : in_catalog) {
      auto it = manifest.find(s);
      if (it != manifest.end() && it->second == "seen") speakers.push_back(s);
    }
    log_info("train: " + std::to_string(speakers.size()) + " seen speakers of " + std::to_string(in_catalog.size()) +
             " in the catalog (" + manifest_path + ")");
    if (speakers.empty()) throw InputError(manifest_path, "no speaker of the catalog is marked seen");
  } else {
    speakers = catalog.speakers();
    log_warn("train: no speakers manifest (" + (corpus_root.empty() ? std::string("catalog has no corpus_root") : corpus_root + "/manifests/speakers.csv missing") +
             "): training on all " + std::to_string(speakers.size()) + " speakers; pass --speakers-manifest to choose");
  }

  // Intervals behind the catalog's train and dev segments, each read once and cached.
  // The model reads text: only segments that text/bert covers (PATS intervals may lack text/bert
  // or hold fewer text rows than pose frames).
  CatalogFilter filter;
  filter.splits = {"train", "dev"};
  filter.speakers = speakers;
  filter.with_text = true;
  const auto segments = catalog.segments(filter);
  std::map<std::string, CatalogSegment> by_path;
  for (const auto& s : segments) by_path.emplace(s.path, s);
  if (by_path.empty()) throw InputError(a.db, "no train or dev segments with text for the chosen speakers (run `zsm-pipeline ingest` first)");
  std::vector<IntervalFeatures> train, dev;
  std::vector<std::string> failures;
  {
    ProgressBar bar("loading intervals", by_path.size());
    for (const auto& [path, seg] : by_path) {
      const std::string file = catalog.resolve_path(path);
      try {
        IntervalFeatures f = load_interval_features(file, config);
        f.interval_id = seg.interval_id;
        f.speaker = seg.speaker;
        f.split = seg.split;
        (seg.split == "train" ? train : dev).push_back(std::move(f));
      } catch (const InputError& e) {
        failures.push_back(e.what());
        log_warn(std::string("train: skipping interval: ") + e.what());
      }
      bar.advance();
    }
    bar.finish();
  }
  if (train.empty()) throw InputError(a.db, "no readable training interval");
  if (dev.empty()) log_warn("train: no dev intervals: the dev loss and the mean-pose baseline will be empty");

  nlohmann::ordered_json manifest;
  manifest["db"] = fs::absolute(a.db).string();
  manifest["corpus_root"] = corpus_root;
  manifest["speakers_manifest"] = manifest_path;
  manifest["speakers"] = speakers;
  manifest["train_intervals"] = train.size();
  manifest["dev_intervals"] = dev.size();
  manifest["skipped_intervals"] = failures;
  manifest["seed"] = a.seed;
  manifest["epochs"] = config.epochs;
  manifest["style_modalities"] = style_modalities_to_string(modalities);
  manifest["device"] = a.device;
  manifest["threads"] = threads;

  const fs::path csv_path = losses_csv_path(a.out);
  Trainer trainer = [&] {
    if (a.resume) {
      if (!fs::exists(a.out)) throw InputError(a.out, "--resume: no checkpoint to resume (train without --resume first)");
      ModelConfig expected = config;
      return Trainer::resume(a.out, expected, std::move(train), std::move(dev), a.device);
    }
    TrainerOptions o;
    o.config = config;
    o.style_modalities = modalities;
    o.seed = a.seed;
    o.device = a.device;
    o.manifest_json = manifest.dump();
    return Trainer(o, std::move(train), std::move(dev));
  }();
  if (!fs::path(a.out).parent_path().empty()) fs::create_directories(fs::path(a.out).parent_path());
  if (!a.resume || !fs::exists(csv_path)) {
    std::ofstream csv(csv_path, std::ios::trunc);
    csv << "epoch,step,l_rec,l_adv,l_dis,dis_r2,lambda,lr,dev_l1,dev_l1_mean_pose,seconds\n";
  }

  const double baseline = trainer.mean_pose_dev_l1();
  const std::size_t spe = trainer.steps_per_epoch();
  log_info("train: config " + config.name + ", " + std::to_string(trainer.train_segments()) + " training segments, " +
           std::to_string(trainer.dev_segments()) + " dev segments, " + std::to_string(spe) + " steps per epoch, " +
           std::to_string(config.epochs) + " epochs; style from " + style_modalities_to_string(modalities) +
           "; mean-pose baseline dev L1 " + fmt(baseline, 3));
  const int first_epoch = trainer.epochs_done();
  if (first_epoch >= config.epochs) log_info("train: the checkpoint already has " + std::to_string(first_epoch) + " epochs");
  double last_dev = std::nan("");
  std::string hash;
  {
    ProgressBar bar("train", static_cast<std::size_t>(std::max(0, config.epochs - first_epoch)) * spe);
    for (int epoch = first_epoch; epoch < config.epochs; ++epoch) {
      StepLosses sum, last;
      // Finish a partly done epoch first (a checkpoint is written at epoch ends, so normally none).
      const std::size_t done_in_epoch = static_cast<std::size_t>(trainer.steps_done()) % spe;
      for (std::size_t s = done_in_epoch; s < spe; ++s) {
        last = trainer.step();
        sum.l_rec += last.l_rec;
        sum.l_adv += last.l_adv;
        sum.l_dis += last.l_dis;
        sum.dis_r2 += last.dis_r2;
        std::ostringstream status;
        status << "epoch " << epoch + 1 << "/" << config.epochs << " l_rec " << fmt(last.l_rec, 3) << " l_adv " << fmt(last.l_adv, 3)
               << " l_dis " << fmt(last.l_dis, 3) << " lambda " << fmt(last.lambda, 2);
        bar.advance(1, status.str());
      }
      const double n = static_cast<double>(spe - done_in_epoch);
      last_dev = trainer.dev_l1();
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      {
        std::ofstream csv(csv_path, std::ios::app);
        csv << epoch + 1 << "," << trainer.steps_done() << "," << fmt(sum.l_rec / n, 6) << "," << fmt(sum.l_adv / n, 6) << ","
            << fmt(sum.l_dis / n, 6) << "," << fmt(sum.dis_r2 / n, 6) << "," << fmt(last.lambda, 4) << "," << last.lr << "," << fmt(last_dev, 4) << ","
            << fmt(baseline, 4) << "," << fmt(seconds, 1) << "\n";
      }
      hash = trainer.save(a.out);
      log_info("train: epoch " + std::to_string(epoch + 1) + "/" + std::to_string(config.epochs) + " l_rec " + fmt(sum.l_rec / n, 4) +
               ", fader: discriminator R^2 " + fmt(sum.dis_r2 / n, 3) + ", L_adv " + fmt(sum.l_adv / n, 4) + " (lambda " +
               fmt(last.lambda, 3) + "); dev L1 " + fmt(last_dev, 3));
      log_debug("train: checkpoint " + hash);
    }
    bar.finish();
  }
  // Nothing trained (a resume of a finished run): the checkpoint is left as it is, byte for byte, so
  // that style banks built with it stay valid.
  if (hash.empty()) hash = a.resume ? read_checkpoint_info(a.out).content_hash : trainer.save(a.out);
  if (std::isnan(last_dev)) last_dev = trainer.dev_l1();
  const FaderProbeResult probe = trainer.fader_probe();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  log_info("train: done in " + fmt(seconds, 1) + " s; dev L1 " + fmt(last_dev, 3) + " (pose/normalize px) vs mean-pose baseline " +
           fmt(baseline, 3) + "; fader probe R^2 of the speaker style from h_content " + fmt(probe.r2_from_content, 3) +
           ", from h_style " + fmt(probe.r2_from_style, 3) + " (" + std::to_string(probe.segments) + " segments)");
  log_info("train: wrote " + a.out + " (content hash " + hash + ") and " + csv_path.string());
  std::cout << "model " << a.out << "\nhash " << hash << "\ndev_l1 " << fmt(last_dev, 4) << "\nmean_pose_dev_l1 " << fmt(baseline, 4)
            << "\nfader_r2_content " << fmt(probe.r2_from_content, 4) << "\nfader_r2_style " << fmt(probe.r2_from_style, 4)
            << "\nseconds " << fmt(seconds, 1) << "\nlosses " << csv_path.string() << "\n";
  return failures.empty() ? kExitOk : kExitFailures;
}

}  // namespace

void add_train_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<TrainArgs>();
  auto* cmd = app.add_subcommand(
      "train",
      "Train ZS-MSTM on a catalog's seen speakers. Writes MODEL (one checkpoint file: weights, config, joints,\n"
      "normalisation statistics, training manifest, content hash; rewritten after every epoch) and\n"
      "MODEL-without-extension.losses.csv (per epoch: step, l_rec, l_adv, l_dis, dis_r2, lambda, lr, dev_l1, dev_l1_mean_pose).");
  cmd->add_option("--db", args->db, "Catalog written by `zsm-pipeline ingest`")->required();
  cmd->add_option("--config", args->config, "cpu, paper, or a JSON file (copy configs/cpu.json and edit it)")->capture_default_str();
  cmd->add_option("--out", args->out, "Checkpoint file to write, e.g. models/cpu.zsm")->required();
  cmd->add_option("--epochs", args->epochs, "Epochs in total (default: the config's)");
  cmd->add_option("--threads", args->threads, "libtorch threads (default: all cores)");
  cmd->add_option("--device", args->device, "cpu or cuda (cuda needs a libtorch built with CUDA)")
      ->check(CLI::IsMember({"cpu", "cuda"}))
      ->capture_default_str();
  cmd->add_flag("--resume", args->resume, "Continue the run saved in --out (same --config), up to --epochs");
  cmd->add_option("--style-modalities", args->style_modalities,
                  "Modalities the style encoder reads, comma-separated subset of text,speech,pose (the paper's ablations)")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of initialisation, batch order and style partners")->capture_default_str();
  cmd->add_option("--corpus-root", args->corpus_root,
                  "Where the catalogued corpus is now, when it moved without its catalog (default: the folder ingest "
                  "recorded, else the same place relative to the catalog)");
  cmd->add_option("--speakers-manifest", args->speakers_manifest,
                  "speakers.csv (speaker,condition seen|unseen); default <corpus_root>/manifests/speakers.csv");
  cmd->callback([args, &exit_status] { exit_status = run_train(*args); });
}

}  // namespace zsm::cli
