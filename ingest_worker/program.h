#pragma once
// How ingest finds the zsm-ingest-worker program (ingest_worker/main.cpp). It is built beside this
// library (ingest_worker/CMakeLists.txt), whose build path is compiled in, so a build tree (a fresh
// clone built with CMake) finds it with nothing installed; an installed copy is found next to the
// running program, as zsm-pipeline and zsm-ingest-worker are installed side by side.
#include <string>

namespace zsm {

// $ZSM_INGEST_WORKER when set (it must then be executable), else zsm-ingest-worker next to the
// running program (an installed copy), else the one this build tree made. Throws Error saying
// where it looked when none is executable.
std::string locate_ingest_worker();

}  // namespace zsm
