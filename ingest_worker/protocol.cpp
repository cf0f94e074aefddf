#include "ingest_worker/protocol.h"

#include <nlohmann/json.hpp>

#include "core/error.h"

namespace zsm {

// Field lists for nlohmann's (de)serialisers: a missing field throws out_of_range on decode.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PatsWorkItem, interval_id, speaker, split, path, start_time, end_time)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(CatalogFileStamp, speaker, split, path, start_time, end_time, size_bytes, mtime_ns,
                                   content_hash, hop, notes)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(CatalogInterval, interval_id, speaker, split, path, frames, covered_frames, frames_without_pose, text_frames,
                                   start_time, end_time,
                                   has_pose, has_log_mel_400, has_log_mel_512, has_bert, has_tokens, content_hash,
                                   size_bytes, mtime_ns, notes)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(CatalogFailure, interval_id, speaker, path, reason, stage)

namespace {

template <typename F>
auto decoding(const char* what, F&& f) {
  try {
    return f();
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("ingest worker protocol: a ") + what + " message does not decode (" + e.what() + ")");
  }
}

}  // namespace

std::string encode_request(const IntervalReadRequest& request) {
  nlohmann::json j{{"item", request.item}, {"hop", request.hop}, {"stamp", nullptr}};
  if (request.stamp) j["stamp"] = *request.stamp;
  const auto bytes = nlohmann::json::to_msgpack(j);
  return {bytes.begin(), bytes.end()};
}

IntervalReadRequest decode_request(const std::string& bytes) {
  return decoding("request", [&] {
    const auto j = nlohmann::json::from_msgpack(bytes);
    IntervalReadRequest r;
    r.item = j.at("item").get<PatsWorkItem>();
    r.hop = j.at("hop").get<std::size_t>();
    if (!j.at("stamp").is_null()) r.stamp = j.at("stamp").get<CatalogFileStamp>();
    return r;
  });
}

std::string encode_outcome(const IntervalOutcome& outcome) {
  const nlohmann::json j{{"kind", static_cast<int>(outcome.kind)},
                         {"interval", outcome.interval},
                         {"failure", outcome.failure},
                         {"notes", outcome.notes}};
  const auto bytes = nlohmann::json::to_msgpack(j);
  return {bytes.begin(), bytes.end()};
}

IntervalOutcome decode_outcome(const std::string& bytes) {
  return decoding("reply", [&] {
    const auto j = nlohmann::json::from_msgpack(bytes);
    IntervalOutcome o;
    const int kind = j.at("kind").get<int>();
    if (kind < static_cast<int>(IntervalOutcome::Kind::kCatalogued) || kind > static_cast<int>(IntervalOutcome::Kind::kFailed))
      throw Error("ingest worker protocol: a reply names outcome kind " + std::to_string(kind) + ", which is unknown");
    o.kind = static_cast<IntervalOutcome::Kind>(kind);
    o.interval = j.at("interval").get<CatalogInterval>();
    o.failure = j.at("failure").get<CatalogFailure>();
    o.notes = j.at("notes").get<std::vector<std::string>>();
    return o;
  });
}

}  // namespace zsm
