// probe_pats_image + validate_pats_facts (ingest's no-copy path) against read_pats_interval +
// validate_pats_interval (HDF5 reads every value) on the same files.
#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "storage/pats_h5.h"
#include "storage/pats_validation.h"
#include "tests/support/pats_corpus_writer.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

std::vector<char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

PatsImageFacts probe(const std::string& path) {
  const auto bytes = file_bytes(path);
  return probe_pats_image(path, bytes.data(), bytes.size());
}

// Replaces `key` by a chunked, deflate-compressed float dataset holding `values`.
void rewrite_compressed(const std::string& path, const std::string& key, const Array2D<float>& values) {
  H5::H5File file(path, H5F_ACC_RDWR);
  ASSERT_GE(H5Ldelete(file.getId(), key.c_str(), H5P_DEFAULT), 0);
  const hsize_t dims[2] = {values.rows, values.cols};
  const hsize_t chunk[2] = {16, values.cols};
  H5::DSetCreatPropList props;
  props.setChunk(2, chunk);
  props.setDeflate(6);
  file.createDataSet(key, H5::PredType::NATIVE_FLOAT, H5::DataSpace(2, dims), props)
      .write(values.values.data(), H5::PredType::NATIVE_FLOAT);
}

TEST(PatsImageProbe, AGoodFileIsCheckedInPlaceWithTheShapesHdf5Reads) {
  testing::TempDir dir;
  const auto path = (dir / "good.h5").string();
  write_pats_interval(path, testing::make_pats_interval(100, 3));
  const auto facts = probe(path);
  const auto info = probe_pats_file(path);
  EXPECT_TRUE(facts.unreadable.empty());
  EXPECT_TRUE(facts.attributes_problem.empty());
  ASSERT_EQ(facts.datasets.size(), info.datasets.size());
  for (const auto& [key, dims] : info.datasets) {
    ASSERT_TRUE(facts.datasets.count(key)) << key;
    EXPECT_EQ(facts.datasets.at(key).dims, dims) << key;
    EXPECT_TRUE(facts.datasets.at(key).in_place) << key;  // write_pats_interval: contiguous, native
    EXPECT_EQ(facts.datasets.at(key).non_finite, 0u) << key;
  }
  const auto v = validate_pats_facts(facts, 100 / 15.0);
  const auto reference = validate_pats_interval(read_pats_interval(path), 100 / 15.0);
  EXPECT_TRUE(v.ok()) << v.reason();
  EXPECT_EQ(v.notes, reference.notes);
  EXPECT_EQ(v.frames, reference.frames);
  EXPECT_EQ(v.has_bert, reference.has_bert);
  EXPECT_EQ(v.has_tokens, reference.has_tokens);
}

TEST(PatsImageProbe, ANaNInAContiguousDatasetIsFoundInPlaceAndNamed) {
  testing::TempDir dir;
  const auto path = (dir / "nan.h5").string();
  auto iv = testing::make_pats_interval(100, 5);
  iv.pose_data->at(2, 3) = std::numeric_limits<double>::quiet_NaN();
  iv.pose_data->at(7, 0) = std::numeric_limits<double>::infinity();
  iv.log_mel_400->at(5, 1) = -std::numeric_limits<float>::infinity();
  write_pats_interval(path, iv);
  const auto facts = probe(path);
  const auto& pose = facts.datasets.at(pats_key::kPoseData);
  EXPECT_TRUE(pose.in_place);
  EXPECT_EQ(pose.non_finite, 2u);
  EXPECT_EQ(pose.first_non_finite, 2u * kPatsPoseColumns + 3);
  EXPECT_TRUE(facts.datasets.at(pats_key::kLogMel400).in_place);
  EXPECT_EQ(facts.datasets.at(pats_key::kLogMel400).non_finite, 1u);
  const auto v = validate_pats_facts(facts);
  EXPECT_NE(v.reason().find("pose/data has 2 NaN or infinite values (first at row 2, column 3)"), std::string::npos)
      << v.reason();
  EXPECT_NE(v.reason().find("audio/log_mel_400 has 1 NaN or infinite value (first at row 5, column 1)"),
            std::string::npos)
      << v.reason();
  EXPECT_EQ(v.problems, validate_pats_interval(read_pats_interval(path)).problems);
}

