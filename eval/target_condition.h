#pragma once
// Whether an evaluation pair's target speaker was seen in training or not (paper section 3.2).
#include <optional>
#include <string>

namespace zsm {

enum class TargetCondition { seen, unseen };

inline const char* condition_name(TargetCondition c) { return c == TargetCondition::seen ? "seen" : "unseen"; }
// "seen" / "unseen" (exact, lower case); nullopt otherwise.
inline std::optional<TargetCondition> parse_condition(const std::string& s) {
  if (s == "seen") return TargetCondition::seen;
  if (s == "unseen") return TargetCondition::unseen;
  return std::nullopt;
}

}  // namespace zsm
