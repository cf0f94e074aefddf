#include "pipeline/raw_ingest_graph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "core/content_hash.h"
#include "core/error.h"
#include "media/audio_decoder.h"
#include "storage/intervals_csv.h"
#include "storage/pats_h5.h"
#include "tests/support/raw_speaker_folder.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;
using namespace zsm::testing;

// The first 20 words of the librivox-0870 word timings (with the silences among them): 10 of them
// start after grid/bbaf2n.mpg's 3 s, which the raw ingest notes (and would refuse for most).
constexpr std::size_t kGridWords = 20;
nlohmann::json grid_word_timings() {
  std::ifstream in(fixtures_dir() + "/audio/librivox-0870.json");
  nlohmann::json doc = nlohmann::json::parse(in), kept = nlohmann::json::array();
  std::size_t words = 0;
  for (const auto& w : doc["w"]) {
    if (words == kGridWords) break;
    kept.push_back(w);
    if (w["t"].get<std::string>() != "<sil>") ++words;
  }
  doc["w"] = kept;
  return doc;
}

// grid/bbaf2n.mpg (75 frames at 25 fps, 2.95 s of 44.1 kHz audio) with a synthetic OpenPose folder,
// grid_word_timings(), and two word pieces per word made up here.
void add_grid_video_with_text(const fs::path& root) {
  const fs::path dir = root / "grid";
  fs::create_directories(dir);
  fs::copy_file(fixtures_dir() + "/video/grid-bbaf2n.mpg", dir / "bbaf2n.mpg");
  write_synthetic_openpose(dir / "bbaf2n_openpose", "bbaf2n", 75, /*bystander=*/true);
  std::ofstream(dir / "bbaf2n.words.json") << grid_word_timings().dump();
  const std::size_t pieces = 2 * kGridWords;
  std::vector<float> v(pieces * 768);
  for (std::size_t p = 0; p < pieces; ++p)
    for (std::size_t d = 0; d < 768; ++d) v[p * 768 + d] = static_cast<float>(p) + static_cast<float>(d) / 1000.0f;
  write_npy_f32((dir / "bbaf2n.bert.npy").string(), pieces, 768, v);
  std::vector<std::int64_t> ids;
  std::string csv = "word_index,piece\n";
  for (std::size_t p = 0; p < pieces; ++p) {
    ids.push_back(static_cast<std::int64_t>(5000 + p));
    csv += std::to_string(p / 2) + ",x\n";
  }
  write_npy_int64((dir / "bbaf2n.tokens.npy").string(), ids);
  write_text_file(dir / "bbaf2n.word_pieces.csv", csv);
}

struct Batch {
  TempDir tmp;
  fs::path root = tmp / "raw";
  fs::path out = tmp / "raw_pats";
  Batch() {
    add_signer_video(root, "signer", "clip");
    add_signer_video(root, "signer", "nojson");
    fs::remove_all(root / "signer" / "nojson_openpose");
    add_signer_video(root, "zz", "corrupt");
    write_text_file(root / "zz" / "corrupt_openpose" / "corrupt_000000000005_keypoints.json", "{ not json");
    add_grid_video_with_text(root);
    write_text_file(root / "splits.csv", "video,dataset\ngrid/bbaf2n.mpg,test\n");
  }
  RawIngestReport run(std::size_t jobs = 2) {
    RawIngestOptions o;
    o.raw_root = root.string();
    o.pats_out = out.string();
    o.jobs = jobs;
    o.progress = false;
    return run_raw_ingest(o);
  }
};

const RawVideoOutcome& find(const RawIngestReport& r, const std::string& video_fn) {
  for (const auto& v : r.videos)
    if (v.video_fn == video_fn) return v;
  throw std::runtime_error("no outcome for " + video_fn);
}

