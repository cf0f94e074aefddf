// Placeholder until the synth-corpus subcommand lands; replaced by its own implementation.
#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "core/error.h"
#include "core/log.h"

namespace zsm::cli {

void add_synth_corpus_command(CLI::App& app, int& exit_status) {
  auto* cmd = app.add_subcommand("synth-corpus", "(not built yet)");
  cmd->callback([&exit_status] {
    log_error("synth-corpus: not implemented yet");
    exit_status = kExitFailures;
  });
}

}  // namespace zsm::cli
