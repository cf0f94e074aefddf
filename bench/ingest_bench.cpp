// Ingest throughput: generates a PATS-layout corpus (default 1000 intervals of 160 frames, the
// PATS mean of 10.7 s, every key at PATS shapes), ingests it with jobs 1 and jobs 2 (fresh catalog
// each time, the same code path as `zsm-pipeline ingest --jobs N`), reading in worker processes
// (what ingest does) and, for comparison, in threads of this process, and prints intervals per
// second and the speed-up. Then a serial breakdown of where one interval's time goes (the old path: HDF5
// copies every dataset out, then validation; and ingest's path: probe_pats_image checks in place).
//
//   ingest_bench [--intervals N] [--frames T] [--repeats R] [--jobs-max J] [--dir PATH] [--keep]
//                [--workers-only] [--in-flight K] [--cold]
// --in-flight K: files sent to each worker ahead of its answers (the pool's default is 4; 1 is a
// plain request/answer). --cold: every timed run starts with an empty page cache (root: writes
// /proc/sys/vm/drop_caches), so the files come from the disk, as on a first ingest of a corpus.
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/content_hash.h"
#include "core/log.h"
#include "nodes/interval_read_node.h"
#include "pipeline/ingest_graph.h"
#include "storage/pats_corpus_listing.h"
#include "storage/intervals_csv.h"
#include "storage/pats_h5.h"
#include "storage/pats_validation.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// CPU time of this process (RUSAGE_SELF) or of its reaped children (RUSAGE_CHILDREN: the ingest
// worker processes, reaped at the end of each run).
double cpu_seconds(int who = RUSAGE_SELF) {
  rusage u{};
  getrusage(who, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double load_average() {
  double load = -1;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &load) != 1) load = -1;
    std::fclose(f);
  }
  return load;
}

zsm::PatsInterval make_interval(std::size_t frames, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double seconds = static_cast<double>(frames) / zsm::kPatsFps;
  zsm::PatsInterval iv;
  zsm::Array2D<double> data(frames, zsm::kPatsPoseColumns);
  for (auto& v : data.values) v = 20.0 * noise(rng);
  iv.pose_normalize = data;
  iv.pose_confidence = zsm::Array2D<double>(frames, zsm::kPatsPoseColumns, 0.9);
  iv.pose_data = std::move(data);
  zsm::Array2D<float> m400(static_cast<std::size_t>(std::lround(seconds * 100)), zsm::kLogMel400Bins);
  for (auto& v : m400.values) v = static_cast<float>(noise(rng) - 5);
  iv.log_mel_400 = std::move(m400);
  zsm::Array2D<float> m512(1 + static_cast<std::size_t>(seconds * 44100 / 512), zsm::kLogMel512Bins);
  for (auto& v : m512.values) v = static_cast<float>(noise(rng) - 8);
  iv.log_mel_512 = std::move(m512);
  iv.silence = std::vector<std::int64_t>(2 * frames, 0);
  zsm::Array2D<float> bert(frames, zsm::kBertDim);
  for (auto& v : bert.values) v = static_cast<float>(0.1 * noise(rng));
  iv.text_bert = std::move(bert);
  iv.text_tokens = std::vector<std::int64_t>(frames, 1000);
  return iv;
}

void write_corpus(const fs::path& root, std::size_t n, std::size_t frames) {
  const char* speakers[] = {"oliver", "jon", "conan", "rock", "chemistry", "ellen", "almaram", "angelica", "seth", "bee"};
  std::vector<zsm::PatsInterval> templates;
  for (std::uint32_t s = 0; s < 4; ++s) templates.push_back(make_interval(frames, s + 1));
  std::vector<zsm::IntervalRow> rows;
  double t = 0;
  for (std::size_t i = 0; i < n; ++i) {
    zsm::IntervalRow row;
    row.interval_id = std::to_string(100000 + i);
    row.speaker = speakers[i % 10];
    row.split = i % 10 < 8 ? "train" : (i % 10 == 8 ? "dev" : "test");
    row.start_time = t;
    row.end_time = t + static_cast<double>(frames) / zsm::kPatsFps;
    t = row.end_time + 1;
    auto iv = templates[i % templates.size()];
    iv.pose_data->at(0, 1) = static_cast<double>(i);  // distinct content per interval
    zsm::write_pats_interval((root / "processed" / row.speaker / (row.interval_id + ".h5")).string(), iv);
    rows.push_back(row);
  }
  zsm::write_intervals_csv((root / "cmu_intervals_df.csv").string(), rows);
}