TEST(PatsImageProbe, ExtremeFiniteValuesAreNotNaNAndOnlyThoseBeyondFloat32AreRefused) {
  testing::TempDir dir;
  const auto path = (dir / "edges.h5").string();
  auto iv = testing::make_pats_interval(100, 7);
  // Finite values whose exponent is all ones but one bit, zero, or denormal: none is NaN or inf.
  // The two largest, and the next double above float32's largest, are beyond float32's range, which
  // is its own problem (float32's own largest is not).
  constexpr double kFloatMax = std::numeric_limits<float>::max();
  const double doubles[] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
                            std::numeric_limits<double>::denorm_min(), -0.0, -std::numeric_limits<double>::min(),
                            kFloatMax, -kFloatMax, std::nextafter(kFloatMax, 0.0), -std::nextafter(kFloatMax, 1e300)};
  const float floats[] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest(),
                          std::numeric_limits<float>::denorm_min(), -0.0f};
  for (std::size_t i = 0; i < std::size(doubles); ++i) iv.pose_data->values[i] = doubles[i];
  for (std::size_t i = 0; i < std::size(floats); ++i) iv.log_mel_400->values[i] = floats[i];
  iv.pose_normalize->values.back() = std::numeric_limits<double>::quiet_NaN();  // past any vector width
  iv.text_bert->values.back() = -std::numeric_limits<float>::infinity();
  write_pats_interval(path, iv);
  const auto facts = probe(path);
  EXPECT_EQ(facts.datasets.at(pats_key::kPoseData).non_finite, 0u);
  EXPECT_EQ(facts.datasets.at(pats_key::kPoseData).beyond_float32, 3u);
  EXPECT_EQ(facts.datasets.at(pats_key::kPoseData).first_beyond_float32, 0u);
  EXPECT_EQ(facts.datasets.at(pats_key::kLogMel400).non_finite, 0u);
  EXPECT_EQ(facts.datasets.at(pats_key::kLogMel400).beyond_float32, 0u);
  EXPECT_EQ(facts.datasets.at(pats_key::kPoseNormalize).beyond_float32, 0u);  // a NaN is not beyond the range
  EXPECT_NE(validate_pats_facts(facts).reason().find("pose/data has 3 values beyond float32's range, |v| > 3.4028235e38 (first at "
                                                     "row 0, column 0), which float32 cannot hold"),
            std::string::npos)
      << validate_pats_facts(facts).reason();
  const auto& normalize = facts.datasets.at(pats_key::kPoseNormalize);
  EXPECT_TRUE(normalize.in_place);
  EXPECT_EQ(normalize.non_finite, 1u);
  EXPECT_EQ(normalize.first_non_finite, iv.pose_normalize->values.size() - 1);
  EXPECT_EQ(facts.datasets.at(pats_key::kTextBert).non_finite, 1u);
  EXPECT_EQ(validate_pats_facts(facts).problems, validate_pats_interval(read_pats_interval(path)).problems);
}

TEST(PatsImageProbe, AChunkedCompressedDatasetGoesThroughHdf5AndIsValidatedTheSame) {
  testing::TempDir dir;
  const auto path = (dir / "chunked.h5").string();
  auto iv = testing::make_pats_interval(100, 6);
  write_pats_interval(path, iv);
  ASSERT_TRUE(iv.text_bert.has_value());
  Array2D<float> bert = *iv.text_bert;
  bert.at(40, 9) = std::numeric_limits<float>::quiet_NaN();
  rewrite_compressed(path, pats_key::kTextBert, bert);

  const auto facts = probe(path);
  const auto& f = facts.datasets.at(pats_key::kTextBert);
  EXPECT_FALSE(f.in_place);
  EXPECT_EQ(f.dims, (std::vector<std::uint64_t>{bert.rows, bert.cols}));
  EXPECT_EQ(f.non_finite, 1u);
  EXPECT_EQ(f.first_non_finite, 40u * bert.cols + 9);
  EXPECT_TRUE(facts.datasets.at(pats_key::kPoseData).in_place);  // the others stay in place
  const auto v = validate_pats_facts(facts);
  EXPECT_NE(v.reason().find("text/bert has 1 NaN or infinite value (first at row 40, column 9)"), std::string::npos)
      << v.reason();
  EXPECT_EQ(v.problems, validate_pats_interval(read_pats_interval(path)).problems);

  // The same file without the NaN validates clean through the same path.
  rewrite_compressed(path, pats_key::kTextBert, *iv.text_bert);
  const auto clean = probe(path);
  EXPECT_FALSE(clean.datasets.at(pats_key::kTextBert).in_place);
  EXPECT_TRUE(validate_pats_facts(clean).ok()) << validate_pats_facts(clean).reason();
}

