#include "core/outcome_status.h"

#include <filesystem>
#include <ios>

#include "core/error.h"

namespace zsm {

OutcomeStatus OutcomeStatus::from_exception(std::string node, const std::exception& e) {
  Kind kind = Kind::kInternal;
  if (dynamic_cast<const Error*>(&e) != nullptr)
    kind = Kind::kInvalid;
  else if (dynamic_cast<const std::filesystem::filesystem_error*>(&e) != nullptr ||
           dynamic_cast<const std::ios_base::failure*>(&e) != nullptr)
    kind = Kind::kIo;
  return failure(kind, std::move(node), e.what());
}

std::string failure_reason(const std::vector<OutcomeStatus>& failures) {
  std::string out;
  for (const auto& f : failures) out += (out.empty() ? "" : "; ") + f.reason();
  return out;
}

}  // namespace zsm
