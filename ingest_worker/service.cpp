#include "ingest_worker/service.h"

#include <string>
#include <unordered_map>

#include "core/error.h"
#include "core/log.h"
#include "core/message_frames.h"
#include "nodes/interval_read_node.h"

namespace zsm {

int serve_interval_reads(int in_fd, int out_fd, const std::function<void(const IntervalReadRequest&)>& before_each) {
  if (!write_frame(out_fd, kIntervalReadHello)) return 1;  // nobody is listening
  std::string frame, problem;
  std::unordered_map<std::string, CatalogFileStamp> stamp;  // at most the one of the current request
  FrameReader requests(in_fd);
  for (;;) {
    const FrameRead got = requests.next(frame, &problem);
    if (got == FrameRead::kEndOfStream) return 0;
    if (got == FrameRead::kBroken) {
      log_error("ingest worker: the request stream broke: " + problem);
      return 1;
    }
    IntervalReadRequest request;
    try {
      request = decode_request(frame);
    } catch (const Error& e) {
      log_error(std::string("ingest worker: ") + e.what());
      return 1;
    }
    if (before_each) before_each(request);
    stamp.clear();
    if (request.stamp) stamp.emplace(request.item.interval_id, *request.stamp);
    const IntervalReadNode node(&stamp, request.hop);
    if (!write_frame(out_fd, encode_outcome(node(request.item)))) return 1;  // ingest has gone
  }
}

}  // namespace zsm
