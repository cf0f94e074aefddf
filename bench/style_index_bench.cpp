// Does an approximate index (libfaiss) beat the exact scan that `style query --segments` runs?
// Builds an in-memory matrix shaped like the style bank bench's bank (N unit vectors of the cpu
// config's style width, speakers of 1,000 vectors: a speaker direction plus noise), answers Q
// queries (new segments of random speakers, one at a time, as a user's query is) with the exact
// scan (zsm::cosine_top_k: one cblas_sgemv and a partial selection) and with faiss indexes over the
// same rows (inner product = cosine on unit rows): IndexFlatIP (faiss's own exact scan), IVF-Flat
// over sqrt(N)-ish lists at several nprobe, and HNSW-Flat at several efSearch. Prints, per index,
// its build time, its memory, the median and 90th-percentile latency of one top-10 query, and its
// recall@10 against the exact scan.
//
//   style_index_bench [--vectors N] [--dim D] [--queries Q] [--no-hnsw] [--threads T]
//
// Built only where Debian's libfaiss-dev is installed (bench/CMakeLists.txt); the project itself
// does not use faiss (README: "Style bank scale").
#include <faiss/IndexFlat.h>
#include <faiss/IndexHNSW.h>
#include <faiss/IndexIVFFlat.h>

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "eval/cosine_top_k.h"
#include "model/model_config.h"

using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Setup {
  std::size_t vectors = 1'000'000;
  std::size_t dim = static_cast<std::size_t>(zsm::ModelConfig::cpu().style_dim());
  std::size_t queries = 200;
  bool hnsw = true;
  int threads = 2;
};

Setup parse(int argc, char** argv) {
  Setup s;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--vectors" && i + 1 < argc) s.vectors = std::stoul(argv[++i]);
    else if (a == "--dim" && i + 1 < argc) s.dim = std::stoul(argv[++i]);
    else if (a == "--queries" && i + 1 < argc) s.queries = std::stoul(argv[++i]);
    else if (a == "--threads" && i + 1 < argc) s.threads = std::stoi(argv[++i]);
    else if (a == "--no-hnsw") s.hnsw = false;
    else {
      std::fprintf(stderr, "usage: style_index_bench [--vectors N] [--dim D] [--queries Q] [--no-hnsw] [--threads T]\n");
      std::exit(2);
    }
  }
  return s;
}

constexpr std::size_t kPerSpeaker = 1000, kTopK = 10;

// Rows of speakers (centre + 0.7 noise, as style_bank_bench fills its bank), and queries drawn
// the same way from random speakers: segments the bank has not seen.
struct Data {
  zsm::Array2D<float> rows;
  std::vector<std::vector<float>> queries;
};

Data make_data(const Setup& s) {
  std::mt19937 rng(1);
  std::normal_distribution<float> g(0.f, 1.f);
  const std::size_t speakers = (s.vectors + kPerSpeaker - 1) / kPerSpeaker;
  std::vector<std::vector<float>> centres(speakers, std::vector<float>(s.dim));
  for (auto& c : centres)
    for (auto& x : c) x = g(rng);
  Data d;
  d.rows = zsm::Array2D<float>(s.vectors, s.dim);
  for (std::size_t r = 0; r < s.vectors; ++r) {
    const auto& c = centres[r / kPerSpeaker];
    float* p = d.rows.row(r);
    for (std::size_t j = 0; j < s.dim; ++j) p[j] = c[j] + 0.7f * g(rng);
  }
  zsm::normalize_rows(d.rows);
  std::uniform_int_distribution<std::size_t> pick(0, speakers - 1);
  for (std::size_t i = 0; i < s.queries; ++i) {
    const auto& c = centres[pick(rng)];
    std::vector<float> q(s.dim);
    float norm = 0;
    for (std::size_t j = 0; j < s.dim; ++j) norm += (q[j] = c[j] + 0.7f * g(rng)) * q[j];
    for (auto& x : q) x /= std::sqrt(norm);  // faiss's inner product needs a unit query to be cosine
    d.queries.push_back(std::move(q));
  }
  return d;
}

struct Latency {
  double median_ms = 0, p90_ms = 0;
};

Latency summarise(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  return {ms[ms.size() / 2], ms[std::min(ms.size() - 1, ms.size() * 9 / 10)]};
}

using TopK = std::vector<std::vector<std::size_t>>;

double recall(const TopK& exact, const TopK& found) {
  std::size_t hits = 0, total = 0;
  for (std::size_t q = 0; q < exact.size(); ++q) {
    const std::set<std::size_t> truth(exact[q].begin(), exact[q].end());
    for (const auto r : found[q]) hits += truth.count(r);
    total += exact[q].size();
  }
  return total ? static_cast<double>(hits) / static_cast<double>(total) : 0.0;
}

// One query at a time, as `style query` asks; returns the top-k rows and the latencies.
template <class Search>
std::pair<TopK, Latency> run_queries(const Data& d, Search&& search) {
  TopK out;
  std::vector<double> ms;
  for (const auto& q : d.queries) {
    const auto t = Clock::now();
    out.push_back(search(q));
    ms.push_back(1000.0 * seconds_since(t));
  }
  return {std::move(out), summarise(std::move(ms))};
}

