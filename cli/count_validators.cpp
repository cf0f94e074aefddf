#include "cli/count_validators.h"

#include <cerrno>
#include <cstdlib>
#include <limits>
#include <string>

namespace zsm {

namespace {

CLI::Validator whole_number_in(long long low, long long high, const std::string& wanted) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        errno = 0;
        char* end = nullptr;
        const long long v = std::strtoll(text.c_str(), &end, 10);
        if (text.empty() || end == nullptr || *end != '\0' || errno == ERANGE || v < low || v > high)
          return "needs " + wanted + ", got \"" + text + "\"";
        return std::string();
      },
      "", wanted);
}

}  // namespace

CLI::Validator at_least_one() { return whole_number_in(1, std::numeric_limits<long long>::max(), "a whole number of at least 1"); }

CLI::Validator at_least_zero() { return whole_number_in(0, std::numeric_limits<long long>::max(), "a whole number of at least 0"); }

CLI::Validator at_least(long long low, const std::string& why) {
  return whole_number_in(low, std::numeric_limits<long long>::max(), "a whole number of at least " + std::to_string(low) + " (" + why + ")");
}

CLI::Validator seed_number() {
  const std::string wanted = "a whole number from 0 to 18446744073709551615";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        errno = 0;
        if (digits) (void)std::strtoull(text.c_str(), nullptr, 10);  // digits only: ERANGE is the one way left to fail
        if (!digits || errno == ERANGE) return "needs " + wanted + ", got \"" + text + "\"";
        return std::string();
      },
      "", wanted);
}

CLI::Validator thread_count(bool zero_means_all) {
  const std::string range = std::to_string(kMaxThreads);
  return zero_means_all ? whole_number_in(0, kMaxThreads, "0 (all cores) or a count of 1 to " + range)
                        : whole_number_in(1, kMaxThreads, "a count of 1 to " + range);
}

}  // namespace zsm
