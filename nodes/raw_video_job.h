#pragma once
// One video of a raw speaker folder and the files found beside it: the message the raw ingest
// graph's source sends to its decode, pose and text nodes.
//
// Layout (<root>/<speaker>/<video>, e.g. raw/oliver/ep12.mp4), beside each video <stem>.<ext>:
//   <stem>_openpose/ or <stem>/     OpenPose --write_json output: *_keypoints.json, one per frame
//   <stem>.words.json | .words.csv  word timings (pocketsphinx alignment JSON, or CSV word,start,end)
//   <stem>.bert.npy                 (P, 768) float32: one BERT vector per word piece, in order
//   <stem>.tokens.npy               (P,) int64 (or int32): the word pieces' BERT token ids
//   <stem>.word_pieces.csv          header with a column word_index, one row per piece: the index
//                                   (0-based) of the piece's word in the word timings, silences
//                                   and fillers excluded; other columns (e.g. piece) are ignored
// Word timings and the three word-piece files are optional; the word-piece files go together.
#include <cstddef>
#include <string>

namespace zsm {

struct RawVideoJob {
  std::size_t index = 0;     // position in the batch: the join key
  std::string speaker;
  std::string video_path;
  std::string video_fn;      // "<speaker>/<file name>", relative to the raw root
  std::string interval_id;   // raw_interval_id(speaker, file name)
  std::string split = "train";
  std::string openpose_dir;  // the folder found, else the expected <stem>_openpose (absent)
  std::string word_timings_path;  // empty when there is none
  std::string bert_path, tokens_path, word_pieces_path;  // each empty when absent
};

}  // namespace zsm
