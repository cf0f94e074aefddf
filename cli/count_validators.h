#pragma once
// CLI11 validators for the counts users give (threads, jobs, epochs, batch sizes, k), with messages
// a user can read: CLI::PositiveNumber prints its range up to 1.8e308, and nothing bounded a
// thread count, so a typo (--threads 100000) started that many threads.
#include <CLI/CLI.hpp>

namespace zsm {

inline constexpr long long kMaxThreads = 1024;

// A whole number of at least 1; of at least 0.
CLI::Validator at_least_one();
CLI::Validator at_least_zero();
// A whole number of at least `low`; `why` says why fewer will not do (appended to the message).
CLI::Validator at_least(long long low, const std::string& why);
// A seed: a whole number from 0 to 2^64 - 1 (CLI11 reads "-1" into an unsigned as 2^64 - 1, and
// clamps a larger one to it, so two seeds a user told apart were one).
CLI::Validator seed_number();
// Threads or worker processes: 1 to kMaxThreads; with zero_means_all, 0 too (all cores).
CLI::Validator thread_count(bool zero_means_all = false);

}  // namespace zsm
