#pragma once
// The message of the zsm::InputError a call throws, for tests of refusals: what the user reads.
#include <gtest/gtest.h>

#include <string>

#include "core/error.h"

namespace zsm::testing {

// e.what() of the InputError `f` throws; empty, and a test failure, when it throws none.
template <typename F>
std::string input_error_message(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "not refused";
  return {};
}

}  // namespace zsm::testing
