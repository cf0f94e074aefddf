#include "cli/file_name_validators.h"

#include <algorithm>
#include <filesystem>
#include <vector>

#include "core/text_case.h"

namespace zsm {

CLI::Validator extension_in(std::initializer_list<const char*> extensions, const std::string& problem) {
  const std::vector<std::string> allowed(extensions.begin(), extensions.end());
  return CLI::Validator(
      [allowed, problem](const std::string& name) {
        const std::string ext = to_lower_ascii(std::filesystem::path(name).extension().string());
        return std::find(allowed.begin(), allowed.end(), ext) != allowed.end() ? std::string() : problem;
      },
      "", "");
}

}  // namespace zsm