TEST(RawIngestGraph, WritesGoodVideosRecordsBadOnesAndCataloguesTheWritten) {
  Batch b;
  const RawIngestReport r = b.run();
  ASSERT_EQ(r.videos.size(), 4u);
  EXPECT_EQ(r.videos_ok, 2u);
  EXPECT_EQ(r.videos_failed, 2u);

  const auto& nojson = find(r, "signer/nojson.mp4");
  EXPECT_FALSE(nojson.ok());
  EXPECT_NE(nojson.reason().find((b.root / "signer" / "nojson_openpose").string()), std::string::npos) << nojson.reason();
  EXPECT_NE(nojson.reason().find("does not exist"), std::string::npos) << nojson.reason();
  const auto& corrupt = find(r, "zz/corrupt.mp4");
  EXPECT_FALSE(corrupt.ok());
  EXPECT_NE(corrupt.reason().find("corrupt_000000000005_keypoints.json"), std::string::npos) << corrupt.reason();
  EXPECT_FALSE(fs::exists(b.out / "processed" / "zz" / (corrupt.interval_id + ".h5")));

  const auto& clip = find(r, "signer/clip.mp4");
  ASSERT_TRUE(clip.ok()) << clip.reason();
  EXPECT_EQ(clip.frames, 6u);
  EXPECT_EQ(clip.split, "train");
  ASSERT_TRUE(fs::exists(clip.h5_path));
  EXPECT_EQ(clip.h5_path, (b.out / "processed" / "signer" / (clip.interval_id + ".h5")).string());
  const PatsInterval ci = read_pats_interval(clip.h5_path);
  EXPECT_TRUE(ci.pose_data && ci.pose_normalize && ci.pose_confidence);
  EXPECT_FALSE(ci.log_mel_400.has_value());
  EXPECT_EQ(ci.attributes.at("audio/log_mel_400:absent"), "the video has no audio stream");

  const IntervalsCsv csv = read_intervals_csv(r.intervals_csv);
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_TRUE(csv.bad_rows.empty());
  EXPECT_EQ(csv.rows[0].speaker, "grid");
  EXPECT_EQ(csv.rows[0].split, "test");
  EXPECT_EQ(csv.rows[0].video_fn, "grid/bbaf2n.mpg");
  EXPECT_EQ(csv.rows[1].interval_id, clip.interval_id);
  EXPECT_NEAR(csv.rows[1].end_time - csv.rows[1].start_time, 6.0 / 15.0, 1e-6);
}

TEST(RawIngestGraph, AudioAndTextPathOnTheGridVideo) {
  Batch b;
  const RawIngestReport r = b.run();
  const auto& grid = find(r, "grid/bbaf2n.mpg");
  ASSERT_TRUE(grid.ok()) << grid.reason();
  EXPECT_EQ(grid.frames, 45u);  // 75 frames at 25 fps span 2.96 s: t / 15 for t = 0..44
  EXPECT_EQ(grid.frames_without_speaker, 0u);  // the bystander in the corner is never taken
  const PatsInterval g = read_pats_interval(grid.h5_path);
  ASSERT_TRUE(g.log_mel_400 && g.log_mel_512 && g.text_bert && g.text_tokens);
  const double seconds = 45.0 / 15.0;
  // 100 log_mel_400 frames per second; 44100 / 512 log_mel_512 frames per second. The audio is
  // 2.95 s long (ffprobe), the pose 3 s: within the 0.1 s PATS ingest allows.
  EXPECT_NEAR(static_cast<double>(g.log_mel_400->rows) / 100.0, seconds, 0.1);
  EXPECT_NEAR(static_cast<double>(g.log_mel_512->rows) / (44100.0 / 512.0), seconds, 0.1);
  EXPECT_EQ(g.attributes.at("audio:native_sample_rate"), "44100");
  // The interval's speech, where PATS keeps its audio (what `study` plays): 16 kHz, the aligned
  // samples the log-mels were computed from; a video without audio has none.
  EXPECT_EQ(grid.audio_path, (b.out / "raw" / "grid_cropped" / (grid.interval_id + ".m4a")).string());
  const DecodedAudio speech = decode_audio(grid.audio_path);
  EXPECT_EQ(speech.sample_rate, 16000);
  EXPECT_NEAR(speech.start_seconds, 0.0, 0.001);  // sample 0 at pose frame 0
  EXPECT_NEAR(speech.duration_seconds(), seconds, 0.07);  // the aligned audio, to an AAC frame (64 ms)
  double energy = 0;
  for (const float x : speech.samples) energy += static_cast<double>(x) * x;
  EXPECT_GT(energy / static_cast<double>(speech.samples.size()), 1e-5);
  const auto& clip = find(r, "signer/clip.mp4");
  EXPECT_TRUE(clip.audio_path.empty());
  EXPECT_FALSE(fs::exists(b.out / "raw" / "signer_cropped" / (clip.interval_id + ".m4a")));
  // The video gone, a rerun removes its speech with its interval file, and a killed run's partial one.
  std::ofstream(grid.audio_path + ".tmp") << "a killed run's";
  fs::remove_all(b.root / "grid");
  fs::remove(b.root / "splits.csv");
  b.run();
  EXPECT_FALSE(fs::exists(grid.audio_path));
  EXPECT_FALSE(fs::exists(grid.audio_path + ".tmp"));
  EXPECT_FALSE(fs::exists(grid.h5_path));

  // Text: each word from floor(start * 15) to the next word's start frame, split over its two pieces
  // (remainder to the second), read here from the alignment JSON itself.
  ASSERT_EQ(g.text_tokens->size(), 45u);
  ASSERT_EQ(g.text_bert->rows, 45u);
  const auto doc = grid_word_timings();
  EXPECT_EQ(grid.notes, std::vector<std::string>{(b.root / "grid" / "bbaf2n.words.json").string() +
                                                 ": 10 of the 20 words start after the video's end (3.00 s; the first, word 10, at "
                                                 "4.000 s): those words have no frame, no text"});
  std::vector<double> starts;
  for (const auto& w : doc["w"])
    if (w["t"].get<std::string>() != "<sil>") starts.push_back(w["b"].get<double>());
  std::vector<std::int64_t> expected(45, 0);
  for (std::size_t w = 0; w + 1 < starts.size(); ++w) {
    const auto first = static_cast<std::size_t>(std::floor(starts[w] * 15 + 1e-9));
    const auto end = std::min<std::size_t>(45, static_cast<std::size_t>(std::floor(starts[w + 1] * 15 + 1e-9)));
    if (first >= 45) break;
    const std::size_t n = end - first;
    for (std::size_t f = first; f < end; ++f)
      expected[f] = static_cast<std::int64_t>(5000 + 2 * w + (f - first >= n / 2 ? 1 : 0));
  }
  EXPECT_EQ(*g.text_tokens, expected);
  for (std::size_t f = 0; f < 45; ++f) {
    const float piece = expected[f] == 0 ? 0.0f : static_cast<float>(expected[f] - 5000);
    ASSERT_FLOAT_EQ(g.text_bert->at(f, 0), piece) << f;
  }
}

