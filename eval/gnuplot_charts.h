#pragma once
// PNG charts like the paper's Figures 5 (seen targets) and 6 (unseen targets): per
// behaviour-dynamics metric one pair of bars, Dist.(Source, Target) and Dist.(Model, Target) as
// shares of their sum, the model's bar with its 95 % interval. Drawn by Debian's gnuplot, run as
// a child process on a script we write beside the PNG (so a chart can be redrawn or restyled by
// hand). No rasterising of our own.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace zsm {

// The gnuplot script of one condition's chart ("seen" | "unseen"), writing `png_path`; empty when
// the report has no figures of the model for that condition.
std::string distance_chart_script(const nlohmann::ordered_json& report, const std::string& condition,
                                  const std::string& png_path, const std::string& model = "model");

struct ChartOutcome {
  std::vector<std::string> files;  // PNGs written (file names inside the folder)
  std::string problem;             // empty when every chart was drawn; else what went wrong
};

// Removes the charts an earlier run left in `dir` (figure5_seen, figure6_unseen: .png, .gp,
// .gnuplot.log), which would pass for a new report's; draw_distance_charts starts with it.
void remove_distance_charts(const std::string& dir);

// Writes figure5_seen.png / figure6_unseen.png and their .gp scripts (output named relative to the
// script's folder) into `dir`: drawn in <dir>/.charts.pending, then put in place of the earlier
// run's, so a run killed while drawing leaves them. `gnuplot`: a
// program name looked up in PATH, or a path. Never throws for a missing or failing gnuplot: says
// so in `problem` (the caller reports it and carries on).
ChartOutcome draw_distance_charts(const nlohmann::ordered_json& report, const std::string& dir,
                                  const std::string& gnuplot = "gnuplot", const std::string& model = "model");

// The program's full path when it can be run (PATH lookup for a bare name), else empty.
std::string find_program(const std::string& name);

}  // namespace zsm