// All-zero pose/data rows are frames without a pose (the raw ingest's undetected speaker): found
// in place and through HDF5 alike (-0.0 is 0), noted, and left out of the segments.
TEST(PatsImageProbe, AllZeroPoseRowsAreFramesWithoutAPoseInPlaceAndThroughHdf5) {
  testing::TempDir dir;
  const auto path = (dir / "gap.h5").string();
  auto iv = testing::make_pats_interval(200, 8);
  for (std::size_t t : {70u, 71u, 72u, 199u})
    for (std::size_t c = 0; c < kPatsPoseColumns; ++c) iv.pose_data->at(t, c) = (t == 71 && c % 2) ? -0.0 : 0.0;
  iv.pose_data->at(150, 0) = 0.0;  // one zero value is a pose
  write_pats_interval(path, iv);
  const std::vector<std::uint64_t> zero_rows = {70, 71, 72, 199};
  const auto facts = probe(path);
  ASSERT_TRUE(facts.datasets.at(pats_key::kPoseData).in_place);
  EXPECT_EQ(facts.datasets.at(pats_key::kPoseData).zero_rows, zero_rows);
  EXPECT_TRUE(facts.datasets.at(pats_key::kPoseNormalize).zero_rows.empty());  // pose/data's only
  const auto v = validate_pats_facts(facts, 200 / 15.0);
  ASSERT_TRUE(v.ok()) << v.reason();
  EXPECT_EQ(v.frames_without_pose, (std::vector<std::size_t>{70, 71, 72, 199}));
  EXPECT_NE(std::find(v.notes.begin(), v.notes.end(),
                      "pose/data has no pose (all zeros) in 4 of 200 frames (a person not detected): no segment covers them"),
            v.notes.end());
  const auto in_memory = validate_pats_interval(read_pats_interval(path), 200 / 15.0);
  EXPECT_EQ(in_memory.frames_without_pose, v.frames_without_pose);
  EXPECT_EQ(in_memory.notes, v.notes);

  Array2D<float> as_float(iv.pose_data->rows, iv.pose_data->cols);
  for (std::size_t i = 0; i < as_float.values.size(); ++i) as_float.values[i] = static_cast<float>(iv.pose_data->values[i]);
  rewrite_compressed(path, pats_key::kPoseData, as_float);
  const auto chunked = probe(path);
  EXPECT_FALSE(chunked.datasets.at(pats_key::kPoseData).in_place);
  EXPECT_EQ(chunked.datasets.at(pats_key::kPoseData).zero_rows, zero_rows);

  // No 64-frame stretch without such a frame: nothing to cut, a failure that says why.
  auto holes = testing::make_pats_interval(100, 9);
  for (std::size_t c = 0; c < kPatsPoseColumns; ++c) holes.pose_data->at(50, c) = 0.0;
  const auto none = validate_pats_interval(holes);
  EXPECT_EQ(none.reason(), "pose/data has no pose (all zeros) in 1 of 100 frames, and no 64-frame stretch without such a frame: "
                           "no segment to cut");
}