TEST(RawIngestGraph, RerunsWriteIdenticalFilesWhateverTheConcurrency) {
  Batch b;
  const RawIngestReport one = b.run(1);
  std::vector<std::string> hashes;
  for (const auto& v : one.videos)
    if (v.ok()) hashes.push_back(hash_file(v.h5_path));
  const RawIngestReport two = b.run(2);
  std::vector<std::string> again;
  for (const auto& v : two.videos)
    if (v.ok()) again.push_back(hash_file(v.h5_path));
  EXPECT_EQ(hashes.size(), 2u);
  EXPECT_EQ(hashes, again);
}

TEST(RawIngestGraph, ARerunRemovesTheFilesOfVideosThatAreGoneButNoOtherFile) {
  Batch b;
  const RawIngestReport first = b.run();
  const std::string clip_h5 = find(first, "signer/clip.mp4").h5_path;
  ASSERT_TRUE(fs::exists(clip_h5));
  const fs::path foreign = b.out / "processed" / "signer" / "120145.h5";
  write_text_file(foreign, "not ours");
  fs::remove(b.root / "signer" / "clip.mp4");
  const RawIngestReport second = b.run();
  EXPECT_EQ(second.videos_ok, 1u);
  EXPECT_FALSE(fs::exists(clip_h5));
  EXPECT_TRUE(fs::exists(foreign));
  EXPECT_TRUE(fs::exists(find(second, "grid/bbaf2n.mpg").h5_path));
}

std::set<std::string> files_under(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.insert(e.path().string());
  return out;
}

std::string refusal(const RawIngestOptions& o) {
  try {
    run_raw_ingest(o);
  } catch (const PatsOutRefused& e) {
    EXPECT_EQ(e.path(), o.pats_out);
    return e.problem();
  }
  ADD_FAILURE() << "wrote " << o.pats_out;
  return "";
}

