#include "nodes/raw_video_source.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/support/raw_speaker_folder.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;
using namespace zsm::testing;

TEST(RawVideoSource, ListsVideosPerSpeakerWithTheFilesBesideThem) {
  TempDir tmp;
  const fs::path root = tmp / "raw";
  add_signer_video(root, "signer", "clip");
  fs::create_directories(root / "bob" / "talk2");  // OpenPose folder named like the video
  write_text_file(root / "bob" / "talk2.mkv", "not really a video");
  write_text_file(root / "bob" / "talk1.webm", "x");
  write_text_file(root / "bob" / "talk1.words.csv", "word,start,end\n");
  write_text_file(root / "bob" / "talk1.bert.npy", "x");
  write_text_file(root / "bob" / "notes.txt", "not a video");
  write_text_file(root / "bob" / "voice.m4a", "audio only");  // with keypoints beside it: said, not ingested
  fs::create_directories(root / "bob" / "voice_openpose");
  write_text_file(root / "signer" / "clip.wav", "the video's audio");  // beside its video and keypoints: nothing to say
  // Dot-files are not the user's (core/hidden_file.h): macOS' AppleDouble twins, its volume folders.
  write_text_file(root / "bob" / "._talk1.webm", "Mac OS X");
  write_text_file(root / "._signer", "Mac OS X");
  fs::create_directories(root / ".Trashes" / "501");
  write_text_file(root / ".Trashes" / "501" / "old.mp4", "x");
  fs::create_directories(root / "bob" / ".cache");
  write_text_file(root / "bob" / ".cache" / "talk1.mp4", "x");  // no video a level too deep
  // As a spreadsheet saves it: byte-order mark, CRLF.
  write_text_file(root / "splits.csv", "\xEF\xBB\xBFvideo,dataset\r\nbob/talk2.mkv,test\r\nsigner/clip.mp4,valid\r\n");

  const RawVideoListing listing = list_raw_videos(root.string());
  ASSERT_EQ(listing.jobs.size(), 3u);
  EXPECT_EQ(listing.jobs[0].video_fn, "bob/talk1.webm");
  EXPECT_EQ(listing.jobs[1].video_fn, "bob/talk2.mkv");
  EXPECT_EQ(listing.jobs[2].video_fn, "signer/clip.mp4");
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(listing.jobs[i].index, i);
  EXPECT_EQ(listing.jobs[0].split, "train");
  EXPECT_EQ(listing.jobs[1].split, "test");
  EXPECT_EQ(listing.jobs[2].split, "train");  // "valid" is refused, with a problem recorded
  ASSERT_EQ(listing.problems.size(), 1u);
  EXPECT_NE(listing.problems[0].find("splits.csv:3"), std::string::npos) << listing.problems[0];
  ASSERT_EQ(listing.refused.size(), 1u);  // a failure of the batch, not a warning
  const RawVideoOutcome& voice = listing.refused[0];
  EXPECT_FALSE(voice.ok());
  EXPECT_EQ(voice.video_fn, "bob/voice.m4a");
  EXPECT_EQ(voice.interval_id, raw_interval_id("bob", "voice.m4a"));
  EXPECT_EQ(voice.reason().find("raw_video_source: " + (root / "bob" / "voice.m4a").string() +
                                ": has OpenPose keypoints beside it but is no video file (.m4a)"),
            0u)
      << voice.reason();

  EXPECT_EQ(listing.jobs[0].word_timings_path, (root / "bob" / "talk1.words.csv").string());
  EXPECT_EQ(listing.jobs[0].bert_path, (root / "bob" / "talk1.bert.npy").string());
  EXPECT_TRUE(listing.jobs[0].tokens_path.empty());
  EXPECT_EQ(listing.jobs[0].openpose_dir, (root / "bob" / "talk1_openpose").string());  // expected, absent
  EXPECT_EQ(listing.jobs[1].openpose_dir, (root / "bob" / "talk2").string());
  EXPECT_EQ(listing.jobs[2].openpose_dir, (root / "signer" / "clip_openpose").string());
  EXPECT_TRUE(listing.jobs[2].word_timings_path.empty());

  RawVideoSource source(listing.jobs);
  EXPECT_EQ(source.next()->video_fn, "bob/talk1.webm");
  source.next();
  source.next();
  EXPECT_FALSE(source.next().has_value());
}