// Speed-up of a pure compute loop on 2 threads over 1: how many free cores this machine gave us
// right now (other jobs on a shared machine take their share). Near 2.0 on an idle 2-core machine.
double free_core_check() {
  const auto work = [](std::size_t iters) {
    volatile double sink = 0;
    double x = 1;
    for (std::size_t k = 0; k < iters; ++k) x = std::sqrt(x + static_cast<double>(k));
    sink = x;
    (void)sink;
  };
  constexpr std::size_t kIters = 40'000'000;
  auto t = Clock::now();
  work(2 * kIters);
  const double one = seconds_since(t);
  t = Clock::now();
  std::thread a(work, kIters), b(work, kIters);
  a.join();
  b.join();
  return one / seconds_since(t);
}

// The same for memory traffic: copying 64 MB buffers on 2 threads against 1. Reading files is
// mostly moving bytes (the kernel's copy, the hash, the finiteness scan), so this bounds what
// parallel reading can gain on this machine at this moment.
double memory_bandwidth_check() {
  constexpr std::size_t kBytes = 64u << 20;
  std::vector<char> a(kBytes, 1), b(kBytes, 2), c(kBytes, 3), d(kBytes, 4);
  const auto copy = [](std::vector<char>& to, const std::vector<char>& from) {
    for (int k = 0; k < 4; ++k) std::memcpy(to.data(), from.data(), from.size());
  };
  auto t = Clock::now();
  copy(b, a);
  copy(d, c);
  const double one = seconds_since(t);
  t = Clock::now();
  std::thread x([&] { copy(b, a); }), y([&] { copy(d, c); });
  x.join();
  y.join();
  return one / seconds_since(t);
}

// Empties the page cache (after writing back dirty pages); false when not permitted.
bool drop_page_cache() {
  ::sync();
  std::FILE* f = std::fopen("/proc/sys/vm/drop_caches", "w");
  if (f == nullptr) return false;
  const bool ok = std::fputs("1\n", f) >= 0;
  return std::fclose(f) == 0 && ok;
}

