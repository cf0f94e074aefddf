#pragma once
// Raw speaker folders for the raw ingest tests (<root>/<speaker>/<video> with OpenPose JSON,
// word timings and word-piece files beside it, as nodes/raw_video_job.h describes).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace zsm::testing {

// Copies fixtures/video/signer-720p-9f.mp4 to <root>/<speaker>/<stem>.mp4 and its 9 OpenPose
// JSONs to <root>/<speaker>/<stem>_openpose/<stem>_0000000000NN_keypoints.json. Returns the video.
std::filesystem::path add_signer_video(const std::filesystem::path& root, const std::string& speaker,
                                       const std::string& stem);

// Writes `frames` OpenPose JSON files <folder>/<stem>_%012d_keypoints.json with one person
// (BODY_25 + hands, all detected, moving slowly right), plus a small second person in a corner when
// `bystander`.
void write_synthetic_openpose(const std::filesystem::path& folder, const std::string& stem, std::size_t frames,
                              bool bystander = false);

// NumPy .npy writers (little-endian, C order, format 1.0).
void write_npy_int64(const std::string& path, const std::vector<std::int64_t>& values);
void write_npy_f32(const std::string& path, std::size_t rows, std::size_t cols, const std::vector<float>& values);

void write_text_file(const std::filesystem::path& path, const std::string& text);

}  // namespace zsm::testing