// Looking for an OpenPose folder that is not there is no listing error: the video is listed, and its
// job says what is missing (the listing once failed whole, "cannot be listed: No such file or
// directory", when the last video looked at had none).
TEST(RawVideoSource, AVideoWithoutKeypointsLastInTheFolderIsListedAndTheRestWithIt) {
  TempDir tmp;
  const fs::path root = tmp / "raw";
  add_signer_video(root, "signer", "clip");
  fs::create_directories(root / "zoe");
  write_text_file(root / "zoe" / "talk.mp4", "x");  // the last video looked at: no OpenPose folder
  write_text_file(root / "zoe" / "zz_notes.txt", "no keypoints beside it either");
  const RawVideoListing listing = list_raw_videos(root.string());
  ASSERT_EQ(listing.jobs.size(), 2u);
  EXPECT_EQ(listing.jobs[1].video_fn, "zoe/talk.mp4");
  EXPECT_EQ(listing.jobs[1].openpose_dir, (root / "zoe" / "talk_openpose").string());
  EXPECT_TRUE(listing.problems.empty()) << listing.problems.front();
}

// A splits.csv row the listing does not use is said: the video it meant would otherwise train.
TEST(RawVideoSource, SplitRowsThatNameNoVideoOrContradictEachOtherAndDanglingLinksAreSaid) {
  TempDir tmp;
  const fs::path root = tmp / "raw";
  add_signer_video(root, "signer", "clip");
  fs::create_directories(root / "b");
  write_text_file(root / "b" / "TALK.MP4", "x");
  fs::create_symlink(tmp / "nowhere.mp4", root / "b" / "gone.mp4");
  write_text_file(root / "splits.csv", "video,dataset\nb/talk.mp4,dev\nb/missing.mp4,test\nsigner/clip.mp4,dev\nsigner/clip.mp4,test\nclip.mp4,dev\n");
  const RawVideoListing listing = list_raw_videos(root.string());
  ASSERT_EQ(listing.jobs.size(), 2u);  // the dangling link is no job
  EXPECT_EQ(listing.jobs[0].video_fn, "b/TALK.MP4");
  EXPECT_EQ(listing.jobs[0].split, "train");
  EXPECT_EQ(listing.jobs[1].split, "test");  // the later row
  ASSERT_EQ(listing.refused.size(), 1u);
  EXPECT_EQ(listing.refused[0].video_fn, "b/gone.mp4");
  EXPECT_EQ(listing.refused[0].reason(), "raw_video_source: " + (root / "b" / "gone.mp4").string() + ": is a soft link to " +
                                             (tmp / "nowhere.mp4").string() + ", which does not exist: not ingested");
  const std::string splits = (root / "splits.csv").string();
  const std::vector<std::string> expected = {
      splits + ":5: signer/clip.mp4 is listed again, as test (line 4 says dev): this later row is used",
      splits + ":3: b/missing.mp4 is no video of the folder; the row is not used",
      splits + ":6: clip.mp4 is no video of the folder (rows name videos as <speaker>/<file>); the row is not used",
      splits + ":2: b/talk.mp4 is no video of the folder (names are matched with their case: did you mean b/TALK.MP4?); the row "
               "is not used"};
  std::vector<std::string> got = listing.problems;
  std::sort(got.begin(), got.end());
  std::vector<std::string> want = expected;
  std::sort(want.begin(), want.end());
  EXPECT_EQ(got, want);
}

// talk.mp4 and talk.mkv would read the same talk_openpose/ and talk.words.json: one recording
// twice, or two with one set of keypoints. Neither is ingested, and both are named.
TEST(RawVideoSource, VideosThatShareANameInOneFolderAreSaidAndNoneIsIngested) {
  TempDir tmp;
  const fs::path root = tmp / "raw";
  add_signer_video(root, "signer", "clip");
  write_text_file(root / "signer" / "clip.mkv", "a copy in another container");
  add_signer_video(root, "zoe", "talk");
  write_text_file(root / "splits.csv", "video,dataset\nsigner/clip.mkv,test\n");
  const RawVideoListing listing = list_raw_videos(root.string());
  ASSERT_EQ(listing.jobs.size(), 1u);
  EXPECT_EQ(listing.jobs[0].video_fn, "zoe/talk.mp4");
  EXPECT_TRUE(listing.problems.empty()) << listing.problems.front();  // no "is no video of the folder" for the splits row
  ASSERT_EQ(listing.refused.size(), 2u);
  for (const char* name : {"clip.mkv", "clip.mp4"})
    EXPECT_EQ(listing.refused[name == std::string("clip.mkv") ? 0 : 1].reason(),
              "raw_video_source: " + (root / "signer" / name).string() + ": shares its name with another video in " + (root / "signer").string() +
                  " (clip.mkv, clip.mp4), so they would read the same clip_openpose/ keypoints and clip.words.* timings: none of "
                  "them is ingested; keep one, or rename the others with their own keypoints");
}