// Replaces `key` by a float64 dataset holding `values` (as h5py writes numpy's default dtype),
// contiguous or chunked and compressed.
void rewrite_as_double(const std::string& path, const std::string& key, const std::vector<double>& values,
                       hsize_t rows, hsize_t cols, bool chunked) {
  H5::H5File file(path, H5F_ACC_RDWR);
  ASSERT_GE(H5Ldelete(file.getId(), key.c_str(), H5P_DEFAULT), 0);
  const hsize_t dims[2] = {rows, cols};
  const hsize_t chunk[2] = {16, cols};
  H5::DSetCreatPropList props;
  if (chunked) {
    props.setChunk(2, chunk);
    props.setDeflate(6);
  }
  file.createDataSet(key, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, dims), props)
      .write(values.data(), H5::PredType::NATIVE_DOUBLE);
}

TEST(PatsImageProbe, ASpectrogramStoredAsDoubleBeyondFloat32IsNamedSoNotCalledInfinite) {
  for (const bool chunked : {false, true}) {
    testing::TempDir dir;
    const auto path = (dir / "double_mel.h5").string();
    const auto iv = testing::make_pats_interval(100, 8);
    write_pats_interval(path, iv);
    const Array2D<float>& mel = *iv.log_mel_400;
    std::vector<double> wide(mel.values.begin(), mel.values.end());
    wide[5 * mel.cols + 1] = 1e39;
    wide[7 * mel.cols] = -1e300;
    rewrite_as_double(path, pats_key::kLogMel400, wide, mel.rows, mel.cols, chunked);

    const auto facts = probe(path);
    const auto& f = facts.datasets.at(pats_key::kLogMel400);
    EXPECT_EQ(f.in_place, !chunked);
    EXPECT_EQ(f.non_finite, 0u);
    EXPECT_EQ(f.beyond_float32, 2u);
    const std::string expected = "audio/log_mel_400 has 2 values beyond float32's range, |v| > 3.4028235e38 (first at "
                                 "row 5, column 1), which float32 cannot hold";
    EXPECT_NE(validate_pats_facts(facts).reason().find(expected), std::string::npos) << validate_pats_facts(facts).reason();
    try {
      (void)read_pats_interval(path);
      ADD_FAILURE() << "read_pats_interval read a float key beyond float32's range";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }

    // Within float32's range, a float key stored as double reads back the floats it holds.
    std::vector<double> clean(mel.values.begin(), mel.values.end());
    rewrite_as_double(path, pats_key::kLogMel400, clean, mel.rows, mel.cols, chunked);
    EXPECT_TRUE(validate_pats_facts(probe(path)).ok());
    EXPECT_EQ(read_pats_interval(path).log_mel_400->values, mel.values);
  }
}

TEST(PatsImageProbe, BadImagesFailAsReadPatsIntervalImageDoes) {
  testing::TempDir dir;
  const auto path = (dir / "1.h5").string();
  write_pats_interval(path, testing::make_pats_interval(100, 7));
  const auto bytes = file_bytes(path);
  EXPECT_THROW(probe_pats_image(path, bytes.data(), 0), InputError);
  const std::string text = "interval_id,speaker\n";
  try {
    probe_pats_image(path, text.data(), text.size());
    ADD_FAILURE() << "a CSV file probed as HDF5";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.problem()).find("not an HDF5 file"), std::string::npos) << e.problem();
  }
  // A truncated image: either it does not open, or the keys whose bytes are cut off do not read.
  try {
    const auto facts = probe_pats_image(path, bytes.data(), bytes.size() / 3);
    EXPECT_FALSE(facts.unreadable.empty() && facts.attributes_problem.empty());
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.problem()).find("truncated"), std::string::npos) << e.problem();
  }
}

TEST(PatsImageProbe, AKeyOfTheWrongRankIsUnreadableWithReadPatsIntervalsMessage) {
  testing::TempDir dir;
  const auto path = (dir / "rank.h5").string();
  auto iv = testing::make_pats_interval(100, 8);
  iv.text_w2v.reset();
  write_pats_interval(path, iv);
  {
    H5::H5File file(path, H5F_ACC_RDWR);
    const hsize_t dims[1] = {100};
    std::vector<double> w2v(100, 0.5);
    file.createDataSet(pats_key::kTextW2v, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, dims))
        .write(w2v.data(), H5::PredType::NATIVE_DOUBLE);
  }
  const auto facts = probe(path);
  ASSERT_EQ(facts.unreadable.size(), 1u);
  EXPECT_EQ(facts.unreadable[0].first, pats_key::kTextW2v);
  EXPECT_FALSE(facts.datasets.count(pats_key::kTextW2v));
  try {
    read_pats_interval(path, {pats_key::kTextW2v});
    ADD_FAILURE() << "read_pats_interval read a 1-D text/w2v";
  } catch (const InputError& e) {
    EXPECT_EQ(facts.unreadable[0].second, e.problem());
  }
}

