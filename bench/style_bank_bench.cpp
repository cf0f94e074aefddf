// Style bank at scale: fills a bank with N segment vectors (default 1,000,000) of the cpu config's
// style width (1,000 vectors per speaker, 10 speakers per transaction, as `style build` writes
// them), and prints the insert time, the file size, the time to load the contiguous matrix, and the
// exact top-10 latency of the matrix scan two ways (cblas_sgemv, as `style query --segments` does,
// and a plain loop) with Google Benchmark, the time to write the bank's rows file (what `style
// build` does last), then the latency of `zsm-pipeline style query` as a whole process on that bank
// (over speakers; over every segment with the rows file mapped, and without it, read from SQLite).
//
//   style_bank_bench [--vectors N] [--dim D] [--dir PATH] [--keep] [google benchmark flags]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "eval/cosine_top_k.h"
#include "model/model_config.h"
#include "pipeline/style_bank_rows.h"
#include "pipeline/style_queries.h"
#include "storage/style_bank.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Setup {
  std::size_t vectors = 1'000'000;
  std::size_t dim = static_cast<std::size_t>(zsm::ModelConfig::cpu().style_dim());
  fs::path dir;
  bool keep = false;
};

Setup parse(int& argc, char** argv) {
  Setup s;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--vectors" && i + 1 < argc) s.vectors = std::stoul(argv[++i]);
    else if (a == "--dim" && i + 1 < argc) s.dim = std::stoul(argv[++i]);
    else if (a == "--dir" && i + 1 < argc) s.dir = argv[++i];
    else if (a == "--keep") s.keep = true;
    else argv[out++] = argv[i];  // left for Google Benchmark
  }
  argc = out;
  if (s.dir.empty()) s.dir = fs::temp_directory_path() / ("zsm_style_bank_bench_" + std::to_string(::getpid()));
  return s;
}

// Speakers of 1,000 vectors each: a speaker direction plus noise, so that queries have structure.
void fill(zsm::StyleBank& bank, const Setup& s) {
  constexpr std::size_t kPerSpeaker = 1000, kSpeakersPerTransaction = 10;
  const zsm::StyleBankModel model{"0123456789abcdef0123456789abcdef", "text,speech,pose", s.dim};
  std::mt19937 rng(1);
  std::normal_distribution<float> g(0.f, 1.f);
  std::size_t written = 0, speaker = 0;
  while (written < s.vectors) {
    std::vector<zsm::StyleBankSpeakerRecord> batch;
    for (std::size_t t = 0; t < kSpeakersPerTransaction && written < s.vectors; ++t, ++speaker) {
      zsm::StyleBankSpeakerRecord r;
      char name[16];
      std::snprintf(name, sizeof name, "s%05zu", speaker);
      r.speaker = name;
      r.condition = speaker % 10 == 9 ? "unseen" : "seen";
      r.origin = "catalog";
      std::vector<float> centre(s.dim);
      for (auto& x : centre) x = g(rng);
      const std::size_t n = std::min(kPerSpeaker, s.vectors - written);
      for (std::size_t i = 0; i < n; ++i) {
        zsm::StyleBankSegmentVector v;
        v.interval_id = r.speaker + "_" + std::to_string(i / 20);
        v.first_frame = 10 * (i % 20);
        v.split = "train";
        v.values.resize(s.dim);
        for (std::size_t c = 0; c < s.dim; ++c) v.values[c] = centre[c] + 0.7f * g(rng);
        r.vectors.push_back(std::move(v));
      }
      r.source_segments = n;
      written += n;
      batch.push_back(std::move(r));
    }
    bank.put_speakers(model, batch);
  }
}

std::uintmax_t bank_bytes(const fs::path& bank) {
  std::uintmax_t total = 0;
  for (const char* suffix : {"", "-wal", "-shm"}) {
    std::error_code ec;
    const auto n = fs::file_size(bank.string() + suffix, ec);
    if (!ec) total += n;
  }
  return total;
}

// The plain loop: dot products with 8 independent accumulators (vectorisable without -ffast-math).
std::vector<zsm::ScoredRow> plain_top_k(const zsm::Array2D<float>& unit_rows, const std::vector<float>& q, std::size_t k) {
  std::vector<float> scores(unit_rows.rows);
  const std::size_t d = unit_rows.cols, d8 = d / 8 * 8;
  for (std::size_t r = 0; r < unit_rows.rows; ++r) {
    const float* p = unit_rows.row(r);
    float acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (std::size_t c = 0; c < d8; c += 8)
      for (std::size_t j = 0; j < 8; ++j) acc[j] += p[c + j] * q[c + j];
    float sum = 0;
    for (std::size_t c = d8; c < d; ++c) sum += p[c] * q[c];
    for (const float a : acc) sum += a;
    scores[r] = sum;
  }
  std::vector<std::size_t> order(scores.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  k = std::min(k, order.size());
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k), order.end(),
                    [&](std::size_t a, std::size_t b) { return scores[a] > scores[b] || (scores[a] == scores[b] && a < b); });
  std::vector<zsm::ScoredRow> out;
  for (std::size_t i = 0; i < k; ++i) out.push_back({order[i], scores[order[i]]});
  return out;
}

