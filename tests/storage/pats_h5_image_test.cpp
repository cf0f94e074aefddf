// read_pats_interval_image (added for ingest) against read_pats_interval on the same file.
#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "storage/pats_h5.h"
#include "tests/support/pats_corpus_writer.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

std::vector<char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(PatsH5Image, ReadsTheSameAsFromTheFile) {
  testing::TempDir dir;
  const auto path = (dir / "1.h5").string();
  auto written = testing::make_pats_interval(90, 3);
  written.text_bert.reset();
  write_pats_interval(path, written);
  const auto bytes = file_bytes(path);
  std::vector<std::string> missing_file, missing_image;
  const auto from_file = read_pats_interval(path, {}, &missing_file);
  const auto from_image = read_pats_interval_image(path, bytes.data(), bytes.size(), {}, &missing_image);
  EXPECT_EQ(missing_image, missing_file);
  EXPECT_NE(std::find(missing_image.begin(), missing_image.end(), "text/bert"), missing_image.end());
  ASSERT_TRUE(from_image.pose_normalize && from_image.log_mel_512 && from_image.text_tokens);
  EXPECT_EQ(from_image.pose_normalize->values, written.pose_normalize->values);
  EXPECT_EQ(from_image.log_mel_512->values, from_file.log_mel_512->values);
  EXPECT_EQ(*from_image.text_tokens, *written.text_tokens);
  EXPECT_EQ(from_image.attributes, from_file.attributes);
  // The same bytes opened twice at once (HDF5 must not mistake them for one open file).
  const auto again = read_pats_interval_image(path, bytes.data(), bytes.size());
  EXPECT_EQ(again.frames(), 90u);
}

// h5py writes a Python int or float attribute as a numeric scalar: it reads as decimal text, from
// the file and from its image; string attributes stay as they are. Arrays (numbers or strings)
// and empty attributes are left out: a list of 16 strings read as one string overran it.
TEST(PatsH5Image, RootAttributesWithOneValueAreReadArraysAndEmptyOnesLeftOut) {
  testing::TempDir dir;
  const auto path = (dir / "attrs.h5").string();
  auto written = testing::make_pats_interval(20, 1);
  written.attributes = {{"speaker", "x"}};
  write_pats_interval(path, written);
  {
    H5::H5File file(path, H5F_ACC_RDWR);
    H5::Group root = file.openGroup("/");
    const H5::DataSpace scalar(H5S_SCALAR);
    const std::int64_t negative = -42;
    const std::uint64_t seed = 15334551404853448ULL;
    const double rate = 0.1;
    root.createAttribute("offset", H5::PredType::STD_I64LE, scalar).write(H5::PredType::NATIVE_INT64, &negative);
    root.createAttribute("content_seed", H5::PredType::STD_U64LE, scalar).write(H5::PredType::NATIVE_UINT64, &seed);
    root.createAttribute("rate", H5::PredType::IEEE_F64LE, scalar).write(H5::PredType::NATIVE_DOUBLE, &rate);
    const hsize_t three = 3;
    const std::int32_t values[3] = {1, 2, 3};
    root.createAttribute("list", H5::PredType::STD_I32LE, H5::DataSpace(1, &three)).write(H5::PredType::NATIVE_INT32, values);
    // What h5py writes for f.attrs['names'] = ['j0', ..., 'j15'] (variable-length strings), for
    // h5py.Empty(h5py.string_dtype()), and for a one-element list.
    const H5::StrType vlen(H5::PredType::C_S1, H5T_VARIABLE);
    std::vector<std::string> names;
    for (int k = 0; k < 16; ++k) names.push_back(std::to_string(k).insert(0, 1, 'j'));
    std::vector<const char*> pointers;
    for (const auto& n : names) pointers.push_back(n.c_str());
    const hsize_t sixteen = 16, one = 1;
    root.createAttribute("names", vlen, H5::DataSpace(1, &sixteen)).write(vlen, pointers.data());
    root.createAttribute("empty", vlen, H5::DataSpace(H5S_NULL));
    const char* only = "solo";
    root.createAttribute("one", vlen, H5::DataSpace(1, &one)).write(vlen, &only);
  }
  const auto bytes = file_bytes(path);
  for (const auto& iv : {read_pats_interval(path), read_pats_interval_image(path, bytes.data(), bytes.size())}) {
    EXPECT_EQ(iv.attributes.at("speaker"), "x");
    EXPECT_EQ(iv.attributes.at("offset"), "-42");
    EXPECT_EQ(iv.attributes.at("content_seed"), "15334551404853448");
    EXPECT_EQ(std::stod(iv.attributes.at("rate")), 0.1);
    EXPECT_EQ(iv.attributes.count("list"), 0u);
    EXPECT_EQ(iv.attributes.count("names"), 0u);
    EXPECT_EQ(iv.attributes.count("empty"), 0u);
    EXPECT_EQ(iv.attributes.at("one"), "solo");
  }
}

