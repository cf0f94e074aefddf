#pragma once
// NumPy .npy files (format 1.0/2.0/3.0), little-endian, C order.
#include <cstdint>
#include <string>
#include <vector>

#include "core/array2d.h"

namespace zsm {

// Writes a float32 array of shape (rows, cols) atomically (temporary file, then rename).
// Throws zsm::Error naming the file when it cannot be written.
void write_npy_float32(const std::string& path, const Array2D<float>& a);

// Reads a 2-D float32 or float64 array as float (a 1-D array of n becomes (n, 1); 0-D (1, 1)).
// Throws zsm::InputError naming the file for other dtypes, Fortran order, bad headers or
// truncated data.
Array2D<float> read_npy_float32(const std::string& path);

// Reads a 1-D int32 or int64 array (a 2-D one is flattened in C order) as int64.
std::vector<std::int64_t> read_npy_int64(const std::string& path);

}  // namespace zsm
