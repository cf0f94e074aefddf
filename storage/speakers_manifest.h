#pragma once
// A speakers manifest (`manifests/speakers.csv` of a corpus, or `--speakers-manifest FILE`): which
// speakers are seen (trained on) and which unseen (zero-shot targets). `train` trains on the seen
// ones; `evaluate` files each pair under its target's condition.
#include <map>
#include <string>

namespace zsm {

// speaker -> "seen" | "unseen", from a CSV whose header names the columns speaker and condition
// (others are ignored). Throws InputError naming the file, and the line, when it cannot be read,
// lacks a column, or a row's condition is neither.
std::map<std::string, std::string> read_speakers_manifest(const std::string& path);

}  // namespace zsm