// h5py-style files may be chunked, compressed or stored in another type: HDF5 reads those itself.
TEST(PatsH5Image, ChunkedCompressedAndConvertedDatasetsAreReadByHdf5) {
  testing::TempDir dir;
  const auto path = (dir / "chunked.h5").string();
  const std::size_t rows = 70;
  std::vector<float> pose(rows * kPatsPoseColumns);
  for (std::size_t i = 0; i < pose.size(); ++i) pose[i] = static_cast<float>(i % 977) * 0.5f;
  {
    H5::H5File file(path, H5F_ACC_TRUNC);
    file.createGroup("pose");
    const hsize_t dims[2] = {rows, static_cast<hsize_t>(kPatsPoseColumns)};
    const hsize_t chunk[2] = {16, static_cast<hsize_t>(kPatsPoseColumns)};
    H5::DSetCreatPropList props;
    props.setChunk(2, chunk);
    props.setDeflate(4);
    H5::DataSet ds = file.createDataSet("pose/data", H5::PredType::IEEE_F32BE, H5::DataSpace(2, dims), props);
    ds.write(pose.data(), H5::PredType::NATIVE_FLOAT);
  }
  const auto bytes = file_bytes(path);
  const auto from_image = read_pats_interval_image(path, bytes.data(), bytes.size());
  ASSERT_TRUE(from_image.pose_data);
  ASSERT_EQ(from_image.pose_data->values.size(), pose.size());
  for (std::size_t i = 0; i < pose.size(); ++i) ASSERT_EQ(from_image.pose_data->values[i], static_cast<double>(pose[i])) << i;
}

std::size_t identity_filter(unsigned, std::size_t, const unsigned[], std::size_t nbytes, std::size_t*, void**) { return nbytes; }

