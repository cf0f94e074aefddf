// Times the default synthetic corpus (22 speakers x 1.4 minutes, no --video; mp3 files included)
// on this machine and prints the figure, then the behaviour metrics of each speaker's poses, so
// the size of the style differences can be seen next to the speed. Plain main: one run is the
// measurement (run it on an idle machine; the bar is under 60 s on 2 cores).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <thread>

#include "eval/behaviour_metrics.h"
#include "pose/pats_skeleton.h"
#include "storage/intervals_csv.h"
#include "storage/pats_h5.h"
#include "synth/synthetic_corpus.h"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const fs::path out = argc > 1 ? fs::path(argv[1]) : fs::temp_directory_path() / "zsm_synth_bench";
  fs::remove_all(out);
  zsm::synth::SynthCorpusOptions o;
  o.out_dir = out.string();
  o.progress = false;
  const auto t0 = std::chrono::steady_clock::now();
  const zsm::synth::SynthCorpusReport r = zsm::synth::generate_synthetic_corpus(o);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("synth-corpus default (%d speakers x %.1f min, seed %llu, no video, with mp3), %u hardware threads\n",
              o.speakers, o.minutes_per_speaker, static_cast<unsigned long long>(o.seed), std::thread::hardware_concurrency());
  std::printf("  wall %.2f s for %zu intervals, %.1f min of speech (%.0fx real time), %zu counterfactuals\n", seconds,
              r.intervals, r.audio_seconds / 60, r.audio_seconds / seconds, r.counterfactuals);

  // Per-speaker behaviour metrics of pose/normalize on the 11 default joints (means over intervals).
  const auto csv = zsm::read_intervals_csv((out / "cmu_intervals_df.csv").string());
  std::map<std::string, std::pair<zsm::BehaviourMetrics, int>> per_speaker;
  for (const auto& row : csv.rows) {
    const auto iv = zsm::read_pats_interval((out / "processed" / row.speaker / (row.interval_id + ".h5")).string(),
                                            {zsm::pats_key::kPoseNormalize});
    const auto m = zsm::compute_behaviour_metrics(*iv.pose_normalize, zsm::default_model_joints());
    auto& [sum, n] = per_speaker[row.speaker];
    sum.velocity += m.velocity, sum.jerk += m.jerk, sum.wrist_velocity += m.wrist_velocity,
        sum.wrist_jerk += m.wrist_jerk, sum.bbox_perimeter += m.bbox_perimeter;
    ++n;
  }
  std::printf("  %-12s %10s %12s %14s %12s %10s\n", "speaker", "velocity", "jerk", "wrist_velocity", "wrist_jerk", "bbox");
  for (const auto& [speaker, v] : per_speaker) {
    const double n = v.second;
    std::printf("  %-12s %10.1f %12.0f %14.1f %12.0f %10.1f\n", speaker.c_str(), v.first.velocity / n, v.first.jerk / n,
                v.first.wrist_velocity / n, v.first.wrist_jerk / n, v.first.bbox_perimeter / n);
  }
  fs::remove_all(out);
  return 0;
}
