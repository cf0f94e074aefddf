#pragma once
// A command's output must not be one of the files it reads: `synthesize --out out/bank.db` would
// turn the bank into an HDF5 file, `render --out poses.h5` the poses into an mp4. Each command
// names what it reads; the check compares files, not spellings (./a, a hard link, a symbolic link).
#include <string>
#include <utility>
#include <vector>

namespace zsm {

// Whether the two paths name one existing file (std::filesystem::equivalent); false when either
// does not exist or is empty.
bool same_file(const std::string& a, const std::string& b);

// Throws InputError(out, "is also the <what> this command reads (<path>); choose another --out")
// when `out` is the same file as one of `inputs` ({what, path}; empty paths are skipped).
void refuse_output_over_inputs(const std::string& out, const std::vector<std::pair<std::string, std::string>>& inputs);

}  // namespace zsm
