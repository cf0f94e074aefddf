#include "tests/support/damaged_video.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

#include "tests/support/temp_dir.h"

namespace zsm::testing {

std::optional<DamagedVideo> write_damaged_video(const std::string& path, Damage where) {
  std::string out;
  if (run_command("ffmpeg -version", &out, true) != 0 || run_command("ffprobe -version", &out, true) != 0) return std::nullopt;
  const std::string clean = path + ".clean.mp4";
  out.clear();
  if (run_command("ffmpeg -hide_banner -loglevel error -y -f lavfi -i testsrc=d=4:s=320x240:r=25 -c:v libx264 -g 10 -pix_fmt yuv420p '" +
                      clean + "'",
                  &out, true) != 0) {
    ADD_FAILURE() << "ffmpeg made no video: " << out;
    return std::nullopt;
  }
  std::vector<char> bytes;
  {
    std::ifstream in(clean, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::remove(clean.c_str());
  std::size_t from = bytes.size() / 3, count = 6000;
  if (where == Damage::kStart) {
    const std::string tag = "mdat";  // the box of the packets' bytes: 8 bytes of header, then the first packet
    const auto at = std::search(bytes.begin(), bytes.end(), tag.begin(), tag.end());
    if (at == bytes.end()) {
      ADD_FAILURE() << clean << " has no mdat box";
      return std::nullopt;
    }
    from = static_cast<std::size_t>(at - bytes.begin()) + 4 + 50, count = 3000;
  }
  std::uint32_t x = 7;  // xorshift32
  for (std::size_t i = from; i < from + count && i < bytes.size(); ++i) {
    x ^= x << 13, x ^= x >> 17, x ^= x << 5;
    bytes[i] = static_cast<char>(x & 0xFF);
  }
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.clear();
  if (run_command("ffprobe -v quiet -count_frames -count_packets -select_streams v:0 -show_entries stream=nb_read_frames,nb_read_packets "
                  "-of csv=p=0 '" + path + "'",
                  &out) != 0 ||
      out.find(',') == std::string::npos) {
    ADD_FAILURE() << "ffprobe cannot count " << path << ": " << out;
    return std::nullopt;
  }
  const auto comma = out.find(',');
  return DamagedVideo{std::stoul(out.substr(comma + 1)), std::stoul(out.substr(0, comma))};
}

}  // namespace zsm::testing