std::size_t arg(int argc, char** argv, const char* name, std::size_t fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return static_cast<std::size_t>(std::strtoull(argv[i + 1], nullptr, 10));
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = arg(argc, argv, "--intervals", 1000);
  const std::size_t frames = arg(argc, argv, "--frames", 160);
  const std::size_t repeats = arg(argc, argv, "--repeats", 5);
  const std::size_t jobs_max = arg(argc, argv, "--jobs-max", 2);
  const std::size_t in_flight = arg(argc, argv, "--in-flight", 0);
  bool only_workers = false;  // --workers-only: skip the in-process comparison and the breakdown
  bool cold = false;
  for (int i = 1; i < argc; ++i) {
    only_workers |= std::strcmp(argv[i], "--workers-only") == 0;
    cold |= std::strcmp(argv[i], "--cold") == 0;
  }
  fs::path dir = fs::temp_directory_path() / ("zsm_ingest_bench_" + std::to_string(::getpid()));
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--dir") == 0) dir = argv[i + 1];
  zsm::set_log_level(zsm::LogLevel::kQuiet);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path root = dir / "pats";

  auto t0 = Clock::now();
  write_corpus(root, n, frames);
  std::uintmax_t bytes = 0;
  for (const auto& e : fs::recursive_directory_iterator(root / "processed"))
    if (e.is_regular_file()) bytes += e.file_size();
  if (in_flight > 0) std::printf("worker processes get %zu files ahead of their answers\n", in_flight);
  if (cold) std::printf("every timed run starts with an empty page cache\n");
  std::printf("corpus: %zu intervals x %zu frames, %.1f MB of HDF5, written in %.1f s\n", n, frames,
              static_cast<double>(bytes) / 1e6, seconds_since(t0));

  // Warm the page cache once, so every timed run reads from memory alike.
  for (const auto& e : fs::recursive_directory_iterator(root / "processed"))
    if (e.is_regular_file()) (void)zsm::hash_file(e.path().string());

  std::printf("machine check: a compute loop on 2 threads runs %.2fx as fast as on 1 (2.0 = two free cores); "
              "memory copies %.2fx\n",
              free_core_check(), memory_bandwidth_check());
  // Each run: a fresh catalog, the same code as `zsm-pipeline ingest --jobs N`. Worker processes
  // are what ingest uses; threads (reading in this process) are shown for comparison.
  using ReadIn = zsm::IngestOptions::ReadIn;
  const std::pair<ReadIn, const char*> modes[] = {{ReadIn::kWorkerProcesses, "worker processes"},
                                                   {ReadIn::kThreads, "threads in-process"}};
  std::vector<std::vector<double>> best(2, std::vector<double>(jobs_max + 1, 1e30));
  for (std::size_t r = 0; r < repeats; ++r) {
    for (std::size_t m = 0; m < 2; ++m) {
      if (only_workers && m == 1) continue;
      for (std::size_t jobs = 1; jobs <= jobs_max; ++jobs) {
        zsm::IngestOptions o;
        o.root = root.string();
        o.db_path = (dir / ("bench_j" + std::to_string(jobs) + ".db")).string();
        for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(o.db_path + suffix);
        o.jobs = jobs;
        o.progress = false;
        o.read_in = modes[m].first;
        o.requests_per_worker = in_flight;
        if (cold && !drop_page_cache()) {
          std::fprintf(stderr, "ingest_bench: --cold needs root to write /proc/sys/vm/drop_caches\n");
          return 1;
        }
        const double load = load_average();
        const double cpu0 = cpu_seconds(), child0 = cpu_seconds(RUSAGE_CHILDREN);
        const auto start = Clock::now();
        const auto report = zsm::run_pats_ingest(o);
        const double s = seconds_since(start);
        const double cpu = cpu_seconds() - cpu0, child = cpu_seconds(RUSAGE_CHILDREN) - child0;
        if (report.intervals_ok != n) {
          std::fprintf(stderr, "ingest_bench: only %zu of %zu intervals ok\n", report.intervals_ok, n);
          return 1;
        }
        if (report.read_in_workers != (modes[m].first == ReadIn::kWorkerProcesses)) {
          std::fprintf(stderr, "ingest_bench: asked for %s, but ingest read otherwise (see its warning)\n", modes[m].second);
          return 1;
        }
        std::printf("run %zu, %s, jobs %zu: %.3f s, %.1f intervals/s, %zu segments; CPU: ingest %.2f s, workers "
                    "%.2f s = %.2f cores busy (load average before: %.1f)\n",
                    r + 1, modes[m].second, jobs, s, static_cast<double>(n) / s, report.segments, cpu, child,
                    (cpu + child) / s, load);
        best[m][jobs] = std::min(best[m][jobs], s);
      }
    }
  }
  std::printf("best of %zu runs:\n", repeats);
  for (std::size_t m = 0; m < (only_workers ? 1 : 2); ++m)
    for (std::size_t jobs = 1; jobs <= jobs_max; ++jobs)
      std::printf("  %s, jobs %zu: %.1f intervals/s (%.1f MB/s), speed-up over jobs 1: %.2fx\n", modes[m].second, jobs,
                  static_cast<double>(n) / best[m][jobs], static_cast<double>(bytes) / 1e6 / best[m][jobs],
                  best[m][1] / best[m][jobs]);

  if (only_workers) {
    fs::remove_all(dir);
    return 0;
  }
  // Where one interval's time goes (serial, the first 200 files).
  const std::size_t sample = std::min<std::size_t>(n, 200);
  double t_read = 0, t_hash = 0, t_h5 = 0, t_validate = 0, t_h5_path = 0, t_probe = 0, t_validate_facts = 0;
  std::size_t k = 0;
  std::vector<char> buf;  // reused, as the read/validate node reuses its per-thread buffer
  for (const auto& e : fs::recursive_directory_iterator(root / "processed")) {
    if (!e.is_regular_file() || k++ >= sample) continue;
    const std::string path = e.path().string();
    auto t = Clock::now();
    buf.resize(static_cast<std::size_t>(e.file_size()));
    {
      std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
      buf.resize(f ? std::fread(buf.data(), 1, buf.size(), f.get()) : 0);
    }
    t_read += seconds_since(t);
    t = Clock::now();
    (void)zsm::hash_bytes(buf.data(), buf.size());
    t_hash += seconds_since(t);
    t = Clock::now();
    const auto iv = zsm::read_pats_interval_image(path, buf.data(), buf.size());
    t_h5 += seconds_since(t);
    t = Clock::now();
    (void)zsm::validate_pats_interval(iv);
    t_validate += seconds_since(t);
    t = Clock::now();
    (void)zsm::read_pats_interval(path);
    t_h5_path += seconds_since(t);
    t = Clock::now();
    const auto facts = zsm::probe_pats_image(path, buf.data(), buf.size());
    t_probe += seconds_since(t);
    t = Clock::now();
    (void)zsm::validate_pats_facts(facts);
    t_validate_facts += seconds_since(t);
  }
  // The serial writer's share: the same 200 intervals written as catalog batches of 64.
  double t_write = 0;
  {
    const std::string db = (dir / "writer_only.db").string();
    zsm::Catalog catalog = zsm::Catalog::open(db);
    zsm::CatalogBatch batch;
    for (std::size_t i = 0; i < sample; ++i) {
      zsm::CatalogInterval iv;
      iv.interval_id = std::to_string(i);
      iv.speaker = "oliver";
      iv.split = "train";
      iv.path = "/x/" + iv.interval_id + ".h5";
      iv.frames = frames;
      iv.content_hash = "0123456789abcdef0123456789abcdef";
      batch.intervals.push_back(iv);
    }
    const auto t = Clock::now();
    for (std::size_t i = 0; i < sample; i += 64) {
      zsm::CatalogBatch part;
      part.intervals.assign(batch.intervals.begin() + static_cast<std::ptrdiff_t>(i),
                            batch.intervals.begin() + static_cast<std::ptrdiff_t>(std::min(sample, i + 64)));
      catalog.write_batch(part, zsm::kDefaultSegmentHop);
    }
    t_write = seconds_since(t);
  }
  const double per = 1e3 / static_cast<double>(sample);
  std::printf("per interval (serial, %zu files): read bytes %.3f ms, hash %.3f ms, HDF5 parse of the image %.3f ms "
              "(metadata under HDF5's lock, data copied outside it), validate %.3f ms, catalog write (serial) %.3f ms; "
              "for comparison HDF5 read from the path %.3f ms\n",
              sample, t_read * per, t_hash * per, t_h5 * per, t_validate * per, t_write * per, t_h5_path * per);
  std::printf("what ingest runs instead of the HDF5 parse + validate: probe of the image (shapes, finiteness checked "
              "in place, no data copied) %.3f ms, validate the facts %.3f ms\n",
              t_probe * per, t_validate_facts * per);

  // The read/validate node alone on plain threads (no graph, no writer): how far the work itself
  // scales, HDF5's global lock included.
  const auto listing = zsm::list_pats_corpus(root.string());
  const zsm::IntervalReadNode node(nullptr, zsm::kDefaultSegmentHop);
  for (std::size_t threads = 1; threads <= jobs_max; ++threads) {
    double best_s = 1e30;
    for (std::size_t r = 0; r < repeats; ++r) {
      const auto t = Clock::now();
      std::vector<std::thread> pool;
      for (std::size_t w = 0; w < threads; ++w)
        pool.emplace_back([&, w] {
          for (std::size_t i = w; i < listing.items.size(); i += threads) (void)node(listing.items[i]);
        });
      for (auto& th : pool) th.join();
      best_s = std::min(best_s, seconds_since(t));
    }
    std::printf("read_validate node alone on %zu thread(s): %.1f intervals/s (best of %zu)\n", threads,
                static_cast<double>(listing.items.size()) / best_s, repeats);
  }
  std::printf("machine check again: compute loop speed-up on 2 threads %.2fx, memory copies %.2fx\n", free_core_check(),
              memory_bandwidth_check());
  bool keep = false;
  for (int i = 1; i < argc; ++i) keep |= std::strcmp(argv[i], "--keep") == 0;
  if (!keep) fs::remove_all(dir);
  return 0;
}