// A key that is there but is no dataset this library can read is named for what it is (h5py
// makes each of these in a line: a group, an ExternalLink, compression="lzf"), not as a file
// that "may be truncated".
TEST(PatsH5Image, AKeyThatDoesNotReadSaysWhatItIs) {
  testing::TempDir dir;
  const auto base = testing::make_pats_interval(90, 4);
  const auto variant = [&](const std::string& name, const std::function<void(H5::H5File&)>& edit) {
    const auto path = (dir / (name + ".h5")).string();
    auto iv = base;
    iv.pose_data.reset();
    write_pats_interval(path, iv);
    H5::H5File file(path, H5F_ACC_RDWR);
    edit(file);
    return path;
  };
  const auto group = variant("group", [](H5::H5File& f) { f.createGroup("pose/data"); });
  const auto external = variant("external", [](H5::H5File& f) {
    ASSERT_GE(H5Lcreate_external("other.h5", "/pose/data", f.getId(), "pose/data", H5P_DEFAULT, H5P_DEFAULT), 0);
  });
  const auto dangling = variant("dangling", [](H5::H5File& f) {
    ASSERT_GE(H5Lcreate_soft("/pose/old_data", f.getId(), "pose/data", H5P_DEFAULT, H5P_DEFAULT), 0);
  });
  // A filter this process knows while writing and no longer knows while reading, as LZF is to a
  // library built without it.
  const H5Z_filter_t kFilter = 305;
  const H5Z_class2_t filter_class = {H5Z_CLASS_T_VERS, kFilter, 1, 1, "zsm-test-identity", nullptr, nullptr, identity_filter};
  ASSERT_GE(H5Zregister(&filter_class), 0);
  const auto filtered = variant("filtered", [&](H5::H5File& f) {
    const hsize_t dims[2] = {90, static_cast<hsize_t>(kPatsPoseColumns)}, chunk[2] = {30, static_cast<hsize_t>(kPatsPoseColumns)};
    H5::DSetCreatPropList props;
    props.setChunk(2, chunk);
    ASSERT_GE(H5Pset_filter(props.getId(), kFilter, H5Z_FLAG_MANDATORY, 0, nullptr), 0);
    f.createDataSet("pose/data", H5::PredType::IEEE_F64LE, H5::DataSpace(2, dims), props)
        .write(base.pose_data->values.data(), H5::PredType::NATIVE_DOUBLE);
  });
  ASSERT_GE(H5Zunregister(kFilter), 0);

  const std::vector<std::pair<std::string, std::string>> cases = {
      {group, "pose/data is a group, not a dataset"},
      {external, "pose/data is an external link to another file, which is not followed here: store the data in this file"},
      {dangling, "pose/data is a soft link to /pose/old_data, which is not in the file: store the data at pose/data"},
      {filtered, "pose/data is compressed with HDF5 filter 305 (zsm-test-identity), which this HDF5 library does not have: "
                 "rewrite it with gzip (h5py: compression=\"gzip\")"}};
  for (const auto& [path, problem] : cases) {
    const auto bytes = file_bytes(path);
    try {
      read_pats_interval_image(path, bytes.data(), bytes.size());
      ADD_FAILURE() << path << " read";
    } catch (const InputError& e) {
      EXPECT_EQ(e.problem(), problem) << path;
    }
    const PatsImageFacts facts = probe_pats_image(path, bytes.data(), bytes.size());
    ASSERT_EQ(facts.unreadable.size(), 1u) << path;
    EXPECT_EQ(facts.unreadable[0], (std::pair<std::string, std::string>{"pose/data", problem}));
  }
}

// Written to PATH.tmp and renamed: where the rename cannot happen (PATH is a folder), the error
// says so and no PATH.tmp is left behind.
TEST(PatsH5Image, AWriteOntoAFolderFailsAndLeavesNothing) {
  testing::TempDir dir;
  const auto path = dir / "out.h5";
  std::filesystem::create_directories(path);
  try {
    write_pats_interval(path.string(), testing::make_pats_interval(70, 1));
    FAIL() << "wrote over a folder";
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find("it is a folder; give a file name"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  EXPECT_TRUE(std::filesystem::is_directory(path));
}

// A bare file name (synthesize --out s1.h5) is written in the working directory: it has no folder
// to create.
TEST(PatsH5Image, ABareFileNameIsWrittenInTheWorkingDirectory) {
  testing::TempDir dir;
  const auto before = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  EXPECT_NO_THROW(write_pats_interval("bare.h5", testing::make_pats_interval(70, 1)));
  std::filesystem::current_path(before);
  EXPECT_EQ(read_pats_interval((dir / "bare.h5").string()).frames(), 70u);
}

TEST(PatsH5Image, TruncatedOrForeignBytesAreInputErrors) {
  testing::TempDir dir;
  const auto path = (dir / "1.h5").string();
  write_pats_interval(path, testing::make_pats_interval(90, 4));
  const auto bytes = file_bytes(path);
  EXPECT_THROW(read_pats_interval_image(path, bytes.data(), bytes.size() / 2), InputError);
  EXPECT_THROW(read_pats_interval_image(path, bytes.data(), 100), InputError);
  const std::string text = "this is a text file, not HDF5";
  try {
    read_pats_interval_image(path, text.data(), text.size());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not an HDF5 file"), std::string::npos);
  }
  EXPECT_THROW(read_pats_interval_image(path, bytes.data(), 0), InputError);
}

}  // namespace
}  // namespace zsm
