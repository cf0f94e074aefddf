#include "nodes/raw_interval_writer_node.h"

#include <exception>
#include <filesystem>

#include "storage/pats_h5.h"

namespace zsm {

std::string raw_interval_h5_path(const std::string& pats_out, const std::string& speaker,
                                 const std::string& interval_id) {
  return (std::filesystem::path(pats_out) / "processed" / speaker / (interval_id + ".h5")).string();
}

RawVideoOutcome RawIntervalWriterNode::operator()(RawAssembledInterval assembled) const {
  RawVideoOutcome o = std::move(assembled.outcome);
  const std::string path = raw_interval_h5_path(pats_out_, o.speaker, o.interval_id);
  std::error_code ec;
  if (!o.ok || !assembled.interval) {
    o.ok = false;
    std::filesystem::remove(path, ec);
    return o;
  }
  try {
    std::filesystem::create_directories(std::filesystem::path(path).parent_path());
    write_pats_interval(path, *assembled.interval);
    o.h5_path = path;
  } catch (const std::exception& e) {
    o.ok = false;
    o.reason = std::string("write: ") + e.what();
    std::filesystem::remove(path, ec);
  }
  return o;
}

}  // namespace zsm
