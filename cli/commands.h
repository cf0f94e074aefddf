#pragma once
// One function per subcommand, each in its own cli/<name>_command.cpp. Each adds its subcommand to
// the app; its callback stores the exit status in `exit_status` (see core/error.h ExitStatus).
namespace CLI {
class App;
}

namespace zsm::cli {

void add_ingest_command(CLI::App& app, int& exit_status);
void add_catalog_command(CLI::App& app, int& exit_status);
void add_features_command(CLI::App& app, int& exit_status);
void add_synth_corpus_command(CLI::App& app, int& exit_status);
void add_corpus_floor_command(CLI::App& app, int& exit_status);
void add_train_command(CLI::App& app, int& exit_status);
void add_synthesize_command(CLI::App& app, int& exit_status);
void add_style_command(CLI::App& app, int& exit_status);
void add_render_command(CLI::App& app, int& exit_status);
void add_evaluate_command(CLI::App& app, int& exit_status);
void add_study_command(CLI::App& app, int& exit_status);

}  // namespace zsm::cli
