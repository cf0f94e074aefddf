#include "core/blas_check.h"

#include <dlfcn.h>
#include <link.h>

#include <string>

#include "core/log.h"

namespace zsm {
namespace {

// `library` as loaded already, else loaded now; null when it cannot be. dlclose it after use.
void* open_library(const std::string& library) {
  void* handle = dlopen(library.c_str(), RTLD_LAZY | RTLD_NOLOAD);
  return handle != nullptr ? handle : dlopen(library.c_str(), RTLD_LAZY);
}

}  // namespace

std::string blas_implementation_of(const std::string& library) {
  void* handle = open_library(library);
  if (handle == nullptr) return "none";
  std::string resolved;
  link_map* map = nullptr;
  if (dlinfo(handle, RTLD_DI_LINKMAP, &map) == 0 && map != nullptr && map->l_name != nullptr) resolved = map->l_name;
  // OpenBLAS exports openblas_get_config; the reference BLAS does not.
  const bool is_openblas = dlsym(handle, "openblas_get_config") != nullptr;
  const bool is_blis = dlsym(handle, "bli_info_get_version_str") != nullptr;
  const bool is_mkl = dlsym(handle, "mkl_get_version") != nullptr;
  dlclose(handle);
  if (is_openblas) return "openblas";
  if (is_blis) return "blis";
  if (is_mkl) return "mkl";
  if (resolved.find("atlas") != std::string::npos) return "atlas";
  return "reference";
}

std::string detect_blas_implementation() { return blas_implementation_of("libblas.so.3"); }

std::string openblas_core_name(const std::string& library) {
  void* handle = open_library(library);
  if (handle == nullptr) return "";
  // Through the handle dlsym also searches what the library links: Debian's libblas.so.3 of
  // OpenBLAS forwards to libopenblas.so.0, which exports the function.
  using CoreName = char* (*)();
  const auto core_name = reinterpret_cast<CoreName>(dlsym(handle, "openblas_get_corename"));
  const char* name = core_name != nullptr ? core_name() : nullptr;
  std::string result = name != nullptr ? name : "";
  dlclose(handle);
  return result;
}

bool warn_if_reference_blas() { return warn_if_reference_blas(detect_blas_implementation()); }

bool warn_if_reference_blas(const std::string& implementation) {
  if (implementation != "reference") return false;
  log_warn("libtorch is using the reference BLAS (libblas.so.3 is not OpenBLAS): training and "
           "inference will be about 12x slower. Install libopenblas0-pthread (scripts/setup.sh does).");
  return true;
}

}  // namespace zsm
