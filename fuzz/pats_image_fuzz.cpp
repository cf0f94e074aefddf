// PATS interval HDF5 files from memory (storage/pats_h5.h): probe_pats_image, and when the image
// opens, read_pats_interval_image (the two must agree on what reads).
#include <H5Epublic.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "storage/pats_h5.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // HDF5's own error stack printing: noise here
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // A private copy: HDF5 reads the image in place, and the probe must not write to it.
  const std::vector<std::uint8_t> image(data, data + size);
  try {
    (void)zsm::probe_pats_image("fuzz.h5", image.data(), image.size());
  } catch (const zsm::Error&) {
    return 0;
  }
  try {
    (void)zsm::read_pats_interval_image("fuzz.h5", image.data(), image.size());
  } catch (const zsm::Error&) {
  }
  return 0;
}
