#pragma once
// A CLI11 validator for an output file's name: its extension (in any case) must be one the file's
// format goes by, so that players and viewers are not told the wrong format (an .avi name on an
// MP4, a .jpg on a PNG).
#include <CLI/CLI.hpp>

#include <initializer_list>
#include <string>

namespace zsm {

// Accepts a name ending in one of `extensions` (".mp4"), whatever its case; else fails with
// `problem` ("render writes MP4 (H.264 + AAC): name it .mp4").
CLI::Validator extension_in(std::initializer_list<const char*> extensions, const std::string& problem);

}  // namespace zsm
