#include "storage/file_stamp.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/content_hash.h"
#include "core/error.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

std::string problem_of(const std::string& path) {
  try {
    stamp_file(path);
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path);
    return e.problem();
  }
  ADD_FAILURE() << path << " was stamped";
  return {};
}

TEST(FileStamp, IsTheSizeMtimeAndContentHashOfTheBytesItRead) {
  testing::TempDir dir;
  const auto path = (dir / "7.h5").string();
  const std::string content(3u << 20, 'x');  // more than one 2 MB page of the reused buffer
  std::ofstream(path, std::ios::binary) << content;
  const FileStamp stamp = stamp_file(path);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(stamp.size_bytes, content.size());
  EXPECT_EQ(stamp.mtime_ns, static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec);
  EXPECT_EQ(stamp.content_hash, hash_file(path));
  EXPECT_EQ(std::string(stamp.bytes.begin(), stamp.bytes.end()), content);

  const auto small = (dir / "8.h5").string();
  std::ofstream(small, std::ios::binary) << "abc";
  const FileStamp next = stamp_file(small);
  EXPECT_EQ(std::string(next.bytes.begin(), next.bytes.end()), "abc");
  EXPECT_EQ(next.content_hash, hash_bytes("abc", 3));
}

TEST(FileStamp, AFileThatCannotBeReadSaysWhy) {
  testing::TempDir dir;
  EXPECT_EQ(problem_of((dir / "absent.h5").string()), "cannot be read (No such file or directory)");
  fs::create_directory(dir / "dir.h5");
  EXPECT_NE(problem_of((dir / "dir.h5").string()).find("read error"), std::string::npos);
}

TEST(FileStamp, TheCatalogsStampHoldsForTheSameFileCsvRowAndHopOnly) {
  const PatsWorkItem item{"7", "oliver", "train", "/corpus/processed/oliver/7.h5", 2.0, 8.5};
  FileStamp file;
  file.size_bytes = 1644928;
  file.mtime_ns = 1765500000123456789LL;
  file.content_hash = "0123456789abcdef0123456789abcdef";
  const CatalogFileStamp catalogued{"oliver", "train", "processed/oliver/7.h5", 2.0, 8.5, file.size_bytes,
                                    file.mtime_ns, file.content_hash, 10, "missing key text/bert"};
  EXPECT_TRUE(stamp_unchanged(catalogued, item, file, 10));  // the path is relative in the catalog
  EXPECT_FALSE(stamp_unchanged(catalogued, item, file, 20));
  const auto changed = [&](auto edit) {
    PatsWorkItem i = item;
    FileStamp f = file;
    edit(i, f);
    return !stamp_unchanged(catalogued, i, f, 10);
  };
  EXPECT_TRUE(changed([](PatsWorkItem& i, FileStamp&) { i.split = "dev"; }));  // the CSV row changed
  EXPECT_TRUE(changed([](PatsWorkItem& i, FileStamp&) { i.speaker = "seth"; }));
  EXPECT_TRUE(changed([](PatsWorkItem& i, FileStamp&) { i.start_time = 2.5; }));
  EXPECT_TRUE(changed([](PatsWorkItem& i, FileStamp&) { i.end_time = 9.0; }));
  EXPECT_TRUE(changed([](PatsWorkItem&, FileStamp& f) { f.content_hash = "0123"; }));  // same size and mtime, other content
  EXPECT_TRUE(changed([](PatsWorkItem&, FileStamp& f) { f.size_bytes += 1; }));
  EXPECT_TRUE(changed([](PatsWorkItem&, FileStamp& f) { f.mtime_ns += 1; }));
}

}  // namespace
}  // namespace zsm
