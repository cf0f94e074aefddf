#pragma once
// Start-up check: Debian's libtorch runs on whichever libblas.so.3 the alternatives system points
// to. The reference BLAS is ~12x slower than OpenBLAS; warn when it is the one loaded.
#include <string>

namespace zsm {

// Name of the BLAS implementation libblas.so.3 resolves to ("openblas", "reference", ...).
std::string detect_blas_implementation();
// Logs a warning (with the fix) when the reference BLAS is in use. Returns true when it warned.
bool warn_if_reference_blas();

}  // namespace zsm
