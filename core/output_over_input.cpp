#include "core/output_over_input.h"

#include <filesystem>
#include <system_error>

#include "core/error.h"

namespace zsm {

bool same_file(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return false;
  std::error_code ec;
  const bool same = std::filesystem::equivalent(a, b, ec);
  return !ec && same;
}

void refuse_output_over_inputs(const std::string& out, const std::vector<std::pair<std::string, std::string>>& inputs) {
  for (const auto& [what, path] : inputs)
    if (same_file(out, path)) throw InputError(out, "is also the " + what + " this command reads (" + path + "); choose another --out");
}

}  // namespace zsm
