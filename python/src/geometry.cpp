// dqmotion Python bindings: geometry (quaternions, dual quaternions, Euler angles, pose distance).
// Every function here takes N rows (the package's wrappers add single values and leading
// dimensions) and checks shapes and finiteness: a bad row is std::invalid_argument naming it.
#include "common.hpp"
#include "dqm/geometry/geometry.hpp"

namespace dqm::py_bind {
namespace {

Mat3 mat3At(const double* p) {
  Mat3 R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = p[3 * r + c];  // row-major, as NumPy's R[i, j]
  return R;
}
void putMat(double* p, const Eigen::MatrixXd& M) {
  for (Eigen::Index r = 0; r < M.rows(); ++r)
    for (Eigen::Index c = 0; c < M.cols(); ++c) p[r * M.cols() + c] = M(r, c);
}
Quaternion quatAt(const double* p) { return {p[0], p[1], p[2], p[3]}; }
void putDq(double* p, const DualQuaternion& q) {
  for (int j = 0; j < 8; ++j) p[j] = q[j];
}
void putQuat(double* p, const Quaternion& q) {
  p[0] = q.x;
  p[1] = q.y;
  p[2] = q.z;
  p[3] = q.w;
}
using Sz = py::ssize_t;
Sz ss(std::size_t n) { return static_cast<Sz>(n); }

/// The number of rows of two inputs that broadcast: equal, or one of them 1.
std::size_t pairRows(std::size_t a, std::size_t b, const char* what) {
  if (a == b || b == 1) return a;
  if (a == 1) return b;
  throw std::invalid_argument(std::string(what) + ": " + std::to_string(a) + " and " + std::to_string(b) +
                              " rows do not match (equal, or one of them 1)");
}

/// |Q| ~ 0 in row k of `what`: DegeneratePose (it has no rotation, translation or unit form).
void checkNotDegenerate(const Quaternion& real, std::size_t k, const char* what, const char* q) {
  if (real.norm2() <= kDegenerateNorm2)
    throw DegeneratePose(std::string(what) + ": row " + std::to_string(k) + " has |" + q + "| ~ 0 (degenerate pose)");
}

/// Quaternions, rotation matrices, axis-angle and Euler angles.
void bindRotations(py::module_& m) {
  m.def("quat_from_matrix", [](const DArray& R) {
    const std::size_t n = rows(R, {3, 3}, "rotation matrices");
    checkFiniteRows(R, "rotation matrices");
    auto out = newArray({ss(n), 4});
    for (std::size_t k = 0; k < n; ++k) {
      const Mat3 M = mat3At(R.data() + 9 * k);
      if (!isRotation(M, 1e-6))  // orthonormality to ~1e-6 (a float32 matrix passes)
        throw std::invalid_argument("rotation matrices: row " + std::to_string(k) +
                                    " is not a rotation (orthonormal, det +1, to 1e-6)");
      putQuat(out.mutable_data() + 4 * k, quatFromMatrix(M));  // Shepperd 1978
    }
    return out;
  });
  m.def("quat_to_matrix", [](const DArray& q) {
    const std::size_t n = rows(q, {4}, "quaternions");
    checkFiniteRows(q, "quaternions");
    auto out = newArray({ss(n), 3, 3});
    for (std::size_t k = 0; k < n; ++k) putMat(out.mutable_data() + 9 * k, rotationMatrix(quatAt(q.data() + 4 * k)));
    return out;
  });
  m.def("quat_from_axis_angle", [](const DArray& axis, const DArray& angle) {
    const std::size_t na = rows(axis, {3}, "axes"), nt = rows(angle, {}, "angles");
    checkFiniteRows(axis, "axes");
    checkFiniteRows(angle, "angles");
    const std::size_t n = pairRows(na, nt, "axes and angles");
    auto out = newArray({ss(n), 4});
    for (std::size_t k = 0; k < n; ++k) {
      const double* a = axis.data() + 3 * (na == 1 ? 0 : k);
      putQuat(out.mutable_data() + 4 * k,
              quatFromAxisAngle(Vec3(a[0], a[1], a[2]), angle.data()[nt == 1 ? 0 : k]));  // math (4.6)
    }
    return out;
  });
  m.def("quat_to_axis_angle", [](const DArray& q) {
    const std::size_t n = rows(q, {4}, "quaternions");
    checkFiniteRows(q, "quaternions");
    auto axes = newArray({ss(n), 3});
    auto angles = newArray({ss(n)});
    for (std::size_t k = 0; k < n; ++k) {
      const Quaternion r = quatAt(q.data() + 4 * k);
      checkNotDegenerate(r, k, "quaternions", "q");
      const AxisAngle aa = axisAngle(r);
      for (int j = 0; j < 3; ++j) axes.mutable_data()[3 * k + static_cast<std::size_t>(j)] = aa.axis[j];
      angles.mutable_data()[k] = aa.angle;
    }
    return py::make_tuple(axes, angles);
  });
  m.def("euler_to_matrix", [](const DArray& e) {
    const std::size_t n = rows(e, {3}, "Euler angles");
    checkFiniteRows(e, "Euler angles");
    auto out = newArray({ss(n), 3, 3});
    for (std::size_t k = 0; k < n; ++k) {
      const double* p = e.data() + 3 * k;
      putMat(out.mutable_data() + 9 * k, matrixFromEulerXYZ(Vec3(p[0], p[1], p[2])));  // R = Rz Ry Rx
    }
    return out;
  });
  m.def("matrix_to_euler", [](const DArray& R) {
    const std::size_t n = rows(R, {3, 3}, "rotation matrices");
    checkFiniteRows(R, "rotation matrices");
    auto out = newArray({ss(n), 3});
    for (std::size_t k = 0; k < n; ++k) {
      const Mat3 M = mat3At(R.data() + 9 * k);
      if (!isRotation(M, 1e-6))
        throw std::invalid_argument("rotation matrices: row " + std::to_string(k) + " is not a rotation");
      const Vec3 a = eulerXYZFromMatrix(M);
      for (int j = 0; j < 3; ++j) out.mutable_data()[3 * k + static_cast<std::size_t>(j)] = a[j];
    }
    return out;
  });
}

/// Dual quaternions: from and to matrices, rotation and translation, products, signs, distance.
void bindDualQuaternions(py::module_& m) {
  m.def("dq_from_matrix", [](const DArray& M) {
    const std::size_t n = rows(M, {4, 4}, "4x4 matrices");
    checkFiniteRows(M, "4x4 matrices");
    auto out = newArray({ss(n), 8});
    for (std::size_t k = 0; k < n; ++k) {
      const double* p = M.data() + 16 * k;
      Mat4 T;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) T(r, c) = p[4 * r + c];
      if (T(3, 0) != 0 || T(3, 1) != 0 || T(3, 2) != 0 || T(3, 3) != 1)
        throw std::invalid_argument("4x4 matrices: row " + std::to_string(k) + "'s bottom row is not (0, 0, 0, 1)");
      const RigidTransform rt = RigidTransform::fromMatrix(T);
      if (!isRotation(rt.R, 1e-6))
        throw std::invalid_argument("4x4 matrices: row " + std::to_string(k) + "'s 3x3 block is not a rotation");
      putDq(out.mutable_data() + 8 * k, dualQuatFromRigid(rt));  // math (2.7)
    }
    return out;
  });
  m.def("dq_to_matrix", [](const DArray& q) {
    const auto poses = posesOf(q, "poses");
    auto out = newArray({ss(poses.size()), 4, 4});
    for (std::size_t k = 0; k < poses.size(); ++k)
      putMat(out.mutable_data() + 16 * k, rigidFromDualQuat(poses[k]).matrix());  // math (2.13), (2.8)
    return out;
  });
  m.def("dq_from_quat_translation", [](const DArray& q, const DArray& d) {
    const std::size_t nq = rows(q, {4}, "quaternions"), nd = rows(d, {3}, "translations");
    checkFiniteRows(q, "quaternions");
    checkFiniteRows(d, "translations");
    const std::size_t n = pairRows(nq, nd, "quaternions and translations");
    auto out = newArray({ss(n), 8});
    for (std::size_t k = 0; k < n; ++k) {
      const double* t = d.data() + 3 * (nd == 1 ? 0 : k);
      const Quaternion r = quatAt(q.data() + 4 * (nq == 1 ? 0 : k));
      checkNotDegenerate(r, k, "quaternions", "q");
      putDq(out.mutable_data() + 8 * k, dualQuatFromRotationTranslation(r, Vec3(t[0], t[1], t[2])));  // math (2.7)
    }
    return out;
  });
  m.def("dq_translation", [](const DArray& q) {
    const auto poses = posesOf(q, "poses");
    auto out = newArray({ss(poses.size()), 3});
    for (std::size_t k = 0; k < poses.size(); ++k) {
      checkNotDegenerate(poses[k].real, k, "poses", "Q");
      const Vec3 d = translation(poses[k]);  // math (2.8)
      for (int j = 0; j < 3; ++j) out.mutable_data()[3 * k + static_cast<std::size_t>(j)] = d[j];
    }
    return out;
  });
  m.def("dq_rotation", [](const DArray& q) {
    const auto poses = posesOf(q, "poses");
    auto out = newArray({ss(poses.size()), 4});
    for (std::size_t k = 0; k < poses.size(); ++k) {
      checkNotDegenerate(poses[k].real, k, "poses", "Q");
      putQuat(out.mutable_data() + 4 * k, poses[k].real.normalized());
    }
    return out;
  });
  m.def("dq_normalize", [](const DArray& q) {
    auto poses = posesOf(q, "poses");
    for (std::size_t k = 0; k < poses.size(); ++k) {
      checkNotDegenerate(poses[k].real, k, "poses", "Q");
      poses[k] = poses[k].normalized();
    }
    return posesArray(poses);
  });
  m.def("dq_multiply", [](const DArray& a, const DArray& b) {
    const auto pa = posesOf(a, "first poses"), pb = posesOf(b, "second poses");
    const std::size_t n = pairRows(pa.size(), pb.size(), "poses");
    std::vector<DualQuaternion> out(n);
    for (std::size_t k = 0; k < n; ++k) out[k] = pa[pa.size() == 1 ? 0 : k] * pb[pb.size() == 1 ? 0 : k];
    return posesArray(out);
  });
  m.def("align_signs", [](const DArray& q) {
    auto poses = posesOf(q, "poses");
    alignSigns(poses);  // design §3
    return posesArray(poses);
  });
  m.def("pose_distance", [](const DArray& a, const DArray& b, double radius) {
    const auto pa = posesOf(a, "first poses"), pb = posesOf(b, "second poses");
    const std::size_t n = pairRows(pa.size(), pb.size(), "poses");
    if (!(radius > 0) || !std::isfinite(radius)) throw std::invalid_argument("radius must be > 0");
    auto out = newArray({ss(n)});
    for (std::size_t k = 0; k < n; ++k)
      out.mutable_data()[k] = poseDistance(pa[pa.size() == 1 ? 0 : k], pb[pb.size() == 1 ? 0 : k], radius);  // math (3.4)-(3.7)
    return out;
  });
  m.attr("SEED_DISTANCE_RADIUS") = kSeedDistanceRadius;
  m.attr("BODY_DISTANCE_RADIUS") = kBodyDistanceRadius;
}

}  // namespace

void bindGeometry(py::module_& m) {
  bindRotations(m);
  bindDualQuaternions(m);
}

}  // namespace dqm::py_bind
