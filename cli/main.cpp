// zsm-pipeline: zero-shot multimodal style transfer for gesture synthesis (ZS-MSTM), as an offline
// batch pipeline. Each subcommand lives in its own file; this file only wires them.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "cli/commands.h"
#include "cli/omp_wait_policy.h"
#include "core/blas_check.h"
#include "core/error.h"
#include "core/log.h"

int main(int argc, char** argv) {
  zsm::cli::reexec_with_passive_omp_wait_policy_if_needed(argc, argv);
  CLI::App app{
      "zsm-pipeline: turn corpora of people speaking into stylized gesture animation (ZS-MSTM).\n"
      "Ingest PATS-layout corpora or raw speaker videos, train the model, transfer any speaker's style."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "zsm-pipeline 0.1.0");
  bool quiet = false;
  bool verbose = false;
  app.add_flag("-q,--quiet", quiet, "Only errors on stderr");
  app.add_flag("-v,--verbose", verbose, "Debug logging on stderr");
  app.parse_complete_callback([&] {
    zsm::set_log_level(quiet ? zsm::LogLevel::kQuiet : (verbose ? zsm::LogLevel::kDebug : zsm::LogLevel::kInfo));
    // libtorch runs on whatever libblas.so.3 resolves to: say so when it is the slow reference one.
    zsm::warn_if_reference_blas();
  });

  int exit_status = zsm::kExitOk;
  zsm::cli::add_ingest_command(app, exit_status);
  zsm::cli::add_catalog_command(app, exit_status);
  zsm::cli::add_features_command(app, exit_status);
  zsm::cli::add_synth_corpus_command(app, exit_status);
  zsm::cli::add_corpus_floor_command(app, exit_status);
  zsm::cli::add_train_command(app, exit_status);
  zsm::cli::add_synthesize_command(app, exit_status);
  zsm::cli::add_style_command(app, exit_status);
  zsm::cli::add_render_command(app, exit_status);
  zsm::cli::add_evaluate_command(app, exit_status);
  zsm::cli::add_study_command(app, exit_status);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return zsm::kExitUsage;
  } catch (const zsm::Error& e) {
    zsm::log_error(e.what());
    return zsm::kExitFailures;
  } catch (const std::exception& e) {
    zsm::log_error(std::string("internal error: ") + e.what());
    return zsm::kExitFailures;
  }
  return exit_status;
}
