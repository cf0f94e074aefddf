#pragma once
// Start-up check: Debian's libtorch runs on whichever libblas.so.3 the alternatives system points
// to. The reference BLAS is ~12x slower than OpenBLAS; warn when it is the one loaded.
#include <string>

namespace zsm {

// Name of the BLAS implementation a library (a soname as the loader finds it, or a path) is:
// "openblas", "blis", "mkl", "atlas", "reference", or "none" when it cannot be loaded.
std::string blas_implementation_of(const std::string& library);
// The one libblas.so.3 resolves to, which is the one libtorch uses.
std::string detect_blas_implementation();
// The kernel family OpenBLAS runs, as openblas_get_corename() says it ("Haswell", "Cooperlake",
// ...): chosen by CPU when the library loads, or by the environment's OPENBLAS_CORETYPE. "" when
// `library` is not OpenBLAS or cannot be loaded.
std::string openblas_core_name(const std::string& library = "libblas.so.3");
// Logs a warning (with the fix) when `implementation` is the reference BLAS. Returns true when it
// warned. Without an argument, for the detected one.
bool warn_if_reference_blas(const std::string& implementation);
bool warn_if_reference_blas();

}  // namespace zsm
