#pragma once
// Reading MATLAB v5 fixtures (librosa's test data) with libmatio, for the media tests.
#include <matio.h>

#include <complex>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace zsm::testing {

class MatFile {
 public:
  explicit MatFile(const std::string& path) : path_(path), mat_(Mat_Open(path.c_str(), MAT_ACC_RDONLY)) {
    if (mat_ == nullptr) throw std::runtime_error("cannot open " + path);
  }
  ~MatFile() { Mat_Close(mat_); }
  MatFile(const MatFile&) = delete;
  MatFile& operator=(const MatFile&) = delete;

  // A real numeric variable as doubles in column-major order, with its dimensions.
  std::vector<double> real(const std::string& name, std::size_t* rows = nullptr, std::size_t* cols = nullptr) const {
    auto var = read(name);
    if (var->isComplex) throw std::runtime_error(name + " is complex in " + path_);
    const std::size_t n = count(var.get());
    fill_dims(var.get(), rows, cols);
    std::vector<double> out(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = element(var.get(), var->data, i);
    return out;
  }

  double scalar(const std::string& name) const {
    const auto v = real(name);
    if (v.empty()) throw std::runtime_error(name + " is empty in " + path_);
    return v[0];
  }

  bool is_empty(const std::string& name) const { return count(read(name).get()) == 0; }

  std::vector<std::complex<double>> complex(const std::string& name, std::size_t* rows, std::size_t* cols) const {
    auto var = read(name);
    const std::size_t n = count(var.get());
    fill_dims(var.get(), rows, cols);
    std::vector<std::complex<double>> out(n);
    if (!var->isComplex) {
      for (std::size_t i = 0; i < n; ++i) out[i] = element(var.get(), var->data, i);
      return out;
    }
    const auto* split = static_cast<const mat_complex_split_t*>(var->data);
    for (std::size_t i = 0; i < n; ++i) out[i] = {element(var.get(), split->Re, i), element(var.get(), split->Im, i)};
    return out;
  }

  std::string text(const std::string& name) const {
    auto var = read(name);
    if (var->class_type != MAT_C_CHAR) throw std::runtime_error(name + " is not text in " + path_);
    const std::size_t n = count(var.get());
    std::string s;
    if (var->data_type == MAT_T_UINT8 || var->data_type == MAT_T_UTF8) {
      s.assign(static_cast<const char*>(var->data), n);
    } else {
      for (std::size_t i = 0; i < n; ++i) s += static_cast<char>(static_cast<const std::uint16_t*>(var->data)[i]);
    }
    return s;
  }

 private:
  struct VarDeleter {
    void operator()(matvar_t* v) const { Mat_VarFree(v); }
  };
  using VarPtr = std::unique_ptr<matvar_t, VarDeleter>;

  VarPtr read(const std::string& name) const {
    Mat_Rewind(mat_);
    VarPtr v(Mat_VarRead(mat_, name.c_str()));
    if (!v) throw std::runtime_error("no variable " + name + " in " + path_);
    return v;
  }
  static std::size_t count(const matvar_t* v) {
    std::size_t n = 1;
    for (int d = 0; d < v->rank; ++d) n *= v->dims[d];
    return n;
  }
  static void fill_dims(const matvar_t* v, std::size_t* rows, std::size_t* cols) {
    if (rows) *rows = v->rank > 0 ? v->dims[0] : 1;
    if (cols) *cols = v->rank > 1 ? v->dims[1] : 1;
  }
  static double element(const matvar_t* v, const void* data, std::size_t i) {
    switch (v->data_type) {
      case MAT_T_DOUBLE: return static_cast<const double*>(data)[i];
      case MAT_T_SINGLE: return static_cast<const float*>(data)[i];
      case MAT_T_INT8: return static_cast<const std::int8_t*>(data)[i];
      case MAT_T_UINT8: return static_cast<const std::uint8_t*>(data)[i];
      case MAT_T_INT16: return static_cast<const std::int16_t*>(data)[i];
      case MAT_T_UINT16: return static_cast<const std::uint16_t*>(data)[i];
      case MAT_T_INT32: return static_cast<const std::int32_t*>(data)[i];
      case MAT_T_UINT32: return static_cast<const std::uint32_t*>(data)[i];
      case MAT_T_INT64: return static_cast<double>(static_cast<const std::int64_t*>(data)[i]);
      case MAT_T_UINT64: return static_cast<double>(static_cast<const std::uint64_t*>(data)[i]);
      default: throw std::runtime_error("unsupported MAT data type");
    }
  }

  std::string path_;
  mat_t* mat_;
};

}  // namespace zsm::testing
