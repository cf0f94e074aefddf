#include "core/message_frames.h"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <algorithm>
#include <cstring>

namespace zsm {
namespace {

// MSG_NOSIGNAL keeps a dead reader from killing us with SIGPIPE; it only exists for sockets.
ssize_t write_some(int fd, const char* data, std::size_t size) {
  const ssize_t n = ::send(fd, data, size, MSG_NOSIGNAL);
  if (n < 0 && errno == ENOTSOCK) return ::write(fd, data, size);
  return n;
}

bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = write_some(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {  // non-blocking and full: wait for room
      pollfd p{fd, POLLOUT, 0};
      const int r = ::poll(&p, 1, 5000);
      if (r == 0) errno = ETIMEDOUT;
      if (r <= 0) return false;
      continue;
    }
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

void append_frame(std::string& out, std::string_view payload) {
  const auto size = static_cast<std::uint32_t>(payload.size());
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((size >> (8 * i)) & 0xff));
  out.append(payload);
}

bool write_bytes(int fd, std::string_view bytes) { return write_all(fd, bytes.data(), bytes.size()); }

bool write_frame(int fd, std::string_view payload) {
  if (payload.size() > kMaxFrameBytes) {
    errno = EMSGSIZE;
    return false;
  }
  // Header and payload in one buffer, so a frame is one system call (they are dear on a VM).
  thread_local std::string frame;
  frame.clear();
  append_frame(frame, payload);
  return write_all(fd, frame.data(), frame.size());
}

namespace {

std::size_t frame_length(const char* header) {
  const auto* h = reinterpret_cast<const unsigned char*>(header);
  return static_cast<std::size_t>(h[0]) | static_cast<std::size_t>(h[1]) << 8 | static_cast<std::size_t>(h[2]) << 16 |
         static_cast<std::size_t>(h[3]) << 24;
}

}  // namespace

bool FrameReader::has_frame() const {
  const std::size_t have = end_ - begin_;
  return have >= 4 && have - 4 >= frame_length(buffer_.data() + begin_);
}

FrameRead FrameReader::next(std::string& payload, std::string* problem) {
  const auto broken = [&](const std::string& why) {
    if (problem) *problem = why;
    return FrameRead::kBroken;
  };
  constexpr std::size_t kReadChunk = 64 * 1024;
  for (;;) {
    const std::size_t have = end_ - begin_;
    std::size_t need = 4;
    if (have >= 4) {
      const std::size_t size = frame_length(buffer_.data() + begin_);
      if (size > kMaxFrameBytes)
        return broken("frame of " + std::to_string(size) + " bytes announced: not our protocol");
      if (have - 4 >= size) {
        payload.assign(buffer_.data() + begin_ + 4, size);
        begin_ += 4 + size;
        if (begin_ == end_) begin_ = end_ = 0;
        return FrameRead::kFrame;
      }
      need = 4 + size;
    }
    if (begin_ > 0) {  // move the partial frame to the front
      std::memmove(buffer_.data(), buffer_.data() + begin_, have);
      begin_ = 0;
      end_ = have;
    }
    if (buffer_.size() < std::max(need, kReadChunk)) buffer_.resize(std::max(need, kReadChunk));
    ssize_t n;
    do n = ::read(fd_, buffer_.data() + end_, buffer_.size() - end_);
    while (n < 0 && errno == EINTR);
    // A peer that went away with our data unread resets the connection: between frames, that
    // is an end of the stream like any other.
    if (n < 0 && errno == ECONNRESET && end_ == 0) return FrameRead::kEndOfStream;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return FrameRead::kIncomplete;
    if (n < 0) return broken(std::string("read failed (") + std::strerror(errno) + ")");
    if (n == 0) {
      if (end_ == 0) return FrameRead::kEndOfStream;
      return broken(end_ < 4 ? "stream ended inside a frame header" : "stream ended inside a frame");
    }
    end_ += static_cast<std::size_t>(n);
  }
}

}  // namespace zsm