// Replaces the 1-D `key` by a float64 dataset holding `values` (what h5py writes for a float array).
void rewrite_as_doubles(const std::string& path, const std::string& key, const std::vector<double>& values) {
  H5::H5File file(path, H5F_ACC_RDWR);
  ASSERT_GE(H5Ldelete(file.getId(), key.c_str(), H5P_DEFAULT), 0);
  const hsize_t dims[1] = {values.size()};
  file.createDataSet(key, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, dims))
      .write(values.data(), H5::PredType::NATIVE_DOUBLE);
}

// HDF5 converts a float to int64 without a word: a fraction cut off, NaN, infinities and values
// beyond int64 turned into 0 or its bounds; it clamps unsigned 64-bit values above int64's largest.
// Both read paths refuse such a key instead, and read whole numbers stored as floating point exactly.
TEST(PatsImageProbe, AnIntegerKeyStoredAsFloatsMustHoldWholeNumbersInt64Holds) {
  testing::TempDir dir;
  const auto path = (dir / "float_tokens.h5").string();
  const auto iv = testing::make_pats_interval(100, 10);
  write_pats_interval(path, iv);
  ASSERT_TRUE(iv.text_tokens && iv.silence);
  std::vector<double> silence(iv.silence->begin(), iv.silence->end());
  silence[0] = -0x1p63;  // int64's lowest, a whole number it holds
  rewrite_as_doubles(path, pats_key::kSilence, silence);

  const auto expected_tokens = [&](double bad_at_3, double bad_at_5) {
    std::vector<double> tokens(iv.text_tokens->begin(), iv.text_tokens->end());
    tokens[3] = bad_at_3;
    tokens[5] = bad_at_5;
    rewrite_as_doubles(path, pats_key::kTextTokens, tokens);
    const auto facts = probe(path);
    EXPECT_EQ(facts.datasets.count(pats_key::kTextTokens), 0u);
    EXPECT_EQ(facts.datasets.count(pats_key::kSilence), 1u);
    EXPECT_FALSE(facts.datasets.at(pats_key::kSilence).in_place);
    EXPECT_EQ(read_pats_interval(path, {pats_key::kSilence}).silence->front(), std::numeric_limits<std::int64_t>::min());
    std::string full_read;
    try {
      read_pats_interval(path);
      ADD_FAILURE() << "read_pats_interval read text/tokens with " << bad_at_3 << " and " << bad_at_5;
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), path);
      full_read = e.problem();
    }
    EXPECT_EQ(facts.unreadable.size(), 1u);
    for (const auto& [key, problem] : facts.unreadable) {
      EXPECT_EQ(key, pats_key::kTextTokens);
      EXPECT_EQ(problem, full_read);
    }
    // Left out where the reader may leave it out, with the same problem; the rest read.
    std::vector<std::pair<std::string, std::string>> left_out;
    const auto rest = read_pats_interval_leaving_out(path, {pats_key::kTextTokens}, left_out);
    EXPECT_EQ(left_out, (std::vector<std::pair<std::string, std::string>>{{pats_key::kTextTokens, full_read}}));
    EXPECT_FALSE(rest.text_tokens.has_value());
    EXPECT_TRUE(rest.silence.has_value() && rest.pose_data.has_value());
    left_out.clear();
    EXPECT_THROW(read_pats_interval_leaving_out(path, {pats_key::kTextW2v}, left_out), InputError);
    return full_read;
  };
  EXPECT_EQ(expected_tokens(std::numeric_limits<double>::quiet_NaN(), 2.5),
            "text/tokens is stored as floating point and has 2 values that are not whole numbers within int64's "
            "range (first at row 3: nan); an integer key holds whole numbers only");
  const std::string beyond = expected_tokens(7, 0x1p63);
  EXPECT_NE(beyond.find("has 1 value that is not a whole number within int64's range (first at row 5: 9223372036854775808)"),
            std::string::npos)
      << beyond;
  EXPECT_NE(expected_tokens(-std::numeric_limits<double>::infinity(), 1e39).find("2 values", 0), std::string::npos);

  // Unsigned 64-bit integers above int64's largest, which HDF5 would clamp to it.
  {
    H5::H5File file(path, H5F_ACC_RDWR);
    ASSERT_GE(H5Ldelete(file.getId(), pats_key::kTextTokens, H5P_DEFAULT), 0);
    std::vector<std::uint64_t> tokens(iv.text_tokens->begin(), iv.text_tokens->end());
    tokens[4] = std::uint64_t{1} << 63;
    const hsize_t dims[1] = {tokens.size()};
    file.createDataSet(pats_key::kTextTokens, H5::PredType::NATIVE_UINT64, H5::DataSpace(1, dims))
        .write(tokens.data(), H5::PredType::NATIVE_UINT64);
  }
  const auto unsigned_facts = probe(path);
  ASSERT_EQ(unsigned_facts.unreadable.size(), 1u);
  EXPECT_EQ(unsigned_facts.unreadable[0].second,
            "text/tokens is stored as unsigned 64-bit integers and has 1 value beyond int64's range (first at row 4: "
            "9223372036854775808)");
  EXPECT_THROW(read_pats_interval(path), InputError);

  // The same keys holding whole numbers read back exactly.
  rewrite_as_doubles(path, pats_key::kTextTokens, std::vector<double>(iv.text_tokens->begin(), iv.text_tokens->end()));
  EXPECT_TRUE(probe(path).unreadable.empty());
  EXPECT_EQ(*read_pats_interval(path).text_tokens, *iv.text_tokens);
}

