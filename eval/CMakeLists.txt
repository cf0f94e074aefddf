# cblas (cosine scans of the style bank, PCA): libblas.so.3, the same BLAS libtorch runs on
# (OpenBLAS through Debian's alternatives); cblas.h from libblas-dev.
set(BLA_VENDOR Generic)
find_package(BLAS REQUIRED)
zsm_add_library(zsm_eval eval zsm_core zsm_storage zsm_pose ${BLAS_LIBRARIES} Eigen3::Eigen nlohmann_json::nlohmann_json)
