#include "core/content_hash.h"

#include <xxhash.h>

#include <cstdio>
#include <memory>
#include <vector>

#include "core/error.h"

namespace zsm {
namespace {
std::string to_hex(XXH128_hash_t h) {
  char buf[33];
  std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(h.high64),
                static_cast<unsigned long long>(h.low64));
  return buf;
}
}  // namespace

std::string hash_bytes(const void* data, std::size_t size) { return to_hex(XXH3_128bits(data, size)); }

std::string hash_file(const std::string& path) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw InputError(path, "cannot be opened for reading");
  std::unique_ptr<XXH3_state_t, XXH_errorcode (*)(XXH3_state_t*)> state(XXH3_createState(), &XXH3_freeState);
  XXH3_128bits_reset(state.get());
  std::vector<char> buf(1 << 20);
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), f.get())) > 0) XXH3_128bits_update(state.get(), buf.data(), n);
  if (std::ferror(f.get())) throw InputError(path, "read error while hashing");
  return to_hex(XXH3_128bits_digest(state.get()));
}

}  // namespace zsm
