// dqmotion Python bindings: shared helpers (NumPy <-> the C++ types).
//
// STORAGE ORDER (as the C++, design §3): a quaternion is 4 numbers (x, y, z, w), scalar LAST; a pose
// (dual quaternion) is 8 numbers (Q1, Q2, Q3, Q4, Q0_1, Q0_2, Q0_3, Q0_4): the real part then the
// dual part, each scalar last. Arrays of poses are N x 8, C order, float64. A pose row of NaN is
// "no pose" (a gap) where a function says it accepts gaps.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "dqm/geometry/dual_quaternion.hpp"

namespace dqm::py_bind {

namespace py = pybind11;
/// Any array-like of numbers, converted to C-ordered float64 (a copy only when needed).
using DArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

inline std::string shapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// Checks a is (N, tail...) and returns N; std::invalid_argument naming `what` otherwise.
inline std::size_t rows(const DArray& a, std::initializer_list<py::ssize_t> tail, const std::string& what) {
  bool ok = a.ndim() == static_cast<py::ssize_t>(tail.size()) + 1;
  py::ssize_t i = 1;
  for (py::ssize_t t : tail) {
    if (!ok) break;
    ok = a.shape(i++) == t;
  }
  if (!ok) {
    std::string want = "(N";
    for (py::ssize_t t : tail) want += ", " + std::to_string(t);
    want += tail.size() ? ")" : ",)";
    throw std::invalid_argument(what + ": expected an array of shape " + want + ", got " + shapeText(a));
  }
  return static_cast<std::size_t>(a.shape(0));
}

/// Row k of a (N, ...) array is all finite; std::invalid_argument naming it otherwise.
inline void checkFiniteRows(const DArray& a, const std::string& what) {
  const std::size_t n = a.ndim() ? static_cast<std::size_t>(a.shape(0)) : 0;
  const std::size_t per = n ? static_cast<std::size_t>(a.size()) / n : 0;
  const double* p = a.data();
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = 0; j < per; ++j)
      if (!std::isfinite(p[k * per + j]))
        throw std::invalid_argument(what + ": row " + std::to_string(k) + " is not finite (NaN or inf)");
}

/// N x 8 -> poses (every row finite, else std::invalid_argument).
inline std::vector<DualQuaternion> posesOf(const DArray& a, const std::string& what) {
  const std::size_t n = rows(a, {8}, what);
  checkFiniteRows(a, what);
  std::vector<DualQuaternion> out(n);
  const double* p = a.data();
  for (std::size_t k = 0; k < n; ++k)
    for (int j = 0; j < 8; ++j) out[k][j] = p[k * 8 + static_cast<std::size_t>(j)];
  return out;
}

/// N x 8 -> poses where an all-NaN row is a gap (nullopt); a partly NaN or inf row is an error.
inline std::vector<std::optional<DualQuaternion>> optionalPosesOf(const DArray& a, const std::string& what) {
  const std::size_t n = rows(a, {8}, what);
  std::vector<std::optional<DualQuaternion>> out(n);
  const double* p = a.data();
  for (std::size_t k = 0; k < n; ++k) {
    int nans = 0, finite = 0;
    for (int j = 0; j < 8; ++j) {
      const double v = p[k * 8 + static_cast<std::size_t>(j)];
      nans += std::isnan(v) ? 1 : 0;
      finite += std::isfinite(v) ? 1 : 0;
    }
    if (nans == 8) continue;
    if (finite != 8)
      throw std::invalid_argument(what + ": row " + std::to_string(k) +
                                  " is partly NaN or inf (a gap is a row of 8 NaN)");
    DualQuaternion q;
    for (int j = 0; j < 8; ++j) q[j] = p[k * 8 + static_cast<std::size_t>(j)];
    out[k] = q;
  }
  return out;
}

inline py::array_t<double> newArray(std::vector<py::ssize_t> shape) {
  return py::array_t<double>(std::move(shape));
}

inline py::array_t<double> posesArray(std::span<const DualQuaternion> q) {
  auto a = newArray({static_cast<py::ssize_t>(q.size()), 8});
  double* p = a.mutable_data();
  for (std::size_t k = 0; k < q.size(); ++k)
    for (int j = 0; j < 8; ++j) p[k * 8 + static_cast<std::size_t>(j)] = q[k][j];
  return a;
}

inline py::array_t<double> optionalPosesArray(std::span<const std::optional<DualQuaternion>> q) {
  auto a = newArray({static_cast<py::ssize_t>(q.size()), 8});
  double* p = a.mutable_data();
  for (std::size_t k = 0; k < q.size(); ++k)
    for (int j = 0; j < 8; ++j) p[k * 8 + static_cast<std::size_t>(j)] = q[k] ? (*q[k])[j] : NAN;
  return a;
}

inline py::array_t<double> vectorArray(std::span<const double> v) {
  auto a = newArray({static_cast<py::ssize_t>(v.size())});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

inline std::vector<double> vectorOf(const DArray& a, const std::string& what) {
  const std::size_t n = rows(a, {}, what);
  return {a.data(), a.data() + n};
}

void bindGeometry(py::module_& m);
void bindMotion(py::module_& m);
void bindCapture(py::module_& m);
void bindIo(py::module_& m);
void bindTrack(py::module_& m);

}  // namespace dqm::py_bind
