#pragma once
// Files and folders whose names start with a dot are not the user's data: macOS writes an
// AppleDouble "._NAME" beside every file it copies onto exFAT, FAT, SMB or NFS drives (4 KiB of
// metadata, which no reader can parse), and ".DS_Store", ".Trashes", ".Spotlight-V100" or
// ".fseventsd" in folders; editors and sync tools leave ".NAME.swp" and ".~lock" files. Like `ls`,
// the folder listings of the corpora skip them.
#include <string_view>

namespace zsm {

inline bool is_hidden_file_name(std::string_view name) { return !name.empty() && name.front() == '.'; }

}  // namespace zsm
