// An ingest worker for the ingest-graph tests: speaks the real protocol and reads with the real
// IntervalReadNode, but crashes (SIGSEGV) on a file whose path contains "crash-me" and hangs on one
// whose path contains "hang-me", as the HDF5 library might on a damaged file.
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <string>
#include <unordered_map>

#include "core/message_frames.h"
#include "nodes/interval_read_messages.h"
#include "nodes/interval_read_node.h"

int main() {
  const rlimit no_core{0, 0};
  setrlimit(RLIMIT_CORE, &no_core);
  if (!zsm::write_frame(STDOUT_FILENO, zsm::kIntervalReadHello)) return 1;
  zsm::FrameReader requests(STDIN_FILENO);
  std::string frame;
  while (requests.next(frame) == zsm::FrameRead::kFrame) {
    const auto request = zsm::decode_request(frame);
    if (request.item.path.find("crash-me") != std::string::npos) raise(SIGSEGV);
    if (request.item.path.find("hang-me") != std::string::npos) pause();
    std::unordered_map<std::string, zsm::CatalogFileStamp> stamp;
    if (request.stamp) stamp.emplace(request.item.interval_id, *request.stamp);
    const zsm::IntervalReadNode node(&stamp, request.hop);
    if (!zsm::write_frame(STDOUT_FILENO, zsm::encode_outcome(node(request.item)))) return 1;
  }
  return 0;
}
