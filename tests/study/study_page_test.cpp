// The study page's files: offline (no URL outside the folder), the sessions' stimuli without the
// key, the paper's six questions and scale, and the training picture.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "pose/pats_skeleton.h"
#include "study/skeleton_svg.h"
#include "study/study_page.h"
#include "study/study_questions.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

StudyDesign small_design() {
  std::vector<StudyPair> pairs;
  for (int i = 0; i < 5; ++i) {
    std::string source = "s", reference = "r";  // appended, not prefixed: GCC 12 warns (-Wrestrict) on "s" + to_string(i) here
    source += std::to_string(i);
    reference += std::to_string(i);
    pairs.push_back({source, "a", "b</script>", reference, "seen"});
  }
  return design_study(pairs, 2, 3);
}

std::map<std::string, std::string> files_of(const StudyDesign& d, const StudyPageOptions& o) {
  std::map<std::string, std::string> m;
  for (auto& f : study_page_files(d, o)) m[f.name] = f.text;
  return m;
}

TEST(StudyPage, IsOfflineAndLoadsItsOwnScripts) {
  const auto files = files_of(small_design(), {});
  ASSERT_EQ(files.size(), 4u);
  for (const auto& [name, text] : files) {
    EXPECT_EQ(text.find("http://"), std::string::npos) << name;
    EXPECT_EQ(text.find("https://"), std::string::npos) << name;
    EXPECT_EQ(text.find("//cdn"), std::string::npos) << name;
  }
  const std::string& html = files.at("index.html");
  EXPECT_NE(html.find("<script src=\"stimuli.js\"></script>"), std::string::npos);
  EXPECT_LT(html.find("stimuli.js"), html.find("study.js"));  // the data before the logic
  EXPECT_NE(html.find("href=\"study.css\""), std::string::npos);
  // The script builds the export and the autofill the tests drive.
  const std::string& js = files.at("study.js");
  EXPECT_NE(js.find("new Blob("), std::string::npos);
  EXPECT_NE(js.find("id: \"export\""), std::string::npos);
  EXPECT_NE(js.find("autofill"), std::string::npos);
}

TEST(StudyPage, StimuliScriptHoldsTheSessionsAndQuestionsButNotTheKey) {
  const StudyDesign d = small_design();
  StudyPageOptions o;
  o.training_svg = "<svg></svg>";
  const std::string js = study_stimuli_script(d, o);
  ASSERT_EQ(js.rfind("window.ZSM_STUDY = ", 0), 0u);
  for (const auto& s : d.stimuli) {
    EXPECT_NE(js.find("\"" + s.id + "\""), std::string::npos) << s.id;
    EXPECT_NE(js.find("\"" + s.a_video + "\""), std::string::npos) << s.id;
  }
  for (const auto& f : kStudyFactors) {
    EXPECT_NE(js.find(std::string(f.key)), std::string::npos);
    EXPECT_NE(js.find(std::string(f.question)), std::string::npos);
  }
  for (const auto& s : kStudyScale) EXPECT_NE(js.find(std::string(s)), std::string::npos);
  // Nothing that tells the model's side, nor the pairs' provenance.
  EXPECT_EQ(js.find("model"), std::string::npos);
  EXPECT_EQ(js.find("source_interval"), std::string::npos);
  EXPECT_EQ(js.find("\"s0\""), std::string::npos);
  // A session array per session, in order: '[', '{' and the key "a", spaces allowed between.
  const auto after_spaces = [&](std::size_t i) {
    while (i < js.size() && std::isspace(static_cast<unsigned char>(js[i]))) ++i;
    return i;
  };
  std::size_t n = 0;
  for (std::size_t i = js.find('['); i != std::string::npos; i = js.find('[', i + 1)) {
    const std::size_t brace = after_spaces(i + 1);
    if (brace < js.size() && js[brace] == '{' && js.compare(after_spaces(brace + 1), 3, "\"a\"") == 0) ++n;
  }
  EXPECT_EQ(n, d.sessions);
  EXPECT_EQ(js.find("</"), std::string::npos);  // "</svg>" escaped: no string closes a script element
}

TEST(StudyPage, WritesItsFilesIntoTheKitFolder) {
  testing::TempDir dir("zsm_study_page");
  write_study_page((dir / "kit").string(), small_design(), {});
  for (const char* f : {"index.html", "study.js", "study.css", "stimuli.js"}) EXPECT_TRUE(std::filesystem::exists(dir / "kit" / f)) << f;
}

TEST(SkeletonSvg, DrawsTheBonesOfTheKnownJointsAndNamesThem) {
  std::vector<double> frame(2 * kPatsSkeletonJoints, std::numeric_limits<double>::quiet_NaN());
  auto set = [&](int j, double x, double y) {
    frame[static_cast<std::size_t>(pats_x_column(j))] = x;
    frame[static_cast<std::size_t>(pats_y_column(j))] = y;
  };
  set(pats_joint::kNeck, 100, 100);
  set(pats_joint::kRShoulder, 60, 100);
  set(pats_joint::kRElbow, 50, 150);
  set(pats_joint::kLShoulder, 140, 100);
  const std::string svg = skeleton_svg(frame, {0, 1, 2, 3, 4});  // the right wrist is missing
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  std::size_t lines = 0, circles = 0;
  for (std::size_t at = 0; (at = svg.find("<line", at)) != std::string::npos; ++at) ++lines;
  for (std::size_t at = 0; (at = svg.find("<circle", at)) != std::string::npos; ++at) ++circles;
  EXPECT_EQ(lines, 3u);    // neck-rshoulder, rshoulder-relbow, neck-lshoulder
  EXPECT_EQ(circles, 4u);
  EXPECT_NE(svg.find(">right elbow<"), std::string::npos);
  EXPECT_EQ(svg.find(">right wrist<"), std::string::npos);
  EXPECT_THROW(skeleton_svg({1, 2}, {0}), std::invalid_argument);
}

}  // namespace
}  // namespace zsm
