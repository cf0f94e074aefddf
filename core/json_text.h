#pragma once
// JSON text for output (--json lines, report.json, manifests, checkpoints' metadata). Text that
// came from users' files need not be UTF-8 (a Latin-1 CSV, a file name): such bytes become U+FFFD
// instead of nlohmann::json::dump throwing and the whole output being lost.
#include <string>

#include <nlohmann/json.hpp>

namespace zsm {

// Json: nlohmann::json or nlohmann::ordered_json (keys in insertion order).
template <typename Json>
std::string json_text(const Json& j, int indent = -1) {
  return j.dump(indent, ' ', /*ensure_ascii=*/false, Json::error_handler_t::replace);
}

}  // namespace zsm