std::vector<std::size_t> faiss_search(const faiss::Index& index, const std::vector<float>& q) {
  std::vector<float> scores(kTopK);
  std::vector<faiss::Index::idx_t> ids(kTopK);
  index.search(1, q.data(), static_cast<faiss::Index::idx_t>(kTopK), scores.data(), ids.data());
  std::vector<std::size_t> out;
  for (const auto id : ids)
    if (id >= 0) out.push_back(static_cast<std::size_t>(id));
  return out;
}

void report(const char* name, const std::string& setting, double build_s, double mib, const Latency& l, double rec) {
  std::printf("%-22s %-16s build %7.1f s  memory %7.0f MiB  top-10 median %7.2f ms  p90 %7.2f ms  recall@10 %.3f\n", name,
              setting.c_str(), build_s, mib, l.median_ms, l.p90_ms, rec);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const Setup s = parse(argc, argv);
  omp_set_num_threads(s.threads);
  std::printf("style index bench: %zu unit vectors of %zu floats, %zu queries one at a time, top-%zu, %d threads\n", s.vectors,
              s.dim, s.queries, kTopK, s.threads);
  auto t = Clock::now();
  const Data d = make_data(s);
  std::printf("data made in %.1f s\n", seconds_since(t));
  const double flat_mib = static_cast<double>(s.vectors * s.dim * sizeof(float)) / (1024.0 * 1024.0);
  const auto n = static_cast<faiss::Index::idx_t>(s.vectors);

  auto [exact, exact_latency] =
      run_queries(d, [&](const std::vector<float>& q) {
        std::vector<std::size_t> rows;
        for (const auto& r : zsm::cosine_top_k(d.rows, q, kTopK)) rows.push_back(r.row);
        return rows;
      });
  report("exact cblas_sgemv", "(what we run)", 0.0, flat_mib, exact_latency, 1.0);

  {
    faiss::IndexFlatIP flat(static_cast<faiss::Index::idx_t>(s.dim));
    t = Clock::now();
    flat.add(n, d.rows.values.data());
    const double build = seconds_since(t);
    auto [found, lat] = run_queries(d, [&](const std::vector<float>& q) { return faiss_search(flat, q); });
    report("faiss IndexFlatIP", "exact", build, flat_mib, lat, recall(exact, found));
  }

  {
    // nlist ~ 4 sqrt(N), trained on at most 64 points per list (faiss's own guidance is 30-256).
    const std::size_t nlist = std::max<std::size_t>(16, static_cast<std::size_t>(4.0 * std::sqrt(static_cast<double>(s.vectors))));
    const std::size_t train_n = std::min(s.vectors, 64 * nlist);
    faiss::IndexFlatIP quantizer(static_cast<faiss::Index::idx_t>(s.dim));
    faiss::IndexIVFFlat ivf(&quantizer, s.dim, nlist, faiss::METRIC_INNER_PRODUCT);
    t = Clock::now();
    // A strided sample: the rows are grouped by speaker, so the first rows would be a few speakers.
    std::vector<float> sample(train_n * s.dim);
    for (std::size_t i = 0; i < train_n; ++i) {
      const float* p = d.rows.row(i * s.vectors / train_n);
      std::copy(p, p + s.dim, sample.begin() + static_cast<std::ptrdiff_t>(i * s.dim));
    }
    ivf.train(static_cast<faiss::Index::idx_t>(train_n), sample.data());
    ivf.add(n, d.rows.values.data());
    const double build = seconds_since(t);
    const double mib = flat_mib + static_cast<double>(s.vectors * sizeof(faiss::Index::idx_t) + nlist * s.dim * sizeof(float)) /
                                      (1024.0 * 1024.0);
    for (const std::size_t nprobe : {1, 4, 16, 64}) {
      ivf.nprobe = nprobe;
      auto [found, lat] = run_queries(d, [&](const std::vector<float>& q) { return faiss_search(ivf, q); });
      report("faiss IVF-Flat", "nlist " + std::to_string(nlist) + " np " + std::to_string(nprobe), build, mib, lat,
             recall(exact, found));
    }
  }

  if (s.hnsw) {
    faiss::IndexHNSWFlat hnsw(static_cast<int>(s.dim), 32, faiss::METRIC_INNER_PRODUCT);
    hnsw.hnsw.efConstruction = 40;
    t = Clock::now();
    hnsw.add(n, d.rows.values.data());
    const double build = seconds_since(t);
    const double mib = flat_mib + static_cast<double>(s.vectors) * 2 * 32 * sizeof(int) / (1024.0 * 1024.0);  // ~2M links a row
    for (const int ef : {16, 64, 256}) {
      hnsw.hnsw.efSearch = ef;
      auto [found, lat] = run_queries(d, [&](const std::vector<float>& q) { return faiss_search(hnsw, q); });
      report("faiss HNSW-Flat", "M 32 ef " + std::to_string(ef), build, mib, lat, recall(exact, found));
    }
  }
  return 0;
}
