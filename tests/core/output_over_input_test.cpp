#include "core/output_over_input.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

// The same file under another spelling, a hard link or a symbolic link is the same file; a new
// path, or a file beside it, is not.
TEST(OutputOverInput, RefusesTheSameFileUnderAnyNameOnly) {
  testing::TempDir dir;
  const std::string bank = (dir / "bank.db").string();
  std::ofstream(bank) << "bank";
  fs::create_hard_link(bank, dir / "hard.db");
  fs::create_symlink(bank, dir / "soft.db");
  std::ofstream(dir / "other.db") << "other";
  for (const auto& same : {bank, (dir / "." / "bank.db").string(), (dir / "hard.db").string(), (dir / "soft.db").string()}) {
    EXPECT_TRUE(same_file(same, bank)) << same;
    try {
      refuse_output_over_inputs(same, {{"catalog", ""}, {"style bank", bank}});
      ADD_FAILURE() << same;
    } catch (const InputError& e) {
      EXPECT_EQ(e.problem(), "is also the style bank this command reads (" + bank + "); choose another --out") << e.what();
    }
  }
  for (const auto& other : {(dir / "new.h5").string(), (dir / "other.db").string(), dir.str()}) {
    EXPECT_FALSE(same_file(other, bank)) << other;
    EXPECT_NO_THROW(refuse_output_over_inputs(other, {{"style bank", bank}, {"catalog", ""}})) << other;
  }
  EXPECT_FALSE(same_file("", ""));
}

}  // namespace
}  // namespace zsm
