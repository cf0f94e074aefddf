#pragma once
// Length-prefixed messages over a byte stream (a socket or pipe to a worker process): a 4-byte
// little-endian length, then that many bytes. Short reads and writes and EINTR are handled here.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace zsm {

// Larger frames are refused on both ends: a length beyond it means the stream is not ours.
inline constexpr std::size_t kMaxFrameBytes = 64u << 20;

// Writes one frame. False when the other end is gone (EPIPE, ECONNRESET: no SIGPIPE is raised on
// sockets; on pipes the caller must ignore SIGPIPE) or on any other write error (errno is set). On
// a non-blocking descriptor it waits for room up to 5 s, then fails with ETIMEDOUT.
bool write_frame(int fd, std::string_view payload);
// Appends one frame to `out`, for several frames in one write_bytes.
void append_frame(std::string& out, std::string_view payload);
// Writes all of `bytes` (frames made with append_frame); false as write_frame.
bool write_bytes(int fd, std::string_view bytes);

// kIncomplete: only from a non-blocking descriptor, when no whole frame has arrived yet (what has
// is kept for the next call).
enum class FrameRead { kFrame, kEndOfStream, kBroken, kIncomplete };

// Reads frames from one descriptor through a buffer: one read() usually brings a whole frame, or
// several. Because of that buffer, a poll() that says "nothing to read" may be wrong while
// has_frame() is true: serve the buffered frames first.
class FrameReader {
 public:
  explicit FrameReader(int fd = -1) : fd_(fd) {}

  // The next frame into `payload`: on a blocking descriptor it waits until the frame is complete,
  // on a non-blocking one it returns kIncomplete instead of waiting. kEndOfStream when the stream
  // ended between frames (closed, or reset by a peer that died with our frames unread); kBroken
  // when it ended inside a frame, a read failed, or a length is too large (`problem` says which).
  FrameRead next(std::string& payload, std::string* problem = nullptr);
  // Whether a whole frame is already buffered (next() then returns it without reading).
  bool has_frame() const;

 private:
  int fd_;
  std::vector<char> buffer_;            // its size is the capacity: never zero-filled per read
  std::size_t begin_ = 0, end_ = 0;      // unread bytes are buffer_[begin_, end_)
};

}  // namespace zsm
