// Placeholder until the ingest subcommand lands; replaced by its own implementation.
#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "core/error.h"
#include "core/log.h"

namespace zsm::cli {

void add_ingest_command(CLI::App& app, int& exit_status) {
  auto* cmd = app.add_subcommand("ingest", "(not built yet)");
  cmd->callback([&exit_status] {
    log_error("ingest: not implemented yet");
    exit_status = kExitFailures;
  });
}

}  // namespace zsm::cli