// Videos where the layout does not look: in the raw folder itself, a folder too deep, or with a
// name that is not UTF-8 text. Each is a failure that says where videos go.
TEST(RawVideoSource, VideosOutsideTheSpeakerFoldersOrWithANameThatIsNotTextAreSaid) {
  TempDir tmp;
  const fs::path root = tmp / "raw";
  add_signer_video(root, "signer", "clip");
  write_text_file(root / "top.mp4", "x");
  fs::create_directories(root / "signer" / "session2");
  write_text_file(root / "signer" / "session2" / "deep.mp4", "x");
  write_text_file(root / "signer" / "cl\xe9.mp4", "x");  // Latin-1
  // OpenPose's own renderings (--write_video) in a keypoints folder are no videos to ingest.
  write_text_file(root / "signer" / "clip_openpose" / "result.avi", "x");
  fs::create_directories(root / "signer" / "clip");
  write_text_file(root / "signer" / "clip" / "rendered.mp4", "x");
  const RawVideoListing listing = list_raw_videos(root.string());
  ASSERT_EQ(listing.jobs.size(), 1u);
  ASSERT_EQ(listing.refused.size(), 3u);
  EXPECT_EQ(listing.refused[0].reason(), "raw_video_source: " + (root / "top.mp4").string() +
                                             ": is in the raw folder itself, not in a speaker folder: not ingested; move it (and its "
                                             "keypoints) into " + (root / "<speaker>").string() + "/");
  EXPECT_TRUE(listing.refused[0].video_fn.empty());
  EXPECT_EQ(listing.refused[1].video_fn, "signer/cl\xe9.mp4");
  EXPECT_NE(listing.refused[1].reason().find("the file's name is not UTF-8 text: rename it"), std::string::npos);
  EXPECT_EQ(listing.refused[2].video_fn, "signer/session2/deep.mp4");
  EXPECT_TRUE(listing.refused[2].interval_id.empty());
  EXPECT_NE(listing.refused[2].reason().find("is in a folder inside the speaker folder " + (root / "signer").string()),
            std::string::npos);
}

TEST(RawVideoSource, ASplitsFileWithoutItsColumnsIsRefusedNotIgnored) {
  TempDir tmp;
  const fs::path root = tmp / "raw";
  add_signer_video(root, "signer", "clip");
  for (const char* header : {"file;split\nsigner/clip.mp4;test\n", "video,set\nsigner/clip.mp4,test\n"}) {
    write_text_file(root / "splits.csv", header);
    try {
      list_raw_videos(root.string());
      ADD_FAILURE() << "a splits.csv without both columns was accepted: " << header;
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), (root / "splits.csv").string());
      EXPECT_EQ(e.problem(), "line 1: the header must name both columns, video and dataset");
    }
  }
}

TEST(RawVideoSource, IntervalIdsAreDeterministicAndDistinct) {
  const std::string a = raw_interval_id("signer", "clip.mp4");
  EXPECT_EQ(a, raw_interval_id("signer", "clip.mp4"));
  EXPECT_NE(a, raw_interval_id("signer", "clip2.mp4"));
  EXPECT_NE(a, raw_interval_id("other", "clip.mp4"));
  EXPECT_EQ(a.size(), 19u);
  EXPECT_EQ(a.rfind("raw", 0), 0u);
}

TEST(RawVideoSource, AFolderWithoutVideosIsAnInputError) {
  TempDir tmp;
  fs::create_directories(tmp / "speaker");
  write_text_file(tmp / "speaker" / "readme.txt", "x");
  EXPECT_THROW(list_raw_videos(tmp.str()), InputError);
  EXPECT_THROW(list_raw_videos((tmp / "absent").string()), InputError);
  // One speaker's folder given as the root: said as such, before anything is made beside it.
  add_signer_video(tmp / "raw", "signer", "clip");
  try {
    list_raw_videos((tmp / "raw" / "signer").string());
    ADD_FAILURE() << "a speaker folder as the root was listed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds its videos itself (clip.mp4), not in speaker folders: it looks like one speaker's folder"),
              std::string::npos)
        << e.what();
  }
  // A loose video beside a speaker folder whose videos are all refused is not that: each is said.
  {
    TempDir other;
    write_text_file(other / "a.mp4", "x");
    fs::create_directories(other / "bob");
    write_text_file(other / "bob" / "talk.mp4", "x");
    write_text_file(other / "bob" / "talk.mkv", "x");
    const RawVideoListing l = list_raw_videos(other.str());
    EXPECT_TRUE(l.jobs.empty());
    EXPECT_EQ(l.refused.size(), 3u);
  }
  EXPECT_TRUE(is_raw_video_file("A.MP4"));
  for (const char* camera : {"00012.MTS", "00012.m2ts", "VID_0001.3gp", "talk.wmv"}) EXPECT_TRUE(is_raw_video_file(camera)) << camera;
  EXPECT_FALSE(is_raw_video_file("a.words.json"));
}

}  // namespace
}  // namespace zsm
