#pragma once
// The messages between ingest and its read/validate worker processes (nodes/interval_read_service,
// workers/ingest_worker_main.cpp): a request names one interval file, with the catalog's stamp of
// it when there is one (so the worker can tell "unchanged" as the in-process node does), and the
// reply is the IntervalOutcome. Encoded as MessagePack (nlohmann-json); every field is written, so
// a decode either gives the whole message or throws Error.
#include <cstddef>
#include <optional>
#include <string>

#include "nodes/interval_outcome.h"
#include "storage/catalog.h"
#include "storage/pats_corpus_listing.h"

namespace zsm {

// The first frame a worker sends: a worker of another protocol version is refused at start.
inline constexpr const char* kIntervalReadHello = "zsm-ingest-worker protocol 1";

struct IntervalReadRequest {
  PatsWorkItem item;
  std::optional<CatalogFileStamp> stamp;  // the catalog's, when this interval is already in it
  std::size_t hop = 0;
};

std::string encode_request(const IntervalReadRequest& request);
IntervalReadRequest decode_request(const std::string& bytes);

std::string encode_outcome(const IntervalOutcome& outcome);
IntervalOutcome decode_outcome(const std::string& bytes);

}  // namespace zsm
