#include "storage/openpose_json.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/hidden_file.h"

namespace zsm {
namespace {

using nlohmann::json;

// The largest keypoint value read: pixels of any video (OpenPose's other --keypoint_scale
// settings are smaller), far below float's range.
constexpr double kMaxKeypointValue = 1e7;

// Reads a flat keypoint array of `count` (x, y, c) triples. Absent or empty -> zeros.
std::vector<float> read_keypoints(const json& person, const char* key, int count, const std::string& path,
                                  std::size_t person_index) {
  std::vector<float> out(static_cast<std::size_t>(count) * 3, 0.0f);
  const auto it = person.find(key);
  if (it == person.end() || it->is_null()) return out;
  if (!it->is_array())
    throw InputError(path, std::string("people[") + std::to_string(person_index) + "]." + key + " is not an array");
  if (it->empty()) return out;
  if (it->size() != out.size()) {
    std::string problem = std::string("people[") + std::to_string(person_index) + "]." + key + " has " +
                          std::to_string(it->size()) + " numbers, expected " + std::to_string(out.size());
    if (std::string(key) == "pose_keypoints_2d" && it->size() == 54)
      problem += " (this is the COCO-18 body model: rerun OpenPose with --model_pose BODY_25)";
    else if (std::string(key) == "pose_keypoints_2d" && it->size() % 3 == 0)
      problem += " (only the BODY_25 body model is supported)";
    throw InputError(path, problem);
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    const json& v = (*it)[i];
    if (!v.is_number())
      throw InputError(path, std::string("people[") + std::to_string(person_index) + "]." + key + "[" +
                                 std::to_string(i) + "] is not a number");
    const double d = v.get<double>();
    // A pixel coordinate or a confidence: 1e200 would become infinity in float, and poison the pose.
    if (!(std::abs(d) <= kMaxKeypointValue))
      throw InputError(path, std::string("people[") + std::to_string(person_index) + "]." + key + "[" + std::to_string(i) + "] is " +
                                 v.dump() + ", not a pixel coordinate or confidence (|v| <= 1e7)");
    out[i] = static_cast<float>(d);
  }
  return out;
}

// Frame number in "<name>_000000000012_keypoints.json": the digit run before the suffix.
long long frame_number(const std::string& filename) {
  const std::string suffix = "_keypoints.json";
  std::size_t end = filename.size() - suffix.size();
  std::size_t begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(filename[begin - 1]))) --begin;
  if (begin == end) return -1;
  return std::stoll(filename.substr(begin, std::min<std::size_t>(end - begin, 18)));
}

}  // namespace

OpenPoseFrame parse_openpose_frame(const std::string& json_text, const std::string& path) {
  json doc;
  try {
    doc = json::parse(json_text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number past double's range (1e999)
    throw InputError(path, std::string("is not valid JSON (") + e.what() + "): rerun OpenPose with --write_json");
  }
  if (!doc.is_object() || !doc.contains("people") || !doc["people"].is_array())
    throw InputError(path, "has no \"people\" array: not an OpenPose keypoints file");
  OpenPoseFrame frame;
  const json& people = doc["people"];
  frame.people.reserve(people.size());
  for (std::size_t i = 0; i < people.size(); ++i) {
    const json& p = people[i];
    if (!p.is_object()) throw InputError(path, "people[" + std::to_string(i) + "] is not an object");
    OpenPosePerson person;
    person.body = read_keypoints(p, "pose_keypoints_2d", kBody25Keypoints, path, i);
    person.hand_left = read_keypoints(p, "hand_left_keypoints_2d", kOpenPoseHandKeypoints, path, i);
    person.hand_right = read_keypoints(p, "hand_right_keypoints_2d", kOpenPoseHandKeypoints, path, i);
    frame.people.push_back(std::move(person));
  }
  return frame;
}

OpenPoseFrame read_openpose_frame(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_openpose_frame(text.str(), path);
}

namespace {

// The *_keypoints.json files of `folder` with their frame numbers (-1 without one), in order.
std::vector<std::pair<long long, std::string>> numbered_openpose_frames(const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw InputError(folder, "OpenPose JSON folder does not exist (run OpenPose with --write_json on the video)");
  std::vector<std::pair<long long, std::string>> found;
  const std::string suffix = "_keypoints.json";
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    if (is_hidden_file_name(name)) continue;  // macOS' ._X_keypoints.json beside each frame's file
    if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    found.emplace_back(frame_number(name), entry.path().string());
  }
  if (ec) throw InputError(folder, "cannot be listed: " + ec.message());
  if (found.empty()) throw InputError(folder, "holds no *_keypoints.json file");
  std::sort(found.begin(), found.end());
  return found;
}

}  // namespace

std::vector<std::string> list_openpose_frames(const std::string& folder) {
  std::vector<std::string> paths;
  for (auto& [n, p] : numbered_openpose_frames(folder)) paths.push_back(std::move(p));
  return paths;
}

std::vector<std::string> list_openpose_frames_by_number(const std::string& folder) {
  const auto found = numbered_openpose_frames(folder);
  if (found.front().first < 0) return list_openpose_frames(folder);  // names without numbers: in name order
  const long long span = found.back().first - found.front().first + 1;
  if (span > 2 * static_cast<long long>(found.size()) + 100)
    throw InputError(folder, "numbers its " + std::to_string(found.size()) + " *_keypoints.json files from " +
                                 std::to_string(found.front().first) + " to " + std::to_string(found.back().first) +
                                 ": most frames have no file; rerun OpenPose with --write_json on the video");
  std::vector<std::string> paths;
  paths.reserve(static_cast<std::size_t>(span));
  for (std::size_t i = 0; i < found.size(); ++i) {
    if (i > 0 && found[i].first == found[i - 1].first)
      throw InputError(found[i].second, "has the frame number of " + found[i - 1].second + " (" + std::to_string(found[i].first) +
                                            "): one file per frame");
    if (i > 0)
      for (long long n = found[i - 1].first + 1; n < found[i].first; ++n) paths.emplace_back();
    paths.push_back(found[i].second);
  }
  return paths;
}

}  // namespace zsm
