#include "core/blas_check.h"

#include <gtest/gtest.h>

namespace zsm {
namespace {

// scripts/setup.sh installs libopenblas0-pthread, which takes over libblas.so.3 through Debian's
// alternatives: on a machine set up by the project the check must see OpenBLAS and stay silent.
TEST(BlasCheck, SetUpMachineResolvesLibblasToOpenBlas) {
  EXPECT_EQ(detect_blas_implementation(), "openblas");
  EXPECT_FALSE(warn_if_reference_blas());
}

}  // namespace
}  // namespace zsm
