#include "core/blas_check.h"

#include <gtest/gtest.h>

#include <string>

namespace zsm {
namespace {

// Debian's two BLAS builds, at the paths their packages install them (libblas3, the reference
// BLAS, comes with libblas-dev; libopenblas0-pthread with scripts/setup.sh). Each is loaded by
// path, whatever libblas.so.3 resolves to on this machine.
constexpr const char* kReferenceBlas = "/usr/lib/x86_64-linux-gnu/blas/libblas.so.3";
constexpr const char* kOpenBlas = "/usr/lib/x86_64-linux-gnu/openblas-pthread/libblas.so.3";

TEST(BlasCheck, TellsOpenBlasFromTheReferenceBlas) {
  EXPECT_EQ(blas_implementation_of(kReferenceBlas), "reference");
  EXPECT_EQ(blas_implementation_of(kOpenBlas), "openblas");
  EXPECT_EQ(blas_implementation_of("/nonexistent/libblas.so.3"), "none");
}

TEST(BlasCheck, NamesTheKernelsOnlyOfOpenBlas) {
  EXPECT_FALSE(openblas_core_name(kOpenBlas).empty());
  EXPECT_EQ(openblas_core_name(kReferenceBlas), "");
  EXPECT_EQ(openblas_core_name("/nonexistent/libblas.so.3"), "");
}

TEST(BlasCheck, WarnsWithTheFixOnlyForTheReferenceBlas) {
  ::testing::internal::CaptureStderr();
  EXPECT_TRUE(warn_if_reference_blas("reference"));
  const std::string warned = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(warned.find("reference BLAS"), std::string::npos) << warned;
  EXPECT_NE(warned.find("libopenblas0-pthread"), std::string::npos) << warned;
  for (const char* quiet : {"openblas", "blis", "mkl", "none"}) {
    ::testing::internal::CaptureStderr();
    EXPECT_FALSE(warn_if_reference_blas(quiet)) << quiet;
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << quiet;
  }
}

}  // namespace
}  // namespace zsm
