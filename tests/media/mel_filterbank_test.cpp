// Mel filter banks against librosa's own reference data (Dan Ellis' fft2melmx, the matrices
// librosa's test_filters.py compares librosa.filters.mel with), to np.allclose tolerance.
#include "media/mel_filterbank.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "tests/media/mat_file.h"
#include "tests/support/temp_dir.h"

namespace zsm {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> fixtures(const std::string& prefix) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(testing::fixtures_dir()) / "librosa")) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && e.path().extension() == ".mat") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// np.allclose(a, b): |a - b| <= atol + rtol * |b| with rtol 1e-5, atol 1e-8.
bool allclose(double a, double b) { return std::abs(a - b) <= 1e-8 + 1e-5 * std::abs(b); }

// Compares our bank with the fixture's wts (nfilts x nfft, only 1 + nfft / 2 columns meaningful,
// the rest zero, as librosa's test pads its output). Returns the number of mismatching cells.
int mismatches(const testing::MatFile& mat, const MelFilterbankParams& params, std::string* first_bad) {
  std::size_t rows = 0;
  std::size_t cols = 0;
  const std::vector<double> wts = mat.real("wts", &rows, &cols);
  const Array2D<float> ours = mel_filterbank(params);
  EXPECT_EQ(ours.rows, rows);
  EXPECT_EQ(ours.cols, static_cast<std::size_t>(params.n_fft / 2 + 1));
  EXPECT_EQ(cols, static_cast<std::size_t>(params.n_fft));
  int bad = 0;
  for (std::size_t i = 0; i < std::min(rows, ours.rows); ++i) {
    for (std::size_t j = 0; j < cols; ++j) {
      const double expected = wts[i + j * rows];  // column-major
      const double got = j < ours.cols ? static_cast<double>(ours.at(i, j)) : 0.0;
      if (!allclose(got, expected)) {
        if (bad++ == 0 && first_bad) {
          std::ostringstream msg;  // (not string operator+: GCC 12 warns falsely with -Wrestrict)
          msg << "[" << i << "," << j << "] ours " << got << " reference " << expected;
          *first_bad = msg.str();
        }
      }
    }
  }
  return bad;
}

MelFilterbankParams params_from(const testing::MatFile& mat) {
  MelFilterbankParams p;
  p.sample_rate = mat.scalar("sr");
  p.n_fft = static_cast<int>(mat.scalar("nfft"));
  p.n_mels = static_cast<int>(mat.scalar("nfilts"));
  p.fmin = mat.scalar("fmin");
  p.fmax = mat.scalar("fmax");
  p.htk = mat.scalar("htk") != 0.0;
  p.norm = MelNorm::kSlaney;
  return p;
}

TEST(MelFilterbank, MatchesAllLibrosaReferenceBanks) {
  const auto files = fixtures("feature-melfb-");
  // The fixtures hold 145 mel banks: 144 feature-melfb-NNN.mat here, feature-melfbnorm-002.mat below.
  ASSERT_EQ(files.size(), 144u) << "expected the 144 librosa feature-melfb-NNN.mat fixtures";
  int failed_files = 0;
  for (const auto& f : files) {
    SCOPED_TRACE(f.filename().string());
    testing::MatFile mat(f.string());
    const MelFilterbankParams p = params_from(mat);
    std::string first_bad;
    const int bad = mismatches(mat, p, &first_bad);
    if (bad != 0) {
      ++failed_files;
      ADD_FAILURE() << f.filename() << " (sr " << p.sample_rate << ", nfft " << p.n_fft << ", " << p.n_mels
                    << " mels, " << p.fmin << ".." << p.fmax << " Hz, htk " << p.htk << "): " << bad
                    << " cells differ; first " << first_bad;
    }
  }
  EXPECT_EQ(failed_files, 0);
}

TEST(MelFilterbank, MatchesLibrosaReferenceWithoutNormalisation) {
  const fs::path f = fs::path(testing::fixtures_dir()) / "librosa" / "feature-melfbnorm-002.mat";
  testing::MatFile mat(f.string());
  MelFilterbankParams p = params_from(mat);
  // librosa's test: an empty `norm` means norm=None.
  p.norm = mat.is_empty("norm") ? MelNorm::kNone : MelNorm::kSlaney;
  if (!mat.is_empty("norm")) {
    ASSERT_EQ(mat.scalar("norm"), 1.0) << "only Slaney (1) or no normalisation is supported";
  }
  std::string first_bad;
  EXPECT_EQ(mismatches(mat, p, &first_bad), 0) << first_bad;
}

// Slaney's scale is linear (200/3 Hz per mel) below 1 kHz = 15 mel (librosa's documented examples
// hz_to_mel(60) = 0.9, mel_to_hz(3) = 200); HTK's is 2595 log10(1 + f / 700), 1000 mel at 1 kHz.
TEST(MelScale, MatchesLibrosaDocumentedValues) {
  EXPECT_NEAR(hz_to_mel(60.0, false), 0.9, 1e-12);
  EXPECT_NEAR(mel_to_hz(3.0, false), 200.0, 1e-9);
  EXPECT_NEAR(hz_to_mel(1000.0, false), 15.0, 1e-12);
  EXPECT_NEAR(hz_to_mel(1000.0, true), 1000.0, 0.05);
  for (double hz : {0.0, 125.0, 999.0, 1000.0, 4000.0, 11025.0})
    for (bool htk : {false, true}) EXPECT_NEAR(mel_to_hz(hz_to_mel(hz, htk), htk), hz, 1e-9 * (1 + hz));
}

TEST(MelFilterbank, SparseApplicationEqualsDenseProduct) {
  MelFilterbankParams p;
  p.sample_rate = 16000;
  p.n_fft = 512;
  p.n_mels = 40;
  const Array2D<float> dense = mel_filterbank(p);
  Array2D<float> spectrum(3, dense.cols);
  for (std::size_t i = 0; i < spectrum.values.size(); ++i) spectrum.values[i] = static_cast<float>((i * 37) % 101) / 7.0f;
  const Array2D<float> out = apply_filterbank(spectrum, make_sparse(dense));
  ASSERT_EQ(out.rows, 3u);
  ASSERT_EQ(out.cols, 40u);
  for (std::size_t t = 0; t < 3; ++t)
    for (std::size_t m = 0; m < 40; ++m) {
      double acc = 0;
      for (std::size_t k = 0; k < dense.cols; ++k) acc += static_cast<double>(dense.at(m, k)) * spectrum.at(t, k);
      EXPECT_NEAR(out.at(t, m), acc, 1e-4 * (1 + std::abs(acc)));
    }
}

}  // namespace
}  // namespace zsm
