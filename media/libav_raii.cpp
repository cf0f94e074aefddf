#include "media/libav_raii.h"

#include "core/error.h"

#include <array>
#include <new>

namespace zsm::media {

FramePtr make_frame() {
  FramePtr f(av_frame_alloc());
  if (!f) throw std::bad_alloc();
  return f;
}

PacketPtr make_packet() {
  PacketPtr p(av_packet_alloc());
  if (!p) throw std::bad_alloc();
  return p;
}

std::string av_error_text(int errnum) {
  std::array<char, AV_ERROR_MAX_STRING_SIZE> buf{};
  if (av_strerror(errnum, buf.data(), buf.size()) < 0) return "libav error " + std::to_string(errnum);
  return std::string(buf.data());
}

void check_av(int ret, const std::string& path, const std::string& what) {
  if (ret < 0) throw Error(path + ": " + what + ": " + av_error_text(ret));
}

}  // namespace zsm::media
