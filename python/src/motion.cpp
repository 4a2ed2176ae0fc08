// dqmotion Python bindings: motion design (design §4.1-4.6): screw, Bézier, B-spline approximation,
// global interpolation and least-squares fit through / near key poses, sampled to N x 8 arrays.
#include "common.hpp"
#include "dqm/motion/motion.hpp"

namespace dqm::py_bind {
namespace {

using motion::Motion;

py::dict infoDict(const motion::DesignInfo& i) {
  py::dict d;
  d["method"] = motion::toString(i.method);
  d["degree"] = i.degree;
  d["parametrization"] = motion::toString(i.param);
  d["keys"] = i.keys;
  d["controls"] = i.controls;
  d["degree_clamped"] = i.degree_clamped;
  d["uniform_knots_fallback"] = i.uniform_knots_fallback;
  d["growth"] = i.growth;
  d["fit_max_error"] = i.fit_max_error;
  d["notes"] = i.notes;
  return d;
}

std::vector<DualQuaternion> maybeNormalized(std::vector<DualQuaternion> q, bool normalized) {
  if (normalized)
    for (auto& p : q) p = p.normalized();  // DegeneratePose where the motion passes |Q| ~ 0
  return q;
}

}  // namespace

void bindMotion(py::module_& m) {
  py::class_<Motion>(m, "Motion")
      .def("sample",
           [](const Motion& mo, std::size_t n, bool normalized) {
             if (n < 1) throw std::invalid_argument("samples must be at least 1");
             return posesArray(maybeNormalized(mo.sample(n), normalized));
           },
           py::arg("n"), py::arg("normalized") = false)
      .def("evaluate",
           [](const Motion& mo, const DArray& u, bool normalized) {
             const auto us = vectorOf(u, "u");
             std::vector<DualQuaternion> q(us.size());
             mo.curve().evaluateMany(us, q);  // std::invalid_argument for u outside [0, 1]
             return posesArray(maybeNormalized(std::move(q), normalized));
           },
           py::arg("u"), py::arg("normalized") = false)
      .def("matrices",
           [](const Motion& mo, const DArray& u) {
             const auto us = vectorOf(u, "u");
             std::vector<DualQuaternion> q(us.size());
             mo.curve().evaluateMany(us, q);
             auto out = newArray({static_cast<py::ssize_t>(us.size()), 4, 4});
             for (std::size_t k = 0; k < q.size(); ++k) {
               const Mat4 M = rigidFromDualQuat(q[k]).matrix();  // math (2.13), (2.8)
               for (int r = 0; r < 4; ++r)
                 for (int c = 0; c < 4; ++c) out.mutable_data()[16 * k + static_cast<std::size_t>(4 * r + c)] = M(r, c);
             }
             return out;
           },
           py::arg("u"))
      .def_property_readonly("key_parameters", [](const Motion& mo) { return vectorArray(mo.keyParameters()); })
      .def_property_readonly("control_points", [](const Motion& mo) { return posesArray(mo.controlPoints()); })
      .def_property_readonly("knots", [](const Motion& mo) { return vectorArray(mo.knots()); })
      .def_property_readonly("degree", &Motion::degree)
      .def_property_readonly("info", [](const Motion& mo) { return infoDict(mo.info()); })
      .def_property_readonly("has_times", [](const Motion& mo) { return !mo.time().empty(); })
      .def("t_of_u",
           [](const Motion& mo, const DArray& u) {
             if (mo.time().empty()) throw std::invalid_argument("this motion was designed without times");
             auto us = vectorOf(u, "u");
             for (auto& x : us) x = mo.time().t(x);
             return vectorArray(us);
           })
      .def("u_of_t", [](const Motion& mo, const DArray& t) {
        if (mo.time().empty()) throw std::invalid_argument("this motion was designed without times");
        auto ts = vectorOf(t, "t");
        for (auto& x : ts) x = mo.time().u(x);
        return vectorArray(ts);
      });

  m.def(
      "design",
      [](const DArray& keys, const std::string& method, int degree, const std::string& param,
         std::size_t fit_controls, double fit_tolerance, double fit_smoothing, double radius, bool align_signs,
         bool clamp_degree, std::optional<DArray> times) {
        const auto k = posesOf(keys, "key poses");
        motion::MotionSpec spec;
        spec.method = motion::parseMethod(method);
        spec.degree = degree;
        spec.param = motion::parseParametrization(param);
        spec.fit_controls = fit_controls;
        spec.fit_tolerance = fit_tolerance;
        spec.fit_smoothing = fit_smoothing;
        spec.distance_radius = radius;
        spec.align_signs = align_signs;
        spec.clamp_degree = clamp_degree;
        if (degree < 0) throw std::invalid_argument("degree must be >= 0");
        if (!(fit_tolerance >= 0) || !(fit_smoothing >= 0))
          throw std::invalid_argument("fit_tolerance and fit_smoothing must be >= 0");
        Motion mo = motion::designMotion(k, spec);
        if (times) {
          const auto t = vectorOf(*times, "times");
          mo.setTimes(t);
        }
        return mo;
      },
      py::arg("keys"), py::arg("method") = "bspline", py::arg("degree") = 3, py::arg("param") = "uniform",
      py::arg("fit_controls") = 0, py::arg("fit_tolerance") = 0.0, py::arg("fit_smoothing") = 0.0,
      py::arg("radius") = kBodyDistanceRadius, py::arg("align_signs") = true, py::arg("clamp_degree") = false,
      py::arg("times") = py::none());
}

}  // namespace dqm::py_bind
