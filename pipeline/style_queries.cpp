#include "pipeline/style_queries.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "eval/cosine_top_k.h"
#include "pipeline/style_bank_rows.h"

namespace zsm {

namespace {

std::string speaker_names(const std::vector<StyleBankSpeaker>& speakers) {
  std::string out;
  for (std::size_t i = 0; i < speakers.size() && i < 12; ++i) out += (i ? ", " : "") + speakers[i].speaker;
  if (speakers.size() > 12) out += ", ... (" + std::to_string(speakers.size()) + " in all)";
  return out;
}

bool all_digits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

StyleBankVector find_segment(const StyleBank& bank, const StyleQuery& q) {
  const SegmentReference ref = parse_segment_reference(q.segment);
  if (!ref.problem.empty()) throw InputError(bank.path(), "--segment: " + ref.problem);
  constexpr std::size_t kMaxDigits = 18;  // fits int64 and size_t; no real bank's ids or frames come near
  if (!ref.vector_id.empty()) {
    auto v = ref.vector_id.size() > kMaxDigits ? std::nullopt : bank.vector(std::stoll(ref.vector_id));
    if (!v) throw InputError(bank.path(), "has no vector id " + ref.vector_id + " (see `style export` for the ids)");
    return *v;
  }
  if (ref.first_frame.size() > kMaxDigits)
    throw InputError(bank.path(), "--segment " + q.segment + ": the first frame is too large for any interval");
  const auto first = static_cast<std::size_t>(std::stoull(ref.first_frame));
  auto v = bank.segment_vector(ref.interval_id, first, q.segment_speaker);
  if (!v)
    throw InputError(bank.path(), "has no segment " + ref.interval_id + " starting at frame " + std::to_string(first) +
                                      (q.segment_speaker.empty() ? std::string() : " of speaker " + q.segment_speaker) +
                                      " (`style export` lists the segments)");
  return *v;
}

}  // namespace

SegmentReference parse_segment_reference(const std::string& text) {
  SegmentReference ref;
  const std::string id = text.size() > 1 && text[0] == '#' ? text.substr(1) : text;
  if (all_digits(id)) {
    ref.vector_id = id;
    return ref;
  }
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || !all_digits(text.substr(colon + 1))) {
    ref.problem = "expected INTERVAL_ID:FIRST_FRAME or a vector id (42 or #42), got \"" + text + "\"";
    return ref;
  }
  ref.interval_id = text.substr(0, colon);
  ref.first_frame = text.substr(colon + 1);
  return ref;
}

void require_speakers(const StyleBank& bank) {
  if (bank.speakers().empty())
    throw InputError(bank.path(), "the style bank holds no speakers; fill it with `zsm-pipeline style build` or `style add`");
}

std::vector<StyleMatch> nearest_speakers(const StyleBank& bank, const std::vector<float>& v, std::size_t k,
                                         const std::string& exclude, const std::string& condition) {
  std::vector<StyleBankSpeaker> speakers = bank.speakers();
  speakers.erase(std::remove_if(speakers.begin(), speakers.end(),
                                [&](const auto& s) { return s.speaker == exclude || (!condition.empty() && s.condition != condition); }),
                 speakers.end());
  if (speakers.empty()) return {};
  Array2D<float> means(speakers.size(), v.size());
  for (std::size_t i = 0; i < speakers.size(); ++i) {
    if (speakers[i].mean.size() != v.size())
      throw InputError(bank.path(), "a vector of " + std::to_string(v.size()) + " values against the bank's " +
                                        std::to_string(speakers[i].mean.size()));
    std::copy(speakers[i].mean.begin(), speakers[i].mean.end(), means.row(i));
  }
  normalize_rows(means);
  std::vector<StyleMatch> out;
  for (const auto& hit : cosine_top_k(means, v, k)) {
    StyleMatch m;
    m.speaker = speakers[hit.row].speaker;
    m.condition = speakers[hit.row].condition;
    m.score = hit.score;
    out.push_back(std::move(m));
  }
  return out;
}

