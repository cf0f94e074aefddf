#pragma once
// A catalog's whole content as text, in a canonical order: speakers, every interval column, every
// segment with its id, the failures, and the meta keys that describe the content (corpus_root,
// hop). Two catalogs hold the same content when their texts are equal; what differs shows in a
// test's diff. Not compared: meta about the run itself (shard, ingest_state, the catalog's own
// folder).
#include <string>

namespace zsm::testing {

std::string catalog_content(const std::string& db_path);

}  // namespace zsm::testing
