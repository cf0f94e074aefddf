#pragma once
// The ingest worker's protocol: the messages between `zsm-pipeline ingest` and its zsm-ingest-worker
// processes (ingest_worker/main.cpp, which runs ingest_worker/service). Each message is one frame
// (core/message_frames) on the worker's socket. The worker's first frame is kIntervalReadHello;
// then each request names one interval file, with the catalog's stamp of it when there is one (so
// the worker can tell "unchanged" as the in-process node does), and each reply is the
// IntervalOutcome, in the order of the requests. Encoded as MessagePack (nlohmann-json); every
// field is written, so a decode either gives the whole message or throws Error.
#include <cstddef>
#include <optional>
#include <string>

#include "nodes/interval_outcome.h"
#include "storage/catalog.h"
#include "storage/pats_corpus_listing.h"

namespace zsm {

// The first frame a worker sends: a worker of another protocol version is refused at start.
// 2: failures carry the step that failed (CatalogFailure::stage). 3: intervals carry their frames
// without a pose (CatalogInterval::frames_without_pose).
inline constexpr const char* kIntervalReadHello = "zsm-ingest-worker protocol 3";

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