StyleQueryResult query_style_bank(const StyleBank& bank, const StyleQuery& q) {
  require_speakers(bank);
  StyleQueryResult r;
  r.bank = bank.path();
  r.checkpoint_hash = bank.checkpoint_hash();
  r.over = q.over_segments ? "segments" : "speakers";
  std::vector<float> v;
  std::string exclude_speaker;
  std::int64_t exclude_vector = -1;
  if (!q.speaker.empty()) {
    const auto s = bank.speaker(q.speaker);
    if (!s) throw InputError(bank.path(), "has no speaker " + q.speaker + " (it holds " + speaker_names(bank.speakers()) + ")");
    r.query_kind = "speaker";
    r.query_label = q.speaker;
    v = s->mean;
    exclude_speaker = q.speaker;
  } else if (!q.segment.empty()) {
    const StyleBankVector seg = find_segment(bank, q);
    r.query_kind = "segment";
    r.query_label = seg.interval_id + ":" + std::to_string(seg.first_frame) + " of " + seg.speaker + " (vector " +
                    std::to_string(seg.vector_id) + ")";
    v = seg.values;
    exclude_vector = seg.vector_id;
  } else {
    r.query_kind = "vector";
    r.query_label = q.vector_source.empty() ? "a vector" : q.vector_source;
    v = q.vector;
    if (v.size() != bank.style_dim())
      throw InputError(r.query_label, "has " + std::to_string(v.size()) + " values; the bank " + bank.path() + " holds vectors of " +
                                          std::to_string(bank.style_dim()));
    if (const auto bad = std::find_if(v.begin(), v.end(), [](float x) { return !std::isfinite(x); }); bad != v.end())
      throw InputError(r.query_label, "value " + std::to_string(bad - v.begin()) + " is not a number (NaN or infinity)");
    if (std::all_of(v.begin(), v.end(), [](float x) { return x == 0.f; }))
      throw InputError(r.query_label, "is all zeros: it has no direction to compare by cosine");
  }
  if (!q.over_segments) {
    r.matches = nearest_speakers(bank, v, q.k, exclude_speaker, q.condition);
    return r;
  }
  const StyleBankRows rows = StyleBankRows::load(bank);
  std::map<std::string, std::string> condition;
  for (const auto& s : bank.speakers()) condition[s.speaker] = s.condition;
  // One more than asked, so that leaving the query's own vector out still gives k; with a condition,
  // every row ranked (the scan is exact either way), to fill k from that condition's speakers.
  const std::size_t ranked = q.condition.empty() ? q.k + (exclude_vector >= 0 ? 1 : 0) : rows.rows();
  for (const auto& hit : cosine_top_k(rows.unit_rows(), rows.rows(), rows.cols(), v, ranked)) {
    if (r.matches.size() == q.k) break;
    const std::int64_t id = rows.vector_id(hit.row);
    if (id == exclude_vector) continue;
    const auto full = bank.vector(id);
    if (!full) continue;  // removed since the scan (a writer at work)
    if (!q.condition.empty() && condition[full->speaker] != q.condition) continue;
    StyleMatch match;
    match.speaker = full->speaker;
    match.condition = condition[full->speaker];
    match.score = hit.score;
    match.vector_id = id;
    match.interval_id = full->interval_id;
    match.split = full->split;
    match.first_frame = full->first_frame;
    r.matches.push_back(std::move(match));
  }
  return r;
}

nlohmann::json style_match_json(const StyleMatch& m, bool segment) {
  nlohmann::json j = {{"speaker", m.speaker}, {"condition", m.condition}, {"score", m.score}};
  if (segment) {
    j["vector_id"] = m.vector_id;
    j["interval_id"] = m.interval_id;
    j["first_frame"] = m.first_frame;
    j["split"] = m.split;
  }
  return j;
}

nlohmann::json style_query_json(const StyleQueryResult& r) {
  nlohmann::json matches = nlohmann::json::array();
  for (const auto& m : r.matches) matches.push_back(style_match_json(m, r.over == "segments"));
  return {{"bank", r.bank},
          {"checkpoint_hash", r.checkpoint_hash},
          {"query", {{"kind", r.query_kind}, {"label", r.query_label}}},
          {"over", r.over},
          {"matches", matches}};
}

}  // namespace zsm
