// zsm-pipeline: zero-shot multimodal style transfer for gesture synthesis (ZS-MSTM), as an offline
// batch pipeline. Each subcommand lives in its own file; this file only wires them.
#include <CLI/CLI.hpp>

#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

#include "cli/commands.h"
#include "cli/omp_wait_policy.h"
#include "core/blas_check.h"
#include "core/error.h"
#include "core/json_text.h"
#include "core/log.h"

namespace {

// For CLI11's "A subcommand is required" when a word was given (`zsm-pipeline ingst`, `style lst`):
// the word that is no command, and the commands there are. Empty when no such word.
std::string unknown_command(CLI::App& app, int argc, char** argv) {
  const auto all = [](CLI::App*) { return true; };
  CLI::App* at = &app;
  std::string path = "zsm-pipeline";
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') continue;
    const auto subs = at->get_subcommands(all);
    if (subs.empty()) return "";  // a positional argument of a command
    CLI::App* next = nullptr;
    std::string names;
    for (CLI::App* s : subs) {
      if (s->get_name() == word) next = s;
      names += (names.empty() ? "" : ", ") + s->get_name();
    }
    if (next == nullptr) return path + ": \"" + word + "\" is no command (the commands: " + names + ")";
    at = next;
    path += " " + word;
  }
  return "";
}

// With --json, a command that fails as a whole still prints one JSON object on stdout, so that a
// script reading it gets the reason rather than nothing.
void print_json_failure(int argc, char** argv, const std::string& error) {
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--json") {
      std::cout << zsm::json_text(nlohmann::json{{"ok", false}, {"error", error}}) << std::endl;
      return;
    }
}

// An option given an empty value (`--out ''`, an unset shell variable) names no file and no
// setting: said as a usage error before any work, not as the filesystem's "Invalid argument []".
// render's --label is the one exception: one per --poses, in order, and '' keeps a track's default.
void refuse_empty_values(const CLI::App& app) {
  for (const CLI::Option* option : app.get_options()) {
    if (option->count() == 0 || option->get_expected_min() == 0) continue;  // flags take no value
    if (option->get_name() == "--label") continue;
    for (const std::string& value : option->results())
      if (value.empty())
        throw CLI::ValidationError(option->get_name(), "is given an empty value: give one, or leave the option out");
  }
  // Every subcommand and option group (groups are unnamed subcommands); those not used hold no values.
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) refuse_empty_values(*sub);
}

}  // namespace

int main(int argc, char** argv) {
  zsm::cli::reexec_with_passive_omp_wait_policy_if_needed(argc, argv);
  CLI::App app{
      "zsm-pipeline: turn corpora of people speaking into stylized gesture animation (ZS-MSTM).\n"
      "Ingest PATS-layout corpora or raw speaker videos, train the model, transfer any speaker's style."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "zsm-pipeline 0.1.0");
  bool quiet = false;
  bool verbose = false;
  app.add_flag("-q,--quiet", quiet, "No progress or info lines on stderr: only warnings and errors");
  app.add_flag("-v,--verbose", verbose, "Debug logging on stderr");
  // -q and -v anywhere on the line (`zsm-pipeline synthesize ... -q`), not only before the command.
  app.fallthrough();
  app.parse_complete_callback([&] {
    refuse_empty_values(app);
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
    // Only CLI11's "A subcommand is required" can mean a mistyped command; a missing option's
    // RequiredError ("--pairs is required") is said as it is.
    const bool wants_command =
        dynamic_cast<const CLI::RequiredError*>(&e) != nullptr && std::string(e.what()).find("subcommand") != std::string::npos;
    if (const std::string unknown = wants_command ? unknown_command(app, argc, argv) : ""; !unknown.empty()) {
      std::cerr << unknown << "\nRun with --help for more information.\n";
      print_json_failure(argc, argv, unknown);
      return zsm::kExitUsage;
    }
    app.exit(e);
    print_json_failure(argc, argv, e.what());
    return zsm::kExitUsage;
  } catch (const zsm::Error& e) {
    zsm::log_error(e.what());
    print_json_failure(argc, argv, e.what());
    return zsm::kExitFailures;
  } catch (const std::filesystem::filesystem_error& e) {
    // A folder that cannot be made or written (--out naming a file, no permission): the user's to fix.
    zsm::log_error(e.what());
    print_json_failure(argc, argv, e.what());
    return zsm::kExitFailures;
  } catch (const std::exception& e) {
    zsm::log_error(std::string("internal error: ") + e.what());
    print_json_failure(argc, argv, std::string("internal error: ") + e.what());
    return zsm::kExitFailures;
  }
  return exit_status;
}