// Found by fuzz/pats_image_fuzz.cpp: a damaged dataspace header claimed rows far beyond the file's
// size, and the probe (then the reader) allocated all of it before HDF5 failed to read it
// (libFuzzer: out-of-memory, malloc(3489662592)). A dataset never written is the same case made on
// purpose: its shape is backed by no bytes at all.
TEST(PatsImageProbe, AShapeTheFileCannotHoldIsUnreadableBeforeAnythingIsAllocated) {
  testing::TempDir dir;
  const auto path = (dir / "huge.h5").string();
  auto iv = testing::make_pats_interval(100, 9);
  iv.pose_confidence.reset();
  write_pats_interval(path, iv);
  {
    H5::H5File file(path, H5F_ACC_RDWR);
    const hsize_t dims[2] = {hsize_t{1} << 28, kPatsPoseColumns};  // 223 GB of doubles, never written
    file.createDataSet(pats_key::kPoseConfidence, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, dims));
  }
  const auto bytes = file_bytes(path);
  ASSERT_LT(bytes.size(), 1u << 20);
  const auto facts = probe_pats_image(path, bytes.data(), bytes.size());
  ASSERT_EQ(facts.unreadable.size(), 1u);
  EXPECT_EQ(facts.unreadable[0].first, pats_key::kPoseConfidence);
  EXPECT_NE(facts.unreadable[0].second.find("(268435456, 104)"), std::string::npos) << facts.unreadable[0].second;
  EXPECT_NE(facts.unreadable[0].second.find("truncated or damaged"), std::string::npos) << facts.unreadable[0].second;
  EXPECT_TRUE(facts.datasets.count(pats_key::kPoseData));
  try {
    read_pats_interval_image(path, bytes.data(), bytes.size());
    ADD_FAILURE() << "read_pats_interval_image read a dataset larger than its file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problem(), facts.unreadable[0].second);
  }
  try {
    read_pats_interval(path);
    ADD_FAILURE() << "read_pats_interval read a dataset larger than its file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(e.problem().find("truncated or damaged"), std::string::npos) << e.problem();
  }
  // The keys that are what they claim still read.
  EXPECT_EQ(read_pats_interval(path, {pats_key::kPoseData}).pose_data->rows, 100u);
}

}  // namespace
}  // namespace zsm
