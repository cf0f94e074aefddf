#include "ingest_worker/program.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "core/error.h"

#ifndef ZSM_INGEST_WORKER_BUILD_PATH
#define ZSM_INGEST_WORKER_BUILD_PATH ""
#endif

namespace zsm {
namespace {

bool executable(const std::string& path) {
  std::error_code ec;
  return !path.empty() && std::filesystem::is_regular_file(path, ec) && ::access(path.c_str(), X_OK) == 0;
}

}  // namespace

std::string locate_ingest_worker() {
  if (const char* env = std::getenv("ZSM_INGEST_WORKER"); env && *env) {
    if (!executable(env)) throw Error(std::string("ZSM_INGEST_WORKER=") + env + " is not an executable file");
    return env;
  }
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string beside = ec ? std::string() : (self.parent_path() / "zsm-ingest-worker").string();
  if (executable(beside)) return beside;
  const std::string built = ZSM_INGEST_WORKER_BUILD_PATH;
  if (executable(built)) return built;
  throw Error("zsm-ingest-worker not found (looked next to this program" + (beside.empty() ? "" : ", at " + beside) +
              (built.empty() ? "" : ", and at " + built) + "); set ZSM_INGEST_WORKER to its path");
}

}  // namespace zsm
