#pragma once
// Where the zsm-ingest-worker program is (workers/ingest_worker_main.cpp).
#include <string>

namespace zsm {

// $ZSM_INGEST_WORKER when set (it must then be executable), else zsm-ingest-worker next to the
// running program (an installed copy), else the one this build tree made. Throws Error saying
// where it looked when none is executable.
std::string locate_ingest_worker();

}  // namespace zsm
