#include "study/study_design.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>

#include "core/error.h"
#include "storage/header_csv.h"
#include "storage/intervals_csv.h"

namespace zsm {
namespace {

// Uniform in [0, n), n > 0, by rejection (no modulo bias, no library-defined distribution).
std::uint64_t uniform_below(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t v = 0;
  do v = rng();
  while (v >= limit);
  return v % n;
}

template <typename T>
void shuffle_in_place(std::vector<T>& v, std::mt19937_64& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[uniform_below(rng, i)]);
}

const char* kKeyColumns[] = {"stimulus",   "session",        "position",       "kind",       "model_side",
                             "source_interval", "source_speaker", "target_speaker", "reference_interval",
                             "condition", "a_video",   "b_video",        "reference_video", "triplet_video"};

std::vector<char> draw_sides(std::size_t n, std::mt19937_64& rng) {
  const char odd = uniform_below(rng, 2) == 0 ? 'A' : 'B';
  const char even = odd == 'A' ? 'B' : 'A';
  std::vector<char> sides(n, even);
  for (std::size_t i = 0; i < n - n / 2; ++i) sides[i] = odd;  // ceil(n/2) of `odd`, floor(n/2) of the other
  shuffle_in_place(sides, rng);
  return sides;
}

}  // namespace

std::vector<char> balanced_model_sides(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  return draw_sides(n, rng);
}

std::string study_pair_id(std::size_t i, std::size_t n) {
  const std::size_t width = std::max<std::size_t>(2, std::to_string(n).size());
  const std::string number = std::to_string(i + 1);
  std::string id = "p";
  id.append(width - std::min(width, number.size()), '0');
  id += number;
  return id;
}

std::string study_video_path(const std::string& pair_id, const std::string& part) { return "videos/" + pair_id + "_" + part + ".mp4"; }

StudyDesign design_study(std::vector<StudyPair> pairs, std::size_t per_session, std::uint64_t seed) {
  if (pairs.empty()) throw std::invalid_argument("design_study: no pairs");
  StudyDesign d;
  d.seed = seed;
  d.per_session = per_session;
  std::mt19937_64 rng(seed);
  const std::size_t n = pairs.size();
  const std::vector<char> sides = draw_sides(n, rng);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  shuffle_in_place(order, rng);
  const std::size_t chunk = per_session == 0 ? n : per_session;
  d.sessions = (n + chunk - 1) / chunk;

  auto pair_stimulus = [&](std::size_t p) {
    StudyStimulus s;
    s.pair = p;
    s.id = study_pair_id(p, n);
    s.model_side = sides[p];
    s.pair_info = pairs[p];
    s.a_video = study_video_path(s.id, "A");
    s.b_video = study_video_path(s.id, "B");
    s.reference_video = study_video_path(s.id, "reference");
    s.triplet_video = study_video_path(s.id, "triplet");
    return s;
  };
  for (std::size_t session = 0; session < d.sessions; ++session) {
    const std::size_t first = session * chunk, last = std::min(n, first + chunk);
    std::vector<StudyStimulus> block;
    for (std::size_t k = first; k < last; ++k) block.push_back(pair_stimulus(order[k]));
    // Attention checks: at the beginning, and in the middle when there is one; each reuses the
    // source video (the side that is not the model) of a stimulus of the session, on both sides.
    const std::size_t checks = block.size() >= 2 ? 2 : 1;
    const std::size_t middle = block.size() / 2;
    for (std::size_t c = checks; c-- > 0;) {
      const StudyStimulus& of = block[uniform_below(rng, block.size())];
      StudyStimulus check = of;
      check.attention = true;
      check.model_side = '-';
      check.id = "check" + std::to_string(session + 1) + "-" + std::to_string(c + 1);
      const std::string source_video = of.model_side == 'A' ? of.b_video : of.a_video;
      check.a_video = check.b_video = source_video;
      const std::size_t at = c == 0 ? 0 : middle;
      block.insert(block.begin() + static_cast<std::ptrdiff_t>(at), check);
    }
    for (std::size_t k = 0; k < block.size(); ++k) {
      block[k].session = session + 1;
      block[k].position = k + 1;
      d.stimuli.push_back(std::move(block[k]));
    }
  }
  d.pairs = std::move(pairs);
  return d;
}

void write_study_key(const std::string& path, const StudyDesign& design) {
  // Written to PATH.tmp and renamed: a key is whole or absent, never cut off by a kill.
  const std::string tmp = path + ".tmp";
  std::ofstream out(tmp, std::ios::binary);
  if (!out) throw Error(path + ": cannot write the study key");
  std::string header;
  for (const char* c : kKeyColumns) {
    if (!header.empty()) header += ',';
    header += c;
  }
  out << header << "\n";
  for (const auto& s : design.stimuli) {
    const std::vector<std::string> f = {s.id,
                                        std::to_string(s.session),
                                        std::to_string(s.position),
                                        s.attention ? "attention" : "transfer",
                                        std::string(1, s.model_side),
                                        s.pair_info.source_id,
                                        s.pair_info.source_speaker,
                                        s.pair_info.target_speaker,
                                        s.pair_info.reference_id,
                                        s.pair_info.condition,
                                        s.a_video,
                                        s.b_video,
                                        s.reference_video,
                                        s.triplet_video};
    std::string line;
    for (const auto& v : f) {
      if (!line.empty()) line += ',';
      line += csv_quote(v);
    }
    out << line << "\n";
  }
  out.close();
  if (!out) throw Error(path + ": cannot write the study key");
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error(path + ": cannot write the study key (" + ec.message() + ")");
}

std::vector<StudyStimulus> read_study_key(const std::string& path) {
  const HeaderCsv csv =
      read_header_csv(path, "cannot read the study key", "empty study key (expected the header of `zsm-pipeline study`'s key.csv)");
  for (const char* c : {"stimulus", "kind", "model_side"})
    if (csv.column({c}) < 0) throw InputError(path, std::string("no column ") + c + " (is this the key.csv `zsm-pipeline study` wrote?)");
  std::vector<StudyStimulus> rows;
  std::set<std::string> seen;
  for (const auto& rec : csv.records) {
    auto get = [&](const char* name) { return rec.field(csv.column({name})); };
    const std::string where = "line " + std::to_string(rec.line) + ": ";
    StudyStimulus s;
    s.id = get("stimulus");
    if (s.id.empty()) throw InputError(path, where + "no stimulus id");
    if (!seen.insert(s.id).second) throw InputError(path, where + "stimulus " + s.id + " appears twice");
    const std::string kind = get("kind"), side = get("model_side");
    if (kind != "transfer" && kind != "attention") throw InputError(path, where + "kind \"" + kind + "\" is neither transfer nor attention");
    s.attention = kind == "attention";
    if (s.attention ? side != "-" : side != "A" && side != "B")
      throw InputError(path, where + "model_side \"" + side + "\" (expected A or B, or - for an attention check)");
    s.model_side = side[0];
    try {
      if (!get("session").empty()) s.session = std::stoul(get("session"));
      if (!get("position").empty()) s.position = std::stoul(get("position"));
    } catch (const std::exception&) {
      throw InputError(path, where + "session and position must be numbers");
    }
    s.pair_info = {get("source_interval"), get("source_speaker"), get("target_speaker"), get("reference_interval"), get("condition")};
    s.a_video = get("a_video");
    s.b_video = get("b_video");
    s.reference_video = get("reference_video");
    s.triplet_video = get("triplet_video");
    rows.push_back(std::move(s));
  }
  return rows;
}

}  // namespace zsm