double process_seconds(const std::string& command, int repeats) {
  double best = 1e30;
  for (int i = 0; i < repeats; ++i) {
    const auto t = Clock::now();
    if (std::system((command + " > /dev/null").c_str()) != 0) {
      std::fprintf(stderr, "failed: %s\n", command.c_str());
      return -1;
    }
    best = std::min(best, seconds_since(t));
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const Setup s = parse(argc, argv);
  // Google Benchmark's flags (and --help, which exits) are read before the bank is written, so
  // that --help leaves no 2 GB bank behind in the temporary folder.
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--help")
      std::printf("style_bank_bench [--vectors N] [--dim D] [--dir DIR] [--keep] [Google Benchmark flags]\n"
                  "  a bank of N generated style vectors of D floats (default 1000000 x the cpu config's h_style width)\n"
                  "  in DIR (default a temporary folder, removed at the end unless --keep)\n");
  benchmark::Initialize(&argc, argv);
  fs::create_directories(s.dir);
  const fs::path bank_path = s.dir / "bank.db";
  fs::remove(bank_path);
  std::printf("style bank bench: %zu vectors of %zu floats (the cpu config's h_style has %d), %s\n", s.vectors, s.dim,
              zsm::ModelConfig::cpu().style_dim(), bank_path.c_str());

  auto t = Clock::now();
  {
    zsm::StyleBank bank = zsm::StyleBank::open(bank_path.string());
    fill(bank, s);
  }
  const double insert_s = seconds_since(t);
  const auto bytes = bank_bytes(bank_path);
  std::printf("insert: %.1f s (%.0f vectors/s); bank on disk %.1f MiB (%.0f bytes per vector; raw floats %zu)\n", insert_s,
              static_cast<double>(s.vectors) / insert_s, static_cast<double>(bytes) / (1024.0 * 1024.0),
              static_cast<double>(bytes) / static_cast<double>(s.vectors), 4 * s.dim);

  const zsm::StyleBank bank = zsm::StyleBank::open_read_only(bank_path.string());
  const std::string rows_file = zsm::style_bank_rows_file_path(bank_path.string());
  t = Clock::now();
  if (!zsm::StyleBankRows::refresh(bank)) std::fprintf(stderr, "warning: the rows file %s was not written\n", rows_file.c_str());
  const double rows_write_s = seconds_since(t);
  std::printf("rows file (unit rows, what `style build` writes last): %.2f s, %.1f MiB\n", rows_write_s,
              static_cast<double>(fs::file_size(rows_file)) / (1024.0 * 1024.0));
  t = Clock::now();
  const zsm::StyleBankRows mapped = zsm::StyleBankRows::load(bank, false);
  std::printf("rows file mapped in-process: %.3f s (%s)\n", seconds_since(t), mapped.mapped() ? "mapped" : "NOT mapped");
  t = Clock::now();
  zsm::StyleBankMatrix m = bank.matrix();
  const double load_s = seconds_since(t);
  t = Clock::now();
  m = bank.matrix();
  const double reload_s = seconds_since(t);
  t = Clock::now();
  zsm::normalize_rows(m.values);
  const double norm_s = seconds_since(t);
  std::printf("load matrix (one pass over the blobs): %.2f s, again %.2f s; normalise rows: %.3f s\n", load_s, reload_s, norm_s);

  std::mt19937 rng(9);
  std::normal_distribution<float> g(0.f, 1.f);
  std::vector<float> q(s.dim);
  for (auto& x : q) x = g(rng);
  // Both scans must agree before either is timed.
  const auto a = zsm::cosine_top_k(m.values, q, 10), b = plain_top_k(m.values, q, 10);
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].row != b[i].row) std::printf("warning: sgemv and plain loop disagree at rank %zu (ties or rounding)\n", i);

  benchmark::RegisterBenchmark("top10_exact_sgemv", [&](benchmark::State& st) {
    for (auto _ : st) benchmark::DoNotOptimize(zsm::cosine_top_k(m.values, q, 10));
    st.counters["vectors"] = static_cast<double>(m.values.rows);
  })->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("top10_exact_plain_loop", [&](benchmark::State& st) {
    for (auto _ : st) benchmark::DoNotOptimize(plain_top_k(m.values, q, 10));
    st.counters["vectors"] = static_cast<double>(m.values.rows);
  })->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("top10_exact_sgemv_mapped_rows", [&](benchmark::State& st) {
    for (auto _ : st) benchmark::DoNotOptimize(zsm::cosine_top_k(mapped.unit_rows(), mapped.rows(), mapped.cols(), q, 10));
    st.counters["vectors"] = static_cast<double>(mapped.rows());
  })->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("top10_speakers_of_bank", [&](benchmark::State& st) {
    for (auto _ : st) benchmark::DoNotOptimize(zsm::nearest_speakers(bank, q, 10));
  })->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();

  const std::string bin = ZSM_BINARY;
  const double proc_speakers = process_seconds(bin + " -q style query --bank " + bank_path.string() + " --speaker s00000 --k 10", 3);
  const std::string segments_query = bin + " -q style query --bank " + bank_path.string() + " --speaker s00000 --segments --k 10";
  const double proc_segments = process_seconds(segments_query, 3);
  fs::remove(rows_file);  // the first query after another program's write: read from SQLite, file rewritten
  const double proc_segments_no_file = process_seconds(segments_query, 1);
  const double proc_segments_again = process_seconds(segments_query, 1);
  const double proc_version = process_seconds(bin + " --version", 3);
  std::printf("`zsm-pipeline style query` as a whole process: over speakers %.2f s; over all %zu segments %.2f s with the rows "
              "file mapped, %.2f s without it (read from SQLite, file rewritten), %.2f s after (start-up alone, --version: %.2f s)\n",
              proc_speakers, s.vectors, proc_segments, proc_segments_no_file, proc_segments_again, proc_version);
  if (!s.keep) fs::remove_all(s.dir);
  return 0;
}