// A run prunes the files of videos it does not find, so it writes only a PATS folder of its own:
// not one another raw folder's run wrote, not a corpus of its own, not the raw folder itself.
TEST(RawIngestGraph, APatsFolderOfAnotherRawFolderOrACorpusOfItsOwnIsRefusedUntouched) {
  TempDir tmp;
  const fs::path a = tmp / "a", b = tmp / "b", shared = tmp / "shared";
  add_signer_video(a, "signer", "clip");
  add_signer_video(b, "other", "clip");
  RawIngestOptions o;
  o.raw_root = a.string();
  o.pats_out = shared.string();
  o.progress = false;
  ASSERT_EQ(run_raw_ingest(o).videos_ok, 1u);
  const auto a_files = files_under(shared / "processed");
  ASSERT_EQ(a_files.size(), 1u);

  o.raw_root = b.string();
  EXPECT_NE(refusal(o).find("holds the PATS folder of the raw folder " + fs::weakly_canonical(a).string() + ", not of "),
            std::string::npos);
  EXPECT_EQ(files_under(shared / "processed"), a_files);  // a's file is still there
  o.raw_root = a.string();
  EXPECT_EQ(run_raw_ingest(o).videos_ok, 1u);  // its own raw folder again: fine

  const fs::path corpus = tmp / "corpus";
  std::vector<IntervalRow> rows(1);
  rows[0] = {"120145", "bee", 0, 5, "", "", "train", 0};
  fs::create_directories(corpus);
  write_intervals_csv((corpus / "cmu_intervals_df.csv").string(), rows);
  o.pats_out = corpus.string();
  EXPECT_NE(refusal(o).find("holds a PATS corpus the raw ingest did not write (cmu_intervals_df.csv lists 120145)"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(corpus / "processed"));  // nothing written there

  o.pats_out = a.string();
  EXPECT_NE(refusal(o).find("is the raw folder itself"), std::string::npos);
  // Inside it (a speaker folder of it, or a new folder there): a rerun would read it as a speaker's.
  for (const fs::path& inside : {a / "signer", a / "pats"}) {
    o.pats_out = inside.string();
    EXPECT_NE(refusal(o).find("is inside the raw folder " + fs::weakly_canonical(a).string()), std::string::npos) << inside;
  }
  EXPECT_FALSE(fs::exists(a / "pats"));
  EXPECT_FALSE(fs::exists(a / "signer" / "processed"));
  // Above it: its raw/<speaker>_cropped/ speech files would land in the raw folder's parent tree.
  o.pats_out = tmp.str();
  EXPECT_NE(refusal(o).find("holds the raw folder " + fs::weakly_canonical(a).string()), std::string::npos);

  // A folder an earlier version wrote (raw rows only, no record of its raw folder) is taken.
  fs::remove(shared / ".zsm-raw-ingest-source");
  o.pats_out = shared.string();
  EXPECT_EQ(run_raw_ingest(o).videos_ok, 1u);
  EXPECT_TRUE(fs::exists(shared / ".zsm-raw-ingest-source"));

  // Moved together with its PATS folder: the recorded raw folder is gone, and the folder is taken
  // over for the raw folder's new place.
  const fs::path moved = tmp / "moved";
  fs::create_directories(moved);
  fs::rename(a, moved / "a");
  fs::rename(shared, moved / "shared");
  o.raw_root = (moved / "a").string();
  o.pats_out = (moved / "shared").string();
  EXPECT_EQ(run_raw_ingest(o).videos_ok, 1u);
  std::ifstream marker(moved / "shared" / ".zsm-raw-ingest-source");
  std::string recorded;
  std::getline(marker, recorded);
  EXPECT_EQ(recorded, fs::weakly_canonical(moved / "a").string());

  // A CSV the raw ingest cannot read is a refusal of the folder too, not a failure of the CSV.
  const fs::path odd = tmp / "odd";
  fs::create_directories(odd);
  write_text_file(odd / "cmu_intervals_df.csv", "not,a,pats,csv\n");
  o.pats_out = odd.string();
  EXPECT_NE(refusal(o).find("holds a cmu_intervals_df.csv the raw ingest cannot read"), std::string::npos);
}

TEST(RawIngestGraph, DefaultOutputSitsBesideTheRoot) {
  EXPECT_EQ(default_raw_pats_out("/data/raw"), "/data/raw_pats");
  EXPECT_EQ(default_raw_pats_out("/data/raw/"), "/data/raw_pats");
  TempDir tmp;
  RawIngestOptions o;
  o.raw_root = tmp.str();
  o.pats_out = (tmp / "out").string();
  EXPECT_THROW(run_raw_ingest(o), InputError);
}

}  // namespace
}  // namespace zsm
