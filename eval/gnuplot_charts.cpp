#include "eval/gnuplot_charts.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/text_case.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

double value_or_nan(const json& v) { return v.is_number() ? v.get<double>() : std::nan(""); }

// Runs `program script` with stdout and stderr into `log`; what went wrong, or empty.
std::string run_gnuplot(const std::string& program, const std::string& script, const std::string& log, const std::string& cwd) {
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return "cannot start " + program + " (fork failed)";
  if (pid == 0) {
    // Ends with evaluate (a killed run left gnuplot running); in the script's folder, whose
    // relative output name it writes.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    if (chdir(cwd.c_str()) != 0) _exit(126);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    const char* argv[] = {program.c_str(), script.c_str(), nullptr};
    execv(program.c_str(), const_cast<char* const*>(argv));
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return "lost the gnuplot child process";
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  return program + " failed on " + script + " (" +
         (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status)) : std::string("killed by a signal")) +
         "): " + ss.str().substr(0, 400);
}

}  // namespace

std::string find_program(const std::string& name) {
  if (name.empty()) return "";
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path p = fs::path(dir.empty() ? "." : dir) / name;
    if (access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

std::string distance_chart_script(const json& report, const std::string& condition, const std::string& png_path,
                                  const std::string& model) {
  if (!report.contains("conditions") || !report["conditions"].contains(condition)) return "";
  const auto& g = report["conditions"][condition];
  if (!g["behaviour"].contains(model)) return "";
  const auto& per = g["behaviour"][model];
  std::ostringstream s;
  s << "# Drawn by zsm-pipeline evaluate: " << condition << " targets, n = " << g["n"].dump() << " pairs\n";
  s << "set terminal pngcairo size 1100,520 font 'sans,11'\n";
  s << "set output '" << png_path << "'\n";
  s << "set title 'Distances to the target style, " << condition << " target speakers (n = " << g["n"].dump()
    << " pairs)'\n";
  s << "set ylabel 'share of the total distance (%)'\nset yrange [0:100]\nset grid ytics\n";
  s << "set style data histograms\nset style histogram errorbars gap 2 lw 1\nset style fill solid 0.8 border -1\n";
  s << "set boxwidth 0.9\nset xtics rotate by -25 noenhanced\nset key top right\n";
  s << "set arrow from graph 0, first 30 to graph 1, first 30 nohead dt 2 lc rgb '#555555'\n";
  s << "$data << EOD\n";
  s << "# metric source source_low source_high model model_low model_high\n";
  for (const auto& m : report["metrics"]) {
    const auto& e = per[m.get<std::string>()]["share"];
    const double v = value_or_nan(e["value"]), lo = value_or_nan(e["low"]), hi = value_or_nan(e["high"]);
    const auto out = [&](double x) {
      if (std::isnan(x)) s << " NaN";
      else s << " " << 100 * x;
    };
    s << m.get<std::string>();
    // The source's share is 1 - the model's, over the same resamples: its interval mirrors.
    out(1 - v), out(1 - hi), out(1 - lo), out(v), out(lo), out(hi);
    s << "\n";
  }
  s << "EOD\n";
  s << "plot $data using 2:3:4:xtic(1) title 'Dist.(Source, Target)' lc rgb '#d08c60', \\\n"
    << "     '' using 5:6:7 title 'Dist.(" << model << ", Target)' lc rgb '#4c72b0'\n";
  return s.str();
}

namespace {
constexpr std::pair<const char*, const char*> kCharts[] = {{"seen", "figure5_seen"}, {"unseen", "figure6_unseen"}};
}  // namespace

void remove_distance_charts(const std::string& dir) {
  for (const auto& [cond, file] : kCharts)
    for (const char* ext : {".png", ".gp", ".gnuplot.log"}) {
      std::error_code ec;
      fs::remove(fs::path(dir) / (std::string(file) + ext), ec);
    }
}

ChartOutcome draw_distance_charts(const json& report, const std::string& dir, const std::string& gnuplot,
                                  const std::string& model) {
  ChartOutcome out;
  // Drawn aside, in a staging folder, then put in place: an earlier run's charts in a reused folder
  // would pass for this report's (a condition it lacks, or no gnuplot now), so they go, but only
  // once the new ones are drawn (a run killed while drawing leaves the earlier report whole).
  const fs::path staging = fs::absolute(dir) / ".charts.pending";  // absolute: gnuplot runs in it
  std::error_code ec;
  fs::remove_all(staging, ec);
  std::string program = find_program(gnuplot);
  if (!program.empty()) program = fs::absolute(program).string();  // the child runs in the staging folder
  fs::create_directories(staging);
  std::vector<std::string> scripts;
  for (const auto& [cond, name] : kCharts) {
    const std::string file = name;
    // The script names its output relative to its own folder: it draws wherever the folder is moved.
    const std::string script = distance_chart_script(report, cond, file + ".png", model);
    if (script.empty()) continue;
    const std::string gp = (staging / (file + ".gp")).string();
    std::ofstream(gp) << script;
    scripts.push_back(file + ".gp");
    if (program.empty()) continue;  // the scripts are still this report's: gnuplot can draw them later
    // Named where the files will be.
    const std::string problem =
        replace_all(run_gnuplot(program, gp, (staging / (file + ".gnuplot.log")).string(), staging.string()), staging.string(), dir);
    const fs::path png = staging / (file + ".png");
    if (!problem.empty()) {
      if (!out.problem.empty()) out.problem += "; ";
      out.problem += problem;
      continue;
    }
    if (!fs::exists(png) || fs::file_size(png) == 0) {
      out.problem += (out.problem.empty() ? "" : "; ") + program + " wrote no " + (fs::path(dir) / (file + ".png")).string();
      continue;
    }
    fs::remove(staging / (file + ".gnuplot.log"));
    out.files.push_back(file + ".png");
  }
  if (program.empty()) {
    std::string listed;
    for (const auto& s : scripts) listed += (listed.empty() ? "" : " ") + s;
    out.problem = "gnuplot (" + gnuplot + ") was not found: no charts drawn (install it: scripts/setup.sh, Debian package gnuplot-nox" +
                  (scripts.empty() ? std::string(")") : "; then `cd '" + dir + "' && gnuplot " + listed + "` draws them)");
  }
  remove_distance_charts(dir);
  for (const auto& e : fs::directory_iterator(staging, ec)) fs::rename(e.path(), fs::path(dir) / e.path().filename(), ec);
  fs::remove_all(staging, ec);
  return out;
}

}  // namespace zsm
