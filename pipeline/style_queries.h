#pragma once
// Queries of a style bank (`zsm-pipeline style query|show`): the speakers or segments most similar,
// by cosine, to a speaker's mean style, to one segment's vector or to a given vector. Exact: one
// scan of the bank's unit rows (pipeline/style_bank_rows.h, a memory-mapped file) by eval/cosine_top_k.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "storage/style_bank.h"

namespace zsm {

// Exactly one of speaker, segment, vector names the query.
struct StyleQuery {
  std::string speaker;          // that speaker's mean style
  std::string segment;          // "INTERVAL_ID:FIRST_FRAME", or a bank vector id (digits only)
  std::string segment_speaker;  // chooses when several speakers hold that segment
  std::vector<float> vector;    // any vector of the bank's width
  std::string vector_source;    // where `vector` came from (shown)
  std::size_t k = 10;
  bool over_segments = false;   // rank segments (vectors) instead of speakers (their means)
  std::string condition;        // "seen" or "unseen": only matches of such speakers; empty: all
};

struct StyleMatch {
  std::string speaker, condition;
  float score = 0;               // cosine similarity
  std::int64_t vector_id = -1;   // segments only
  std::string interval_id, split;
  std::size_t first_frame = 0;
};

struct StyleQueryResult {
  std::string bank, checkpoint_hash;
  std::string query_kind;   // speaker | segment | vector
  std::string query_label;  // the speaker, "interval:frame (vector id)", or the file
  std::string over;         // speakers | segments
  std::vector<StyleMatch> matches;  // best first; the query's own speaker (or vector) left out
};

// What --segment names, read for its form only: a bank vector id ("42", or "#42" as style specs
// name it), or a segment "INTERVAL_ID:FIRST_FRAME". For any other text `problem` says what is
// wrong, quoting it (and the rest is empty).
struct SegmentReference {
  std::string vector_id;    // digits: a vector id
  std::string interval_id;  // else: the segment's interval and its first frame (digits)
  std::string first_frame;
  std::string problem;
};
SegmentReference parse_segment_reference(const std::string& text);

// InputError naming the bank when it holds no speaker (what to run to fill it).
void require_speakers(const StyleBank& bank);

// InputError naming the bank for an unknown speaker or segment, or a vector of another width.
StyleQueryResult query_style_bank(const StyleBank& bank, const StyleQuery& query);

// The k speakers whose mean is most similar to `v`, best first, `exclude` left out, and with a
// `condition` only that condition's speakers.
std::vector<StyleMatch> nearest_speakers(const StyleBank& bank, const std::vector<float>& v, std::size_t k,
                                         const std::string& exclude = {}, const std::string& condition = {});

nlohmann::json style_match_json(const StyleMatch& m, bool segment);
nlohmann::json style_query_json(const StyleQueryResult& r);

}  // namespace zsm
