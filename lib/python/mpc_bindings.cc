// Copyright 2026 The spherecover Authors.
// Python bindings of spherecover::mpc (issue 5, docs/python.md): tubes,
// sphere worlds and navigation functions, systems and feedback laws defined
// in Python or C++, the robust cover MPC, simulation and the closed loop.
//
// Threads and the GIL. RobustCoverMpc plans from every cover centre on its
// own thread pool, so a system or law written in Python is called from C++
// worker threads. The rule that keeps this correct and deadlock-free:
//  1. every entry point that can reach such a callback (plan, simulate,
//     Lipschitz estimates, the controller and the closed loop) releases the
//     GIL before calling into C++ (py::gil_scoped_release), so the calling
//     thread holds no lock the workers need;
//  2. every callback takes the GIL itself (py::gil_scoped_acquire, which
//     also works on threads Python has never seen, and nests on a thread
//     that already holds it) for exactly the duration of the Python call;
//  3. the Python objects captured by the library's std::functions are held
//     through PyRef (conversions.h), so copying those functions on a worker
//     thread touches no Python reference count.
// Python callbacks therefore run one at a time: a Python system gains no
// parallelism from the pool (docs/python.md measures the cost). An
// exception raised in a callback propagates as py::error_already_set
// through the pool (which rethrows the first one on the calling thread) and
// reaches Python unchanged.
//
// A NominalPolicy subclassed in Python (PyNominalPolicy below) follows the
// same rule: its overrides run on the controller's workers, each under the
// GIL it takes itself, and a plan it returns is checked against the system
// and the request before C++ uses it, so a malformed plan is an
// InvalidArgumentError naming the field, not undefined behaviour in the
// integrator. An OcpPolicy solve releases the GIL: only the system's and
// the options' Python callbacks take it.
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "conversions.h"
#include "spherecover/core/error.h"
#include "spherecover/core/thread_pool.h"
#include "spherecover/mpc/closed_loop.h"
#include "spherecover/mpc/lipschitz.h"
#include "spherecover/mpc/ocp.h"
#include "spherecover/mpc/policy.h"
#include "spherecover/mpc/region.h"
#include "spherecover/mpc/robust_cover_mpc.h"
#include "spherecover/mpc/simulation.h"
#include "spherecover/mpc/sphere_world.h"
#include "spherecover/mpc/system.h"
#include "spherecover/mpc/tube.h"

namespace spherecover::python {
namespace {

using namespace spherecover::mpc;

// ---------------------------------------------------------------------------
// Python callables as DifferentiableMaps.

// A Python function R^in -> R^out. With split >= 0 it is called as
// value(z[:split], z[split:]) (a system's f(x, u)), else as value(z). The
// Jacobian callable (optional) returns the out x in matrix, or with split
// the pair (A, B) = (d/dx, d/du). Without one, central finite differences
// in the binding (2 in calls of value per Jacobian, step cbrt(machine eps)
// max(1, |z_i|), error O(h^2)) stand in.
struct PyFunction {
  std::shared_ptr<PyRef> value;
  std::shared_ptr<PyRef> jacobian;  // null: finite differences
  int in_dim = 0;
  int out_dim = 0;
  int split = -1;
  std::string what;  // "system f(x, u)", "feedback law k(x)", for messages
};

py::object CallValue(const PyFunction& f, const double* in) {
  if (f.split < 0)
    return f.value->obj(ToNumpy(Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(in, f.in_dim))));
  const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(in, f.split);
  const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(in + f.split, f.in_dim - f.split);
  return f.value->obj(ToNumpy(x), ToNumpy(u));
}

void ReadValue(const PyFunction& f, const py::object& r, double* out) {
  const Eigen::VectorXd v = ToVector(r, f.what + " (returned value)", f.out_dim, /*finite=*/false);
  std::copy(v.data(), v.data() + f.out_dim, out);
}

void EvalPython(const PyFunction& f, const double* in, double* out, double* jac) {
  py::gil_scoped_acquire gil;
  ReadValue(f, CallValue(f, in), out);
  if (jac == nullptr) return;
  Eigen::Map<Eigen::MatrixXd> J(jac, f.out_dim, f.in_dim);
  if (f.jacobian) {
    if (f.split < 0) {
      J = ToMatrix(f.jacobian->obj(
                       ToNumpy(Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(in, f.in_dim)))),
                   f.what + " jacobian", f.out_dim, f.in_dim, false);
      return;
    }
    const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(in, f.split);
    const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(in + f.split, f.in_dim - f.split);
    py::object r = f.jacobian->obj(ToNumpy(x), ToNumpy(u));
    if (!(py::isinstance<py::tuple>(r) || py::isinstance<py::list>(r)) || py::len(r) != 2)
      throw InvalidArgumentError(f.what + " jacobian: must return a pair (A, B) = (df/dx, df/du)");
    py::sequence ab = py::reinterpret_borrow<py::sequence>(r);
    J.leftCols(f.split) = ToMatrix(ab[0], f.what + " jacobian A", f.out_dim, f.split, false);
    const int m = f.in_dim - f.split;
    if (m > 0) J.rightCols(m) = ToMatrix(ab[1], f.what + " jacobian B", f.out_dim, m, false);
    return;
  }
  // Central differences.
  const double kStep = std::cbrt(std::numeric_limits<double>::epsilon());
  Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(in, f.in_dim);
  Eigen::VectorXd plus(f.out_dim), minus(f.out_dim);
  for (int i = 0; i < f.in_dim; ++i) {
    const double zi = z[i];
    const double h = kStep * std::max(1.0, std::abs(zi));
    z[i] = zi + h;
    ReadValue(f, CallValue(f, z.data()), plus.data());
    z[i] = zi - h;
    ReadValue(f, CallValue(f, z.data()), minus.data());
    z[i] = zi;
    J.col(i) = (plus - minus) / (2 * h);
  }
}

DifferentiableMap PythonMap(const py::object& value, const py::object& jacobian, int in_dim,
                            int out_dim, int split, std::string what) {
  if (!PyCallable_Check(value.ptr())) throw InvalidArgumentError(what + ": expected a callable");
  if (!jacobian.is_none() && !PyCallable_Check(jacobian.ptr()))
    throw InvalidArgumentError(what + " jacobian: expected a callable or None");
  auto f = std::make_shared<PyFunction>();
  f->value = std::make_shared<PyRef>(value);
  if (!jacobian.is_none()) f->jacobian = std::make_shared<PyRef>(jacobian);
  f->in_dim = in_dim;
  f->out_dim = out_dim;
  f->split = split;
  f->what = std::move(what);
  DifferentiableMap map;
  map.in_dim = in_dim;
  map.out_dim = out_dim;
  map.eval = [f](const double* in, double* out, double* jac) { EvalPython(*f, in, out, jac); };
  return map;
}

// A DifferentiableMap argument: a spherecover.DifferentiableMap (C++ or
// Python), or a Python callable of one argument.
DifferentiableMap MapArg(const py::object& obj, const py::object& jacobian, int in_dim, int out_dim,
                         const std::string& what) {
  if (py::isinstance<DifferentiableMap>(obj)) {
    DifferentiableMap m = obj.cast<DifferentiableMap>();
    if (m.in_dim != in_dim || m.out_dim != out_dim) {
      std::ostringstream os;
      os << what << ": map is R^" << m.in_dim << " -> R^" << m.out_dim << ", expected R^" << in_dim
         << " -> R^" << out_dim;
      throw InvalidArgumentError(os.str());
    }
    return m;
  }
  return PythonMap(obj, jacobian, in_dim, out_dim, -1, what);
}

InputBounds Bounds(const py::object& lower, const py::object& upper, int m) {
  InputBounds b;
  if (lower.is_none() != upper.is_none())
    throw InvalidArgumentError("lower, upper: give both or neither");
  if (lower.is_none()) return b;
  b.lower = ToVector(lower, "lower", m, false);
  b.upper = ToVector(upper, "upper", m, false);
  for (int i = 0; i < m; ++i)
    if (std::isnan(b.lower[i]) || std::isnan(b.upper[i]))
      throw InvalidArgumentError("lower, upper: NaN bound");
  return b;
}

// ---------------------------------------------------------------------------
// Sphere worlds.

SphereWorld MakeWorld(const py::object& center, double radius, const py::object& obstacles,
                      const py::object& goal) {
  const Eigen::VectorXd c = ToVector(center, "workspace_center");
  std::vector<Sphere> obs;
  std::size_t i = 0;
  for (const py::handle item : py::iter(obstacles)) {
    const std::string name = "obstacles[" + std::to_string(i++) + "]";
    if (!PySequence_Check(item.ptr()) || py::len(item) != 2)
      throw InvalidArgumentError(name + ": expected a pair (center, radius)");
    py::sequence t = py::reinterpret_borrow<py::sequence>(item);
    obs.push_back(Sphere{ToVector(t[0], name + " center", c.size()), t[1].cast<double>()});
  }
  return SphereWorld(c, radius, obs,
                     goal.is_none() ? Eigen::VectorXd() : ToVector(goal, "goal", c.size()));
}

// Applies a scalar or vector function of a point to a batch.
template <typename Fn>
py::object Batched(const py::object& points, int dim, int out, Fn fn) {
  bool one_d = false;
  const RowMatrix x = ToPoints(points, "x", dim, &one_d);
  RowMatrix y(x.rows(), out);
  for (Eigen::Index i = 0; i < x.rows(); ++i) fn(x.row(i).data(), y.row(i).data());
  if (out == 1) {
    if (one_d) return py::float_(y(0, 0));
    return ToNumpy(Eigen::VectorXd(y.col(0)));
  }
  return PointsResult(y, one_d);
}

void BindWorld(py::module_& m) {
  py::class_<SphereWorld>(m, "SphereWorld", R"doc(
A Rimon-Koditschek sphere world in R^n: the workspace ball minus disjoint
spherical obstacles, with a goal (paper Sec. II-A and V).)doc")
      .def(py::init(&MakeWorld), py::arg("workspace_center"), py::arg("workspace_radius"),
           py::arg("obstacles") = py::tuple(), py::arg("goal") = py::none(),
           "obstacles: list of (center, radius); goal defaults to the origin. Validated.")
      .def_static("paper_example", &SphereWorld::PaperExample,
                  "The paper's Sec. V world: unit disk, obstacle of radius 0.1 at (0.2, 0.3), goal "
                  "the origin.")
      .def_property_readonly("dim", &SphereWorld::dim)
      .def_property_readonly("workspace_center",
                             [](const SphereWorld& w) { return ToNumpy(w.workspace_center()); })
      .def_property_readonly("workspace_radius", &SphereWorld::workspace_radius)
      .def_property_readonly(
          "obstacles",
          [](const SphereWorld& w) {
            py::list l;
            for (const Sphere& s : w.obstacles())
              l.append(py::make_tuple(ToNumpy(s.center), s.radius));
            return l;
          },
          "List of (center, radius).")
      .def_property_readonly("goal", [](const SphereWorld& w) { return ToNumpy(w.goal()); })
      .def(
          "clearance",
          [](const SphereWorld& w, const py::object& x) {
            const WorldClearance c = w.Clearance(ToVector(x, "x", w.dim()));
            return py::make_tuple(c.distance, c.nearest);
          },
          py::arg("x"),
          "(signed distance to the free space's boundary, nearest: -1 workspace or obstacle "
          "index).")
      .def(
          "is_admissible",
          [](const SphereWorld& w, const py::object& x, double margin) {
            return w.IsAdmissible(ToVector(x, "x", w.dim()), margin);
          },
          py::arg("x"), py::arg("margin") = 0.0, "clearance(x) >= margin.")
      .def(
          "sample_admissible",
          [](const SphereWorld& w, int count, double margin, std::uint64_t seed) {
            return StackRows(w.SampleAdmissible(count, margin, seed), w.dim());
          },
          py::arg("count"), py::arg("margin") = 0.0, py::arg("seed") = 1,
          "(count, dim) uniform points of the free space at clearance >= margin (seeded).")
      .def("brief_report", &SphereWorld::BriefReport, "One line describing the world.")
      .def("__repr__",
           [](const SphereWorld& w) { return "<spherecover." + w.BriefReport() + ">"; });

  m.def(
      "navigation_function",
      [](const SphereWorld& w, double kappa, const py::object& x) {
        ValidateKappa(kappa);
        return Batched(x, w.dim(), 1, [&](const double* p, double* out) {
          *out = NavigationFunction(w, kappa, p);
        });
      },
      py::arg("world"), py::arg("kappa"), py::arg("x"),
      "phi(x) of Rimon & Koditschek (1992), for one point (float) or a (m, n) batch ((m,) array).");
  m.def(
      "navigation_gradient",
      [](const SphereWorld& w, double kappa, const py::object& x) {
        ValidateKappa(kappa);
        return Batched(x, w.dim(), w.dim(),
                       [&](const double* p, double* out) { NavigationGradient(w, kappa, p, out); });
      },
      py::arg("world"), py::arg("kappa"), py::arg("x"), "grad phi at one point or a (m, n) batch.");
  m.def("navigation_feedback_law", &NavigationFeedbackLaw, py::arg("world"), py::arg("kappa"),
        py::arg("K"),
        "The paper's law u = -K grad phi as a C++ DifferentiableMap R^n -> R^n (Jacobian -K Hess "
        "phi, exact).");
  m.def("navigation_function_map", &NavigationFunctionMap, py::arg("world"), py::arg("kappa"),
        "phi as a C++ DifferentiableMap R^n -> R.");

  py::class_<Region>(m, "Region", R"doc(
A set of states on which a Lipschitz constant holds (docs/mpc.md,
"Regions"): a ball, a box, a tube around a polyline (e.g. a plan's nominal
states), or a world's admissible points. The estimators sample it and
record it (LipschitzConstant.domain); RobustCoverMpc(rate_region=...)
reports every state and tube mouth that leaves it.)doc")
      .def_static(
          "ball",
          [](const py::object& c, double r) {
            return Region::Ball(ToVector(c, "center", -1, false), r);
          },
          py::arg("center"), py::arg("radius"), "B(center, radius).")
      .def_static(
          "box",
          [](const py::object& lo, const py::object& hi) {
            return Region::Box(ToVector(lo, "lower", -1, false), ToVector(hi, "upper", -1, false));
          },
          py::arg("lower"), py::arg("upper"), "The box lower <= x <= upper.")
      .def_static(
          "tube",
          [](const py::object& points, double r) {
            // Rows are points, as everywhere in the Python API.
            const RowMatrix rows = ToMatrix(points, "points", -1, -1, false);
            return Region::Tube(Eigen::MatrixXd(rows.transpose()), r);
          },
          py::arg("points"), py::arg("radius"),
          "The points within radius of the polyline through the rows of points, shape (m, n).")
      .def_static("admissible", &Region::Admissible, py::arg("world"), py::arg("margin") = 0.0,
                  "The world's admissible points at clearance >= margin.")
      .def_property_readonly(
          "kind", [](const Region& r) { return std::string(ToString(r.kind())); },
          "'ball', 'box', 'tube' or 'world'.")
      .def_property_readonly("dim", &Region::dim)
      .def(
          "excess",
          [](const Region& r, const py::object& x) {
            return r.Excess(ToVector(x, "x", r.dim(), false));
          },
          py::arg("x"), "How far x lies outside (0 inside; NaN for a non-finite x).")
      .def(
          "contains",
          [](const Region& r, const py::object& x) {
            return r.Contains(ToVector(x, "x", r.dim(), false));
          },
          py::arg("x"))
      .def(
          "depth",
          [](const Region& r, const py::object& x) {
            return r.Depth(ToVector(x, "x", r.dim(), false));
          },
          py::arg("x"),
          "B(x, depth(x)) lies in the set when depth(x) >= 0 (exact but for tubes, where it is a "
          "lower bound).")
      .def(
          "project",
          [](const Region& r, const py::object& x) {
            return ToNumpy(r.Project(ToVector(x, "x", r.dim())));
          },
          py::arg("x"), "A point of the set near x (the nearest one, except for a world).")
      .def(
          "sample",
          [](const Region& r, int count, std::uint64_t seed) {
            return StackRows(r.Sample(count, seed), r.dim());
          },
          py::arg("count"), py::arg("seed") = 1, "(count, dim) points of the set (seeded).")
      .def("describe", &Region::Describe)
      .def("__repr__",
           [](const Region& r) { return "<spherecover.Region: " + r.Describe() + ">"; });
}

// ---------------------------------------------------------------------------
// Tubes and Lipschitz constants.

// A metric P (None: the Euclidean norm) as a matrix; the library checks it
// (square, finite, symmetric, positive definite) and names `metric`, so only
// its shape as a 2-D array is checked here.
Eigen::MatrixXd MetricArg(const py::object& metric) {
  if (metric.is_none()) return Eigen::MatrixXd();
  return ToMatrix(metric, "metric", -1, -1, false);
}

// A matrix result, None when empty (a Euclidean norm).
py::object MetricResult(const Eigen::MatrixXd& metric) {
  if (metric.size() == 0) return py::none();
  return ToNumpy(RowMatrix(metric));
}

// The estimators' common body: a System is estimated in x, uniformly in u
// over its bounds; anything else is a field R^dim -> R^dim (MapArg). The
// GIL is released for the C++ work. `estimate(F, options)` is called with
// the System or the DifferentiableMap.
template <typename Estimate>
auto EstimateFor(const py::object& field, int dim, int ascent_starts, int ascent_iterations,
                 const py::object& metric, Estimate&& estimate) {
  LipschitzOptions o;
  o.ascent_starts = ascent_starts;
  o.ascent_iterations = ascent_iterations;
  o.metric = MetricArg(metric);
  if (py::isinstance<System>(field)) {
    const System s = field.cast<System>();
    py::gil_scoped_release release;
    return estimate(s, o);
  }
  const DifferentiableMap f = MapArg(field, py::none(), dim, dim, "field");
  py::gil_scoped_release release;
  return estimate(f, o);
}

void BindTubes(py::module_& m) {
  m.def("tube_radius", py::vectorize(&TubeRadius), py::arg("eps"), py::arg("mu"), py::arg("L"),
        py::arg("t"), R"doc(
R(t) = eps e^{Lt} + mu (e^{Lt} - 1)/L of Theorem 1 (eps + mu t for L = 0).
L is the rate: the Lipschitz constant, or a one-sided Lipschitz constant l
of either sign (a negative l is a contracting loop; R then tends to mu/|l|).
Vectorised: any argument may be a numpy array (broadcast). Raises
InvalidArgumentError for NaN or inf arguments, or negative eps, mu or t.)doc");
  m.def("steady_state_bound", &SteadyStateBound, py::arg("eps"), py::arg("mu"), py::arg("L"),
        py::arg("delta"),
        "R of (8): the constant worst-case deviation at the horizon boundaries with covering.");
  m.def("uncovered_radius", &UncoveredRadius, py::arg("eps0"), py::arg("mu"), py::arg("L"),
        py::arg("delta"), py::arg("k"),
        "The tube after k horizons without covering: tube_radius(eps0, mu, L, k delta).");

  py::class_<TubeFeasibility>(m, "TubeFeasibility", "The Sec. III-C check of one horizon's tube.")
      .def_readonly("feasible", &TubeFeasibility::feasible)
      .def_readonly("margin", &TubeFeasibility::margin)
      .def_readonly("time", &TubeFeasibility::time)
      .def_readonly("nearest", &TubeFeasibility::nearest)
      .def_readonly("interval", &TubeFeasibility::interval)
      .def_readonly("max_radius", &TubeFeasibility::max_radius)
      .def_readonly("deviation_bound", &TubeFeasibility::deviation_bound)
      .def("brief_report", &TubeFeasibility::BriefReport,
           "'tube feasible: margin ... at t = ...'.");
  m.def(
      "check_tube_feasibility",
      [](const NominalPlan& plan, double delta, double eps, double mu, double L,
         const SphereWorld& w, double speed_bound, std::optional<double> tube_rate,
         const py::object& metric) {
        TubeFeasibilityOptions o;
        o.speed_bound = speed_bound;
        o.tube_rate = tube_rate;
        o.metric = MetricArg(metric);
        return CheckTubeFeasibility(plan, delta, eps, mu, L, w, o);
      },
      py::arg("plan"), py::arg("delta"), py::arg("eps"), py::arg("mu"), py::arg("L"),
      py::arg("world"), py::arg("speed_bound") = std::numeric_limits<double>::infinity(),
      py::arg("tube_rate") = py::none(), py::arg("metric") = py::none(),
      R"doc(Does every tube ball B(xhat(t), R(t)), t in [0, delta], lie in the free space? (Sec. III-C)
L: the Lipschitz constant (>= 0; it bounds the motion between knots);
tube_rate: the rate of R, e.g. a one-sided constant l (None: L);
metric: P, (n, n), for a tube in |x|_P (eps, mu and tube_rate, then required, in
that norm; the Euclidean ball of radius R / sqrt(lambda_min(P)) is checked).)doc");

  py::class_<LipschitzConstant>(m, "LipschitzConstant", R"doc(
L of Assumption 1: given (your proof) or estimated (a sampled lower bound at a
stated clearance margin, never certified).)doc")
      .def_static("given", &LipschitzConstant::Given, py::arg("value"),
                  py::arg("norm") = "euclidean",
                  "A user-given L (norm 'euclidean', 'l1' or 'linf'); the proof is yours.")
      .def_readonly("value", &LipschitzConstant::value)
      .def_readonly("norm", &LipschitzConstant::norm,
                    "'euclidean', 'P' (see metric), 'l1', 'linf'.")
      .def_property_readonly(
          "metric", [](const LipschitzConstant& l) { return MetricResult(l.metric); },
          "The metric P of norm 'P' ((n, n) array), None otherwise.")
      .def_property_readonly(
          "kind", [](const LipschitzConstant& l) { return std::string(ToString(l.kind)); })
      .def_readonly("samples", &LipschitzConstant::samples)
      .def_readonly("seed", &LipschitzConstant::seed)
      .def_property_readonly("argmax", [](const LipschitzConstant& l) { return ToNumpy(l.argmax); })
      .def_readonly("margin", &LipschitzConstant::margin)
      .def_readonly("method", &LipschitzConstant::method)
      .def_readonly("region", &LipschitzConstant::region,
                    "The set the estimate holds on, in words.")
      .def_readonly("domain", &LipschitzConstant::domain, "That set (a Region; None when given).")
      .def("brief_report", &LipschitzConstant::BriefReport, "'L = ... (estimated, ...)'.")
      .def("__repr__",
           [](const LipschitzConstant& l) { return "<spherecover." + l.BriefReport() + ">"; });
  m.def(
      "estimate_lipschitz",
      [](const py::object& field, const SphereWorld& w, double margin, int samples,
         std::uint64_t seed, int ascent_starts, int ascent_iterations, const py::object& metric) {
        return EstimateFor(field, w.dim(), ascent_starts, ascent_iterations, metric,
                           [&](const auto& F, const LipschitzOptions& o) {
                             return EstimateLipschitz(F, w, margin, samples, seed, o);
                           });
      },
      py::arg("field"), py::arg("world"), py::arg("margin"), py::arg("samples") = 4000,
      py::arg("seed") = 1, py::arg("ascent_starts") = 8, py::arg("ascent_iterations") = 200,
      py::arg("metric") = py::none(), R"doc(
Estimated L of a field R^n -> R^n (a DifferentiableMap, e.g.
FeedbackPolicy.closed_loop(), or a Python callable F(x), differentiated by
finite differences) or of a System (in x, uniformly in u over its bounds),
over the free space at clearance >= margin. metric: a symmetric positive
definite (n, n) matrix P to estimate the induced norm |U J U^-1|_2 in
|x|_P = sqrt(x' P x), P = U'U (None: Euclidean).)doc");
  m.def(
      "estimate_lipschitz",
      [](const py::object& field, const Region& region, int samples, std::uint64_t seed,
         int ascent_starts, int ascent_iterations, const py::object& metric) {
        return EstimateFor(field, region.dim(), ascent_starts, ascent_iterations, metric,
                           [&](const auto& F, const LipschitzOptions& o) {
                             return EstimateLipschitz(F, region, samples, seed, o);
                           });
      },
      py::arg("field"), py::arg("region"), py::arg("samples") = 4000, py::arg("seed") = 1,
      py::arg("ascent_starts") = 8, py::arg("ascent_iterations") = 200,
      py::arg("metric") = py::none(),
      "The same over a Region (a ball, a box, a tube, or a world's admissible points).");

  py::class_<OneSidedLipschitzConstant>(m, "OneSidedLipschitzConstant", R"doc(
The one-sided Lipschitz constant l (sup of lambda_max((J + J^T)/2)): the rate
of a tube radius, <= L, any sign. Given (your proof) or estimated (a sampled
lower bound on the set named by `region`, never certified).)doc")
      .def_static("given", &OneSidedLipschitzConstant::Given, py::arg("value"),
                  "A user-given l (finite, any sign); the proof is yours.")
      .def_readonly("value", &OneSidedLipschitzConstant::value)
      .def_readonly("norm", &OneSidedLipschitzConstant::norm, "'euclidean' or 'P' (see metric).")
      .def_property_readonly(
          "metric", [](const OneSidedLipschitzConstant& l) { return MetricResult(l.metric); },
          "The metric P of norm 'P' ((n, n) array), None otherwise.")
      .def_property_readonly(
          "kind", [](const OneSidedLipschitzConstant& l) { return std::string(ToString(l.kind)); })
      .def_readonly("samples", &OneSidedLipschitzConstant::samples)
      .def_readonly("seed", &OneSidedLipschitzConstant::seed)
      .def_property_readonly("argmax",
                             [](const OneSidedLipschitzConstant& l) { return ToNumpy(l.argmax); })
      .def_readonly("margin", &OneSidedLipschitzConstant::margin)
      .def_readonly("region", &OneSidedLipschitzConstant::region)
      .def_readonly("domain", &OneSidedLipschitzConstant::domain,
                    "The set as a Region (None when given).")
      .def_readonly("method", &OneSidedLipschitzConstant::method)
      .def("brief_report", &OneSidedLipschitzConstant::BriefReport,
           "'l = ... (one-sided, estimated, ...)'.")
      .def("__repr__", [](const OneSidedLipschitzConstant& l) {
        return "<spherecover." + l.BriefReport() + ">";
      });
  m.def(
      "estimate_one_sided_lipschitz",
      [](const py::object& field, const SphereWorld& w, double margin, int samples,
         std::uint64_t seed, int ascent_starts, int ascent_iterations, const py::object& metric) {
        return EstimateFor(field, w.dim(), ascent_starts, ascent_iterations, metric,
                           [&](const auto& F, const LipschitzOptions& o) {
                             return EstimateOneSidedLipschitz(F, w, margin, samples, seed, o);
                           });
      },
      py::arg("field"), py::arg("world"), py::arg("margin"), py::arg("samples") = 4000,
      py::arg("seed") = 1, py::arg("ascent_starts") = 8, py::arg("ascent_iterations") = 200,
      py::arg("metric") = py::none(), R"doc(
Estimated one-sided Lipschitz constant l of a field R^n -> R^n or of a System
(in x, uniformly in u over its bounds), over the free space at clearance >=
margin: the largest lambda_max((J + J^T)/2) found by sampling and local
ascent, as estimate_lipschitz. May be negative (a contracting field).
metric: a symmetric positive definite (n, n) matrix P: the estimate is then
of mu_P(J), the largest generalised eigenvalue of ((P J + J' P)/2, P), the
rate of a tube in |x|_P (None: Euclidean, mu_2).)doc");
  m.def(
      "estimate_one_sided_lipschitz",
      [](const py::object& field, const Region& region, int samples, std::uint64_t seed,
         int ascent_starts, int ascent_iterations, const py::object& metric) {
        return EstimateFor(field, region.dim(), ascent_starts, ascent_iterations, metric,
                           [&](const auto& F, const LipschitzOptions& o) {
                             return EstimateOneSidedLipschitz(F, region, samples, seed, o);
                           });
      },
      py::arg("field"), py::arg("region"), py::arg("samples") = 4000, py::arg("seed") = 1,
      py::arg("ascent_starts") = 8, py::arg("ascent_iterations") = 200,
      py::arg("metric") = py::none(),
      "The same over a Region (a ball, a box, a tube, or a world's admissible points).");
}

// ---------------------------------------------------------------------------
// Plans and policies written in Python.

// The rules of policy.h's NominalPlan that the controller's integrator
// relies on (IntegratePlan reads start, horizon, times and the inputs held
// from each knot): one entry of states and inputs per knot, equal sizes,
// knots increasing from 0 to at most the horizon. `what` prefixes the
// message ("NominalPlan", or the policy whose plan returned it).
void CheckPlanShape(const NominalPlan& p, const std::string& what) {
  std::ostringstream os;
  os << what << ": ";
  if (!(std::isfinite(p.horizon) && p.horizon > 0)) {
    os << "horizon = " << p.horizon << " (must be finite and > 0)";
    throw InvalidArgumentError(os.str());
  }
  if (p.start.size() < 1 || !p.start.allFinite()) {
    os << "start has " << p.start.size() << " entries (must be >= 1, all finite)";
    throw InvalidArgumentError(os.str());
  }
  if (p.times.empty() || p.times.front() != 0.0) {
    os << "times[0] = " << (p.times.empty() ? std::string("(none)") : std::to_string(p.times[0]))
       << " (the knots must start at 0)";
    throw InvalidArgumentError(os.str());
  }
  for (std::size_t i = 1; i < p.times.size(); ++i) {
    if (!(p.times[i] > p.times[i - 1])) {
      os << "times[" << i << "] = " << p.times[i] << " (must be > times[" << i - 1
         << "] = " << p.times[i - 1] << ")";
      throw InvalidArgumentError(os.str());
    }
  }
  // The relative slack of a knot computed as k * (horizon / K).
  if (!(p.times.back() <= p.horizon * (1 + 1e-12))) {
    os << "times[" << p.times.size() - 1 << "] = " << p.times.back() << " (beyond horizon "
       << p.horizon << ")";
    throw InvalidArgumentError(os.str());
  }
  if (p.states.size() != p.times.size() || p.inputs.size() != p.times.size()) {
    os << "states has " << p.states.size() << " rows and inputs " << p.inputs.size()
       << ", expected one per knot (" << p.times.size() << ")";
    throw InvalidArgumentError(os.str());
  }
}

NominalPlan MakePlan(const py::object& start, double horizon, const py::object& times,
                     const py::object& states, const py::object& inputs, double cost,
                     bool converged, const std::string& termination, double solve_seconds) {
  NominalPlan p;
  p.start = ToVector(start, "NominalPlan: start");
  p.horizon = horizon;
  const Eigen::VectorXd t = ToVector(times, "NominalPlan: times");
  p.times.assign(t.data(), t.data() + t.size());
  const RowMatrix x = ToMatrix(states, "NominalPlan: states", -1, p.start.size(), false);
  const RowMatrix u = ToMatrix(inputs, "NominalPlan: inputs", -1, -1);
  for (Eigen::Index i = 0; i < x.rows(); ++i) p.states.emplace_back(x.row(i).transpose());
  for (Eigen::Index i = 0; i < u.rows(); ++i) p.inputs.emplace_back(u.row(i).transpose());
  p.cost = cost;
  p.converged = converged;
  p.termination = termination;
  p.solve_seconds = solve_seconds;
  CheckPlanShape(p, "NominalPlan");
  return p;
}

// The trampoline of spherecover.NominalPolicy. It owns a copy of the System
// (NominalPolicy::system() returns a reference that must outlive every
// plan). Plan, Control and is_feedback are called on the controller's
// worker threads without the GIL: each takes it for the Python call, and
// Plan checks what Python returned before any C++ code reads it.
class PyNominalPolicy : public NominalPolicy {
 public:
  PyNominalPolicy(System system, std::string name)
      : system_(std::move(system)), name_(std::move(name)) {}

  std::string name() const override { return name_; }
  const System& system() const override { return system_; }

  NominalPlan Plan(const Eigen::VectorXd& x0, double horizon,
                   const NominalPlan* warm) const override {
    py::gil_scoped_acquire gil;
    const py::function f = Override("plan");
    const py::object r = f(ToNumpy(x0), horizon, warm ? py::cast(*warm) : py::none());
    const std::string what = "NominalPolicy '" + name_ + "': plan(x0, horizon, warm)";
    if (!py::isinstance<NominalPlan>(r))
      throw InvalidArgumentError(what + " returned " + std::string(Py_TYPE(r.ptr())->tp_name) +
                                 ", expected a NominalPlan");
    NominalPlan p = r.cast<NominalPlan>();
    CheckPlanShape(p, what);
    std::ostringstream os;
    os << what << ": ";
    const Eigen::Index n = system_.state_dim(), m = system_.input_dim();
    if (p.start.size() != n) {
      os << "start has " << p.start.size() << " entries, expected state_dim = " << n;
      throw InvalidArgumentError(os.str());
    }
    // The controller integrates the tube's centre from plan.start, so a plan
    // from elsewhere would put every mouth in the wrong place.
    const double gap = (p.start - x0).lpNorm<Eigen::Infinity>();
    if (!(gap <= 1e-9 * (1 + x0.lpNorm<Eigen::Infinity>()))) {
      os << "start differs from x0 by " << gap << " (max norm); the plan must start at x0";
      throw InvalidArgumentError(os.str());
    }
    if (!(std::abs(p.horizon - horizon) <= 1e-9 * horizon)) {
      os << "horizon = " << p.horizon << ", expected the requested horizon " << horizon;
      throw InvalidArgumentError(os.str());
    }
    if (p.states.front().size() != n) {
      os << "states has " << p.states.front().size() << " columns, expected state_dim = " << n;
      throw InvalidArgumentError(os.str());
    }
    if (p.inputs.front().size() != m) {
      os << "inputs has " << p.inputs.front().size() << " columns, expected input_dim = " << m;
      throw InvalidArgumentError(os.str());
    }
    return p;
  }

  Eigen::VectorXd Control(const NominalPlan& plan, double t,
                          const Eigen::VectorXd& x) const override {
    py::gil_scoped_acquire gil;
    const py::function f = Override("control");
    // The plan is passed as a copy: Python may keep it beyond this call.
    return ToVector(f(py::cast(plan), t, ToNumpy(x)),
                    "NominalPolicy '" + name_ + "': control(plan, t, x) (returned value)",
                    system_.input_dim(), false);
  }

  bool is_feedback() const override {
    py::gil_scoped_acquire gil;
    const py::function f = py::get_override(static_cast<const NominalPolicy*>(this), "is_feedback");
    if (!f) return false;
    return f().cast<bool>();
  }

 private:
  py::function Override(const char* method) const {
    py::function f = py::get_override(static_cast<const NominalPolicy*>(this), method);
    if (!f)
      throw InvalidArgumentError("NominalPolicy '" + name_ + "': a Python subclass must override " +
                                 method);
    return f;
  }

  System system_;
  std::string name_;
};

void BindPolicyBase(py::module_& m) {
  py::class_<NominalPolicy, PyNominalPolicy>(m, "NominalPolicy", R"doc(
A nominal receding-horizon policy: FeedbackPolicy, OcpPolicy, or a Python
subclass. A subclass calls ``super().__init__(system, name)`` and overrides
``plan(self, x0, horizon, warm)`` (returns a NominalPlan starting at x0 over
exactly ``horizon``; ``warm`` is the previous plan or None) and
``control(self, plan, t, x)`` (the input at time t of the plan for the true
state x); ``is_feedback(self)`` (default False) says whether control uses x,
which decides the Lipschitz constant Theorem 1 needs. The controller calls
them from its worker threads, one at a time under the GIL.)doc")
      .def(py::init<System, std::string>(), py::arg("system"), py::arg("name") = "python")
      .def_property_readonly("name", &NominalPolicy::name)
      .def_property_readonly("system", &NominalPolicy::system)
      .def(
          "plan",
          [](const NominalPolicy& p, const py::object& x0, double horizon,
             const NominalPlan* warm) {
            const Eigen::VectorXd x = ToVector(x0, "x0", p.system().state_dim());
            py::gil_scoped_release release;
            return p.Plan(x, horizon, warm);
          },
          py::arg("x0"), py::arg("horizon"), py::arg("warm") = nullptr,
          "The nominal plan from x0 over [0, horizon], warm-started from `warm` if given.")
      .def(
          "control",
          [](const NominalPolicy& p, const NominalPlan& plan, double t, const py::object& x) {
            const Eigen::VectorXd xv = ToVector(x, "x", p.system().state_dim());
            py::gil_scoped_release release;
            return ToNumpy(p.Control(plan, t, xv));
          },
          py::arg("plan"), py::arg("t"), py::arg("x"), "The input at time t of plan for state x.")
      .def("is_feedback", &NominalPolicy::is_feedback,
           "True if control depends on the state (a feedback law), False for an open-loop plan.");
}

// ---------------------------------------------------------------------------
// Systems and policies.

void BindSystems(py::module_& m) {
  py::class_<DifferentiableMap>(m, "DifferentiableMap", R"doc(
A map R^in -> R^out with its Jacobian, evaluated by C++ code (a C++ map such
as navigation_feedback_law, or a Python function wrapped here). Call it:
``F(z)``; ``F.linearize(z)`` gives ``(value, jacobian)``.)doc")
      .def(py::init([](int in_dim, int out_dim, const py::object& f, const py::object& jacobian) {
             if (in_dim < 1 || out_dim < 1)
               throw InvalidArgumentError("in_dim, out_dim: must be >= 1");
             return PythonMap(f, jacobian, in_dim, out_dim, -1, "map");
           }),
           py::arg("in_dim"), py::arg("out_dim"), py::arg("f"), py::arg("jacobian") = py::none(),
           R"doc(
A Python function f(z) -> (out_dim,) array; jacobian(z) -> (out_dim, in_dim)
array, or None for central finite differences computed by the binding.)doc")
      .def_readonly("in_dim", &DifferentiableMap::in_dim)
      .def_readonly("out_dim", &DifferentiableMap::out_dim)
      .def(
          "__call__",
          [](const DifferentiableMap& f, const py::object& z) {
            return ToNumpy(f.Value(ToVector(z, "z", f.in_dim)));
          },
          py::arg("z"), "The value at z ((in_dim,) array).")
      .def(
          "linearize",
          [](const DifferentiableMap& f, const py::object& z) {
            Eigen::MatrixXd J;
            const Eigen::VectorXd v = f.Linearize(ToVector(z, "z", f.in_dim), &J);
            return py::make_tuple(ToNumpy(v), ToNumpy(RowMatrix(J)));
          },
          py::arg("z"), "(value, jacobian (out_dim, in_dim)) at z.");

  py::class_<System>(m, "System", R"doc(
The nominal dynamics xdot = f(x, u) of (1), with input bounds and the
uncertainty bound mu of (6).)doc")
      .def(py::init([](const std::string& name, int n, int mi, const py::object& f, double mu,
                       const py::object& jacobian, const py::object& lower,
                       const py::object& upper) {
             if (n < 1)
               throw InvalidArgumentError("state_dim: must be >= 1, got " + std::to_string(n));
             if (mi < 0)
               throw InvalidArgumentError("input_dim: must be >= 0, got " + std::to_string(mi));
             DifferentiableMap map = py::isinstance<DifferentiableMap>(f)
                                         ? MapArg(f, py::none(), n + mi, n, "f")
                                         : PythonMap(f, jacobian, n + mi, n, n, "system f(x, u)");
             return System(name, n, mi, map, mu, Bounds(lower, upper, mi));
           }),
           py::arg("name"), py::arg("state_dim"), py::arg("input_dim"), py::arg("f"), py::arg("mu"),
           py::arg("jacobian") = py::none(), py::arg("lower") = py::none(),
           py::arg("upper") = py::none(), R"doc(
``f`` is a Python function f(x, u) -> xdot ((state_dim,) arrays in and out),
or a DifferentiableMap of the stacked (x, u). ``jacobian(x, u)`` returns
(A, B) = (df/dx, df/du); without it the binding differentiates f by central
finite differences (2 (n + m) calls of f per Jacobian). Python functions are
called under the GIL, one at a time, from the controller's threads.)doc")
      .def_property_readonly("name", &System::name)
      .def_property_readonly("state_dim", &System::state_dim)
      .def_property_readonly("input_dim", &System::input_dim)
      .def_property_readonly("mu", &System::mu)
      .def_property_readonly("map", &System::map, "f as a DifferentiableMap of the stacked (x, u).")
      .def(
          "evaluate",
          [](const System& s, const py::object& x, const py::object& u) {
            return ToNumpy(
                s.Evaluate(ToVector(x, "x", s.state_dim()), ToVector(u, "u", s.input_dim())));
          },
          py::arg("x"), py::arg("u"), "f(x, u).")
      .def(
          "linearize",
          [](const System& s, const py::object& x, const py::object& u) {
            Eigen::MatrixXd A, B;
            const Eigen::VectorXd v = s.Linearize(ToVector(x, "x", s.state_dim()),
                                                  ToVector(u, "u", s.input_dim()), &A, &B);
            return py::make_tuple(ToNumpy(v), ToNumpy(RowMatrix(A)), ToNumpy(RowMatrix(B)));
          },
          py::arg("x"), py::arg("u"), "(f, A, B).");
  m.def(
      "single_integrator",
      [](int n, double mu) { return SingleIntegrator(n, mu, "single integrator (C++)"); },
      py::arg("n"), py::arg("mu"),
      "The paper's xdot = u in R^n, compiled in C++ (for comparison with a Python-defined "
      "system).");

  py::class_<NominalPlan>(m, "NominalPlan",
                          "A nominal trajectory xhat over [0, horizon] and its inputs.")
      .def(py::init(&MakePlan), py::arg("start"), py::arg("horizon"), py::arg("times"),
           py::arg("states"), py::arg("inputs"),
           py::arg("cost") = std::numeric_limits<double>::quiet_NaN(), py::arg("converged") = true,
           py::arg("termination") = "python", py::arg("solve_seconds") = 0.0, R"doc(
A plan written in Python (what a NominalPolicy subclass returns): ``times``
the knots, 0 = times[0] < times[1] < ... <= horizon; ``states`` (knots, n)
the nominal states at the knots, states[0] the start; ``inputs`` (knots, m)
the input held from each knot (the last one to the end). Raises
InvalidArgumentError naming the first field that breaks these rules.)doc")
      .def_property_readonly("start", [](const NominalPlan& p) { return ToNumpy(p.start); })
      .def_readonly("horizon", &NominalPlan::horizon)
      .def_property_readonly("times", [](const NominalPlan& p) { return ToNumpy(p.times); })
      .def_property_readonly(
          "states", [](const NominalPlan& p) { return StackRows(p.states, p.start.size()); },
          "(knots, n).")
      .def_property_readonly(
          "inputs", [](const NominalPlan& p) { return StackRows(p.inputs, 0); }, "(knots, m).")
      .def_readonly("cost", &NominalPlan::cost)
      .def_readonly("converged", &NominalPlan::converged)
      .def_readonly("termination", &NominalPlan::termination)
      .def_readonly("solve_seconds", &NominalPlan::solve_seconds)
      .def(
          "state_at", [](const NominalPlan& p, double t) { return ToNumpy(p.StateAt(t)); },
          py::arg("t"),
          "xhat(t), interpolated linearly between knots (t clamped to [0, horizon]).");

  BindPolicyBase(m);
  py::class_<FeedbackPolicy, NominalPolicy>(m, "FeedbackPolicy", R"doc(
A state feedback law u = k(x) as the nominal policy; plans integrate the
nominal closed loop with RK4 at ``step``.)doc")
      .def(py::init([](const System& s, const py::object& law, double step, const std::string& name,
                       const py::object& jacobian) {
             const DifferentiableMap k =
                 MapArg(law, jacobian, s.state_dim(), s.input_dim(), "feedback law k(x)");
             return std::make_unique<FeedbackPolicy>(s, k, step, name);
           }),
           py::arg("system"), py::arg("law"), py::arg("step"), py::arg("name") = "feedback",
           py::arg("jacobian") = py::none(), R"doc(
``law`` is a DifferentiableMap (e.g. navigation_feedback_law, in C++) or a
Python function k(x) -> u (its ``jacobian(x)`` -> dk/dx optional; finite
differences otherwise).)doc")
      .def_property_readonly("name", &FeedbackPolicy::name)
      .def_property_readonly("system", &FeedbackPolicy::system)
      .def(
          "plan",
          [](const FeedbackPolicy& p, const py::object& x0, double horizon) {
            const Eigen::VectorXd x = ToVector(x0, "x0", p.system().state_dim());
            py::gil_scoped_release release;
            return p.Plan(x, horizon, nullptr);
          },
          py::arg("x0"), py::arg("horizon"), "The nominal plan from x0 over [0, horizon].")
      .def(
          "closed_loop", &FeedbackPolicy::ClosedLoop,
          "x -> f(x, k(x)) with its Jacobian: the field whose Lipschitz constant Theorem 1 needs.");
}

// ---------------------------------------------------------------------------
// The optimal control problem (3) as a policy (ocp.h).

// spherecover.OcpOptions: the C++ options and, for each DifferentiableMap
// field given as a Python callable, that callable. Its dimensions (n, m)
// are only known once the options meet a system (OcpPolicy, is_valid), so
// the callable is wrapped then (Resolve).
struct PyOcpOptions {
  OcpOptions options;
  py::object running_residual = py::none();
  py::object terminal_cost = py::none();
  py::object terminal_residual = py::none();
};

// A map field's setter: None unsets it, a DifferentiableMap is stored as it
// is, anything else must be callable and waits for Resolve.
void SetMapField(const py::object& value, const char* field, DifferentiableMap* map,
                 py::object* pending) {
  *map = DifferentiableMap();
  *pending = py::none();
  if (value.is_none()) return;
  if (py::isinstance<DifferentiableMap>(value)) {
    *map = value.cast<DifferentiableMap>();
    return;
  }
  if (!PyCallable_Check(value.ptr()))
    throw InvalidArgumentError(std::string("OcpOptions: ") + field +
                               ": expected a DifferentiableMap, a callable or None, got " +
                               std::string(Py_TYPE(value.ptr())->tp_name));
  *pending = value;
}

py::object GetMapField(const DifferentiableMap& map, const py::object& pending) {
  if (!pending.is_none()) return pending;
  if (!map.eval) return py::none();
  return py::cast(map);
}

// A residual callable's output size p, from one call at z = 0 (the options
// say nothing about p, and a wrong p would be caught only inside a solve).
int ResidualSize(const py::object& f, int n, int m, bool split, const std::string& what) {
  const py::object r = split ? f(ToNumpy(Eigen::VectorXd(Eigen::VectorXd::Zero(n))),
                                 ToNumpy(Eigen::VectorXd(Eigen::VectorXd::Zero(m))))
                             : f(ToNumpy(Eigen::VectorXd(Eigen::VectorXd::Zero(n))));
  const Eigen::Index p = ToVector(r, what + " (returned value at 0)", -1, false).size();
  if (p < 1) throw InvalidArgumentError(what + ": returned an empty array at 0 (need >= 1 entry)");
  return static_cast<int>(p);
}

// The C++ options for `system`: the pending callables wrapped as
// PythonMaps (finite differences for their Jacobians, as for a System's f).
OcpOptions Resolve(const PyOcpOptions& o, const System& system) {
  OcpOptions r = o.options;
  const int n = system.state_dim(), m = system.input_dim();
  if (!o.running_residual.is_none()) {
    const std::string what = "OcpOptions: running_residual r(x, u)";
    r.running_residual = PythonMap(o.running_residual, py::none(), n + m,
                                   ResidualSize(o.running_residual, n, m, true, what), n, what);
  }
  if (!o.terminal_cost.is_none())
    r.terminal_cost =
        PythonMap(o.terminal_cost, py::none(), n, 1, -1, "OcpOptions: terminal_cost V(x)");
  if (!o.terminal_residual.is_none()) {
    const std::string what = "OcpOptions: terminal_residual r_V(x)";
    r.terminal_residual = PythonMap(o.terminal_residual, py::none(), n,
                                    ResidualSize(o.terminal_residual, n, m, false, what), -1, what);
  }
  return r;
}

std::string OptionsRepr(const PyOcpOptions& p) {
  const OcpOptions& o = p.options;
  std::ostringstream os;
  os << "<spherecover.OcpOptions horizon=" << o.horizon << " intervals=" << o.intervals
     << " substeps=" << o.substeps;
  const auto vec = [&](const char* name, const Eigen::VectorXd& v) {
    if (v.size() == 0) return;
    os << ' ' << name << "=[";
    for (Eigen::Index i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
    os << ']';
  };
  vec("state_weight", o.state_weight);
  vec("state_reference", o.state_reference);
  vec("input_weight", o.input_weight);
  if (o.running_residual.eval || !p.running_residual.is_none()) os << " running_residual=set";
  if (o.terminal_cost.eval || !p.terminal_cost.is_none()) os << " terminal_cost=set";
  if (o.terminal_residual.eval || !p.terminal_residual.is_none()) os << " terminal_residual=set";
  os << " terminal_weight=" << o.terminal_weight << " defect_tolerance=" << o.defect_tolerance
     << " bound_handling='" << ToString(o.bound_handling) << "' linear_solver='"
     << ToString(o.linear_solver) << "'>";
  return os.str();
}

// A scalar field of OcpOptions as a read/write property (checked by
// is_valid and by OcpPolicy, as in C++).
template <typename T>
void ScalarField(py::class_<PyOcpOptions>& c, const char* name, T OcpOptions::*member,
                 const char* doc) {
  c.def_property(
      name, [member](const PyOcpOptions& p) { return p.options.*member; },
      [member](PyOcpOptions& p, T v) { p.options.*member = v; }, doc);
}

// A vector field: any 1-D array-like; None or [] means empty. NaN and sizes
// are left to is_valid, which knows the system and names the entry.
void VectorField(py::class_<PyOcpOptions>& c, const char* name, Eigen::VectorXd OcpOptions::*member,
                 const char* doc) {
  const std::string field = std::string("OcpOptions: ") + name;
  c.def_property(
      name, [member](const PyOcpOptions& p) { return ToNumpy(p.options.*member); },
      [member, field](PyOcpOptions& p, const py::object& v) {
        p.options.*member = v.is_none() ? Eigen::VectorXd() : ToVector(v, field, -1, false);
      },
      doc);
}

void MapField(py::class_<PyOcpOptions>& c, const char* name, DifferentiableMap OcpOptions::*member,
              py::object PyOcpOptions::*pending, const char* doc) {
  c.def_property(
      name,
      [member, pending](const PyOcpOptions& p) {
        return GetMapField(p.options.*member, p.*pending);
      },
      [member, pending, name](PyOcpOptions& p, const py::object& v) {
        SetMapField(v, name, &(p.options.*member), &(p.*pending));
      },
      doc);
}

void BindOcp(py::module_& m) {
  py::enum_<OcpBoundHandling>(m, "OcpBoundHandling", "How the OCP enforces the input bounds.")
      .value("active_set", OcpBoundHandling::kActiveSet,
             "A primal-dual active set around the augmented-Lagrangian rounds (the default).")
      .value("ceres_parameter_bounds", OcpBoundHandling::kCeresParameterBounds,
             "Ceres' parameter bounds (stalls on bounded problems; for comparison).");
  py::enum_<OcpMouthPlans>(m, "OcpMouthPlans",
                           "How OcpPolicy makes the N plans of one mouth (ocp.h).")
      .value("full_solves", OcpMouthPlans::kFullSolves,
             "One full solve per centre, warm-started from the previous plan.")
      .value("sensitivity", OcpMouthPlans::kSensitivity,
             "One solve at the mouth centre, the tangential predictor per centre, a full "
             "solve where a prediction is refused.");
  py::enum_<OcpLinearSolver>(m, "OcpLinearSolver", "The linear solver of each LM step.")
      .value("auto", OcpLinearSolver::kAuto,
             "dense up to dense_max_variables variables, sparse above.")
      .value("dense", OcpLinearSolver::kDense, "Dense normal Cholesky (Eigen).")
      .value("sparse", OcpLinearSolver::kSparse, "Sparse normal Cholesky (SuiteSparse).");

  py::class_<PyOcpOptions> opts(m, "OcpOptions", R"doc(
The discretisation, cost and solver settings of the OCP (3) (the C++
OcpOptions of ocp.h; docs/mpc.md). Every field has the C++ default and is
checked against a system by is_valid and by OcpPolicy, which raise
InvalidArgumentError naming the field and its value. The map fields take a
DifferentiableMap, a Python callable (running_residual r(x, u); terminal_cost
V(x) -> float or (1,) array; terminal_residual r_V(x)), or None; a callable
is differentiated by central finite differences, and a residual's output size
is found by one call at zero when the options meet a system (pass a
DifferentiableMap(in_dim, out_dim, f, jacobian) to give a Jacobian).)doc");
  opts.def(py::init<>());
  ScalarField(opts, "horizon", &OcpOptions::horizon, "T (s); with intervals fixes the step T / K.");
  ScalarField(opts, "intervals", &OcpOptions::intervals, "K, the shooting intervals over horizon.");
  ScalarField(opts, "substeps", &OcpOptions::substeps, "RK4 steps per interval.");
  VectorField(opts, "state_weight", &OcpOptions::state_weight, "diag(Q), (n,) or empty.");
  VectorField(opts, "state_reference", &OcpOptions::state_reference, "x_ref, (n,) or empty (0).");
  VectorField(opts, "input_weight", &OcpOptions::input_weight, "diag(R), (m,) or empty.");
  MapField(opts, "running_residual", &OcpOptions::running_residual, &PyOcpOptions::running_residual,
           "q = |r(x, u)|^2 instead of the weights (a map of the stacked (x, u), or r(x, u)).");
  MapField(opts, "terminal_cost", &OcpOptions::terminal_cost, &PyOcpOptions::terminal_cost,
           "V(x) >= 0 of (3), as a scalar map.");
  MapField(opts, "terminal_residual", &OcpOptions::terminal_residual,
           &PyOcpOptions::terminal_residual, "V = |r_V(x)|^2 (the full-rank form; ocp.h).");
  ScalarField(opts, "terminal_weight", &OcpOptions::terminal_weight, "w, the weight of V.");
  ScalarField(opts, "terminal_offset", &OcpOptions::terminal_offset,
              "The offset under sqrt(2 w (V + offset)).");
  ScalarField(opts, "max_iterations", &OcpOptions::max_iterations, "LM iterations per round.");
  ScalarField(opts, "max_outer_iterations", &OcpOptions::max_outer_iterations,
              "Augmented-Lagrangian rounds.");
  ScalarField(opts, "defect_tolerance", &OcpOptions::defect_tolerance,
              "Converged when max |d_i|_inf <= this.");
  ScalarField(opts, "function_tolerance", &OcpOptions::function_tolerance,
              "Ceres' rule per round.");
  ScalarField(opts, "gradient_tolerance", &OcpOptions::gradient_tolerance,
              "Ceres' rule per round.");
  ScalarField(opts, "parameter_tolerance", &OcpOptions::parameter_tolerance,
              "Ceres' rule per round.");
  ScalarField(opts, "initial_penalty", &OcpOptions::initial_penalty, "rho of the first round.");
  ScalarField(opts, "penalty_growth", &OcpOptions::penalty_growth, "rho's growth factor (> 1).");
  ScalarField(opts, "max_penalty", &OcpOptions::max_penalty, "rho's cap.");
  ScalarField(opts, "initial_trust_region_radius", &OcpOptions::initial_trust_region_radius,
              "Ceres' initial trust-region radius.");
  ScalarField(opts, "bound_handling", &OcpOptions::bound_handling, "An OcpBoundHandling.");
  ScalarField(opts, "linear_solver", &OcpOptions::linear_solver, "An OcpLinearSolver.");
  ScalarField(opts, "dense_max_variables", &OcpOptions::dense_max_variables,
              "auto's crossover from dense to sparse, in variables K (n + m).");
  VectorField(opts, "initial_input", &OcpOptions::initial_input,
              "The cold-start input, (m,) or empty (0).");
  ScalarField(opts, "warm_shift", &OcpOptions::warm_shift,
              "The warm start's shift (s); negative: inferred from x0.");
  ScalarField(opts, "mouth_plans", &OcpOptions::mouth_plans,
              "An OcpMouthPlans: how the N plans of one mouth are made.");
  ScalarField(opts, "predictor_tolerance", &OcpOptions::predictor_tolerance,
              "A prediction is refused when its cost and the model's differ by more than this, "
              "relatively.");
  opts.def(
          "is_valid",
          [](const PyOcpOptions& p, const System& s) {
            std::string why;
            const bool ok = Resolve(p, s).IsValid(s, &why);
            return py::make_tuple(ok, why);
          },
          py::arg("system"),
          "(True, '') or (False, why) for `system`; why names the field and its value. Raises "
          "InvalidArgumentError if a callable map field cannot be evaluated at 0.")
      .def("__repr__", &OptionsRepr);

  py::class_<OcpSummary>(m, "OcpSummary", "The outcome of one OCP solve (ocp.h).")
      .def_property_readonly(
          "termination", [](const OcpSummary& s) { return std::string(ToString(s.termination)); },
          "'converged', 'no convergence', 'defect tolerance not met', 'failure' or 'no inputs "
          "(rollout)'.")
      .def_property_readonly(
          "converged",
          [](const OcpSummary& s) {
            return s.termination == OcpSummary::Termination::kConverged ||
                   s.termination == OcpSummary::Termination::kNoInputs;
          },
          "termination is 'converged' (or 'no inputs (rollout)', where nothing is optimised).")
      .def_readonly("cost", &OcpSummary::cost, "J_h at the returned plan.")
      .def_readonly("initial_cost", &OcpSummary::initial_cost, "J_h at the initial guess.")
      .def_readonly("max_defect", &OcpSummary::max_defect, "max |d_i|_inf at the returned plan.")
      .def_readonly("initial_defect", &OcpSummary::initial_defect)
      .def_readonly("intervals", &OcpSummary::intervals)
      .def_readonly("variables", &OcpSummary::variables, "K (n + m).")
      .def_readonly("outer_iterations", &OcpSummary::outer_iterations)
      .def_readonly("iterations", &OcpSummary::iterations, "LM iterations over all rounds.")
      .def_readonly("final_penalty", &OcpSummary::final_penalty)
      .def_readonly("active_bounds", &OcpSummary::active_bounds)
      .def_readonly("active_set_cycled", &OcpSummary::active_set_cycled)
      .def_readonly("warm_started", &OcpSummary::warm_started)
      .def_readonly("warm_shift", &OcpSummary::warm_shift)
      .def_readonly("linear_solver", &OcpSummary::linear_solver)
      .def_readonly("ceres_termination", &OcpSummary::ceres_termination)
      .def_readonly("solve_seconds", &OcpSummary::solve_seconds)
      .def("brief_report", &OcpSummary::BriefReport)
      .def("__repr__",
           [](const OcpSummary& s) { return "<spherecover.OcpSummary " + s.BriefReport() + ">"; });

  py::class_<OcpMouthSummary>(m, "OcpMouthSummary",
                              "How OcpPolicy.solve_many made the plans of one mouth (ocp.h).")
      .def_readonly("mouth_plans", &OcpMouthSummary::mouth_plans)
      .def_readonly("hub", &OcpMouthSummary::hub, "The OcpSummary of the solve at the hub.")
      .def_readonly("predictor_unavailable", &OcpMouthSummary::predictor_unavailable,
                    "'' when the predictor was built, else why every centre was solved.")
      .def_readonly("predicted", &OcpMouthSummary::predicted)
      .def_readonly("full_solves", &OcpMouthSummary::full_solves)
      .def_readonly("refused_model_error", &OcpMouthSummary::refused_model_error)
      .def_readonly("refused_bounds", &OcpMouthSummary::refused_bounds)
      .def_readonly("refused_not_finite", &OcpMouthSummary::refused_not_finite)
      .def_readonly("max_model_error", &OcpMouthSummary::max_model_error)
      .def_readonly("hub_seconds", &OcpMouthSummary::hub_seconds)
      .def_readonly("seconds", &OcpMouthSummary::seconds)
      .def("__repr__", [](const OcpMouthSummary& s) {
        std::ostringstream os;
        os << "<spherecover.OcpMouthSummary " << ToString(s.mouth_plans) << ": " << s.predicted
           << " predicted, " << s.full_solves << " full solves";
        if (!s.predictor_unavailable.empty()) os << " (" << s.predictor_unavailable << ")";
        os << ">";
        return os.str();
      });

  py::class_<OcpPolicy, NominalPolicy>(m, "OcpPolicy", R"doc(
The OCP (3) solved by multiple shooting (Ceres) as the nominal policy: an
open-loop, piecewise-constant input (is_feedback() is False; give the
controller the Lipschitz constant of f in x, uniformly in u). Plans release
the GIL; a Python system's f takes it for each call.)doc")
      .def(py::init([](const System& s, const PyOcpOptions& options, const std::string& name) {
             OcpOptions resolved = Resolve(options, s);
             return std::make_unique<OcpPolicy>(s, std::move(resolved), name);
           }),
           py::arg("system"), py::arg("options"), py::arg("name") = "ocp",
           "Raises InvalidArgumentError (a ValueError) naming the field and value if the options "
           "are invalid for the system.")
      .def_property_readonly("name", &OcpPolicy::name)
      .def_property_readonly("system", &OcpPolicy::system)
      .def_property_readonly(
          "options",
          [](const OcpPolicy& p) {
            PyOcpOptions o;
            o.options = p.options();
            return o;
          },
          "A copy of the options (callables wrapped as DifferentiableMaps).")
      .def(
          "plan",
          [](const OcpPolicy& p, const py::object& x0, double horizon, const NominalPlan* warm) {
            const Eigen::VectorXd x = ToVector(x0, "x0", p.system().state_dim());
            py::gil_scoped_release release;
            return p.Plan(x, horizon, warm);
          },
          py::arg("x0"), py::arg("horizon"), py::arg("warm") = nullptr,
          "The optimal plan from x0 over [0, horizon] (warm-started from `warm`).")
      .def(
          "solve",
          [](const OcpPolicy& p, const py::object& x0, double horizon, const NominalPlan* warm) {
            const Eigen::VectorXd x = ToVector(x0, "x0", p.system().state_dim());
            OcpSummary summary;
            NominalPlan plan;
            {
              py::gil_scoped_release release;
              plan = p.Solve(x, horizon, warm, &summary);
            }
            return py::make_tuple(std::move(plan), std::move(summary));
          },
          py::arg("x0"), py::arg("horizon"), py::arg("warm") = nullptr,
          "(plan, OcpSummary). Not converging is an outcome (summary.termination), not an error.")
      .def(
          "solve_many",
          [](const OcpPolicy& p, const py::object& hub, const py::object& starts, double horizon,
             const NominalPlan* warm, const py::object& how, int threads) {
            const int n = p.system().state_dim();
            const Eigen::VectorXd h = ToVector(hub, "hub", n);
            const Eigen::MatrixXd c = ToMatrix(starts, "starts", -1, n).transpose();
            const OcpMouthPlans mode =
                how.is_none() ? p.options().mouth_plans : how.cast<OcpMouthPlans>();
            OcpMouthSummary summary;
            std::vector<NominalPlan> plans;
            {
              py::gil_scoped_release release;
              ThreadPool pool(threads);
              plans = p.SolveMany(h, c, horizon, warm, pool, mode, &summary);
            }
            return py::make_tuple(std::move(plans), std::move(summary));
          },
          py::arg("hub"), py::arg("starts"), py::arg("horizon"), py::arg("warm") = nullptr,
          py::arg("how") = py::none(), py::arg("threads") = 0,
          "(plans, OcpMouthSummary): the plans from every row of `starts` (N, n), the centres of "
          "one mouth around `hub`, made as `how` (an OcpMouthPlans; None: options.mouth_plans) "
          "says, on `threads` threads (0: all cores).")
      .def(
          "control",
          [](const OcpPolicy& p, const NominalPlan& plan, double t, const py::object& x) {
            return ToNumpy(p.Control(plan, t, ToVector(x, "x", p.system().state_dim())));
          },
          py::arg("plan"), py::arg("t"), py::arg("x"),
          "The plan's input held at time t (x is ignored: the input is open loop).")
      .def("__repr__", [](const OcpPolicy& p) {
        return "<spherecover.OcpPolicy '" + p.name() + "' for " + p.system().name() + ">";
      });
}

// ---------------------------------------------------------------------------
// The controller and the closed loop.

// The controller's holder deletes it without the GIL: with asynchronous
// plans the destructor joins background plans, whose Python callbacks take
// the GIL (rule 2 above), so deleting with the GIL held could deadlock.
struct ReleasingDelete {
  void operator()(RobustCoverMpc* c) const {
    if (PyGILState_Check()) {
      py::gil_scoped_release release;
      delete c;
    } else {
      delete c;
    }
  }
};

RobustCoverMpcOptions::CoverKind CoverKindArg(const std::string& s) {
  using K = RobustCoverMpcOptions::CoverKind;
  if (s == "centered" || s == "centred") return K::kCentered;
  if (s == "optimized" || s == "optimised") return K::kOptimized;
  if (s == "refined") return K::kRefined;
  if (s == "best") return K::kBest;
  throw InvalidArgumentError("cover: expected 'centered', 'optimized', 'refined' or 'best', got '" +
                             s + "'");
}

Perturbation MakePythonPerturbation(const py::object& g, double bound, const std::string& name,
                                    double lipschitz) {
  if (!PyCallable_Check(g.ptr())) throw InvalidArgumentError("g: expected a callable g(t, x, u)");
  // NaN would compare false in every check of the bound (docs/python.md).
  if (!std::isfinite(bound) || bound < 0.0) {
    std::ostringstream os;
    os << "bound: must be a finite number >= 0 (the mu of (6)), got " << bound;
    throw InvalidArgumentError(os.str());
  }
  if (!std::isnan(lipschitz) && !(lipschitz >= 0.0 && std::isfinite(lipschitz))) {
    std::ostringstream os;
    os << "lipschitz: must be a finite number >= 0, or NaN for not stated, got " << lipschitz;
    throw InvalidArgumentError(os.str());
  }
  auto ref = std::make_shared<PyRef>(g);
  Perturbation p;
  p.name = name;
  p.bound = bound;
  p.lipschitz = lipschitz;
  p.g = [ref](double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
    py::gil_scoped_acquire gil;
    Eigen::VectorXd v = ToVector(ref->obj(t, ToNumpy(x), ToNumpy(u)),
                                 "perturbation g (returned value)", x.size(), false);
    return v;
  };
  return p;
}

// spherecover.SimulationError: a run whose integration failed (a non-finite
// state, a step-size underflow), raised unless on_failure="return"; its
// .result holds the partial result.
PyObject* g_simulation_error = nullptr;

void CheckOnFailure(const std::string& on_failure) {
  if (on_failure != "raise" && on_failure != "return") {
    throw InvalidArgumentError("on_failure: expected 'raise' or 'return', got '" + on_failure +
                               "'");
  }
}

template <typename Result>
[[noreturn]] void RaiseSimulationError(const std::string& what, Result result) {
  py::object exc = py::reinterpret_borrow<py::object>(g_simulation_error)(
      what + " (pass on_failure='return' for the partial result)");
  exc.attr("result") = py::cast(std::move(result));
  PyErr_SetObject(g_simulation_error, exc.ptr());
  throw py::error_already_set();
}

// The controller with the policy it references (kept alive by keep_alive).
void BindController(py::module_& m) {
  g_simulation_error = PyErr_NewExceptionWithDoc(
      "spherecover.SimulationError",
      "The integration of the true plant failed (a non-finite state, a step-size underflow, the\n"
      "step limit), so the run did not reach its end. A RuntimeError; .result holds the partial\n"
      "result (a ClosedLoopResult or SimulationResult). Pass on_failure='return' to get it back\n"
      "instead.",
      PyExc_RuntimeError, nullptr);
  if (g_simulation_error == nullptr) throw py::error_already_set();
  m.attr("SimulationError") = py::handle(g_simulation_error);
  py::class_<CoverCache, std::shared_ptr<CoverCache>>(m, "CoverCache", R"doc(
Covers of tube mouths shared between controllers (keyed on dimension,
R/eps, cover kind, lattice and seed). Thread-safe.)doc")
      .def(py::init<>())
      .def("__len__", &CoverCache::size, "Number of cached covers.")
      .def(
          "get",
          [](CoverCache& c, int dim, double ratio, const std::string& kind,
             const std::string& lattice, std::uint64_t seed) {
            const auto k = CoverKindArg(kind);
            py::gil_scoped_release release;
            return c.Get(dim, ratio, k, lattice, seed)->cover;
          },
          py::arg("dim"), py::arg("ratio"), py::arg("cover") = "best", py::arg("lattice") = "best",
          py::arg("seed") = 1, "The cover of B(0, ratio) at eps = 1 (computed once, then cached).")
      .def_property_readonly("computed", &CoverCache::computed,
                             "Number of covers this cache has computed (loaded ones are not).")
      .def(
          "store",
          [](const CoverCache& c, const py::object& path, bool overwrite) {
            const std::string dir = PathArg(path, "path");
            py::gil_scoped_release release;
            return c.Store(dir, overwrite);
          },
          py::arg("path"), py::arg("overwrite") = false, R"doc(
Writes every cover to the directory ``path`` (created if missing): one
spherecover-cover/1 file per cover (cover-000.json, ...; ``spherecover
verify`` checks each) and the index cover_cache.json with each file's key.
Raises DataFileError naming the file, before writing anything, if the index
or a cover file exists and ``overwrite`` is False. Returns the number of
covers written.)doc")
      .def_static(
          "load",
          [](const py::object& path) {
            const std::string dir = PathArg(path, "path");
            auto cache = std::make_shared<CoverCache>();
            py::gil_scoped_release release;
            cache->Load(dir);
            return cache;
          },
          py::arg("path"), R"doc(
A new CoverCache holding the covers a store wrote to the directory ``path``;
its controllers use them without computing them (``computed`` stays 0 for
their keys). Every cover is re-validated first: DataFileError naming the
file and field for a malformed file, or a cover that does not fit its key
(dimension, ratio, cover kind, lattice frame) or does not cover (re-certified
exactly in 1-3 D).)doc")
      .def(
          "add_from",
          [](CoverCache& c, const py::object& path) {
            const std::string dir = PathArg(path, "path");
            py::gil_scoped_release release;
            return c.Load(dir);
          },
          py::arg("path"),
          "Adds the covers stored in the directory ``path`` (as load; a key already held keeps "
          "its cover). Returns the number added.");

  py::class_<BoundaryRecord>(m, "BoundaryRecord",
                             "One horizon boundary t_k: the tube mouth and the chosen centre.")
      .def_readonly("k", &BoundaryRecord::k)
      .def_readonly("time", &BoundaryRecord::time)
      .def_property_readonly("predicted",
                             [](const BoundaryRecord& b) { return ToNumpy(b.predicted); })
      .def_readonly("tube_radius", &BoundaryRecord::tube_radius)
      .def_property_readonly("measured",
                             [](const BoundaryRecord& b) { return ToNumpy(b.measured); })
      .def_readonly("deviation", &BoundaryRecord::deviation,
                    "|measured - predicted| in the tube's norm (|.|_P with a metric).")
      .def_readonly("integration_error", &BoundaryRecord::integration_error,
                    "Estimated bound on the predicted centre's integration error (step doubling).")
      .def_readonly("tolerance", &BoundaryRecord::tolerance,
                    "The slack of the test: a violation is deviation > tube_radius + tolerance.")
      .def_readonly("violation", &BoundaryRecord::violation)
      .def_readonly("n_centers", &BoundaryRecord::n_centers)
      .def_readonly("cover_method", &BoundaryRecord::cover_method)
      .def_readonly("certificate", &BoundaryRecord::certificate)
      .def_readonly("chosen", &BoundaryRecord::chosen)
      .def_property_readonly("chosen_center",
                             [](const BoundaryRecord& b) { return ToNumpy(b.chosen_center); })
      .def_readonly("chosen_distance", &BoundaryRecord::chosen_distance)
      .def_readonly("decoded", &BoundaryRecord::decoded)
      .def_readonly("cover_seconds", &BoundaryRecord::cover_seconds)
      .def_readonly("policy_seconds", &BoundaryRecord::policy_seconds)
      .def_readonly("compute_seconds", &BoundaryRecord::compute_seconds)
      .def_readonly("fits_in_delta", &BoundaryRecord::fits_in_delta)
      .def_readonly("plans_not_converged", &BoundaryRecord::plans_not_converged)
      .def_readonly("plan_cost", &BoundaryRecord::plan_cost)
      .def_readonly(
          "region_excess", &BoundaryRecord::region_excess,
          "How far the measured state lay outside the rate region (0 inside or without one).")
      .def_readonly("outside_region", &BoundaryRecord::outside_region)
      .def_readonly("boundary_seconds", &BoundaryRecord::boundary_seconds,
                    "Latency of the boundary call itself (with synchronous plans it includes the "
                    "next N plans).")
      .def_readonly("wait_seconds", &BoundaryRecord::wait_seconds,
                    "Part of boundary_seconds spent waiting for background plans.")
      .def_readonly("asynchronous", &BoundaryRecord::asynchronous,
                    "The next boundary's plans were started in the background.")
      .def_readonly(
          "next_mouth_outside_region", &BoundaryRecord::next_mouth_outside_region,
          "The mouth predicted here for the next boundary is not shown inside the rate region.");

  py::class_<RegionExitRecord>(
      m, "RegionExitRecord",
      "A state or a predicted tube mouth outside the rate region (RobustCoverMpc.region_exits).")
      .def_property_readonly(
          "what", [](const RegionExitRecord& e) { return std::string(ToString(e.what)); },
          "'state' or 'mouth'.")
      .def_readonly("horizon", &RegionExitRecord::horizon)
      .def_readonly("time", &RegionExitRecord::time,
                    "The state's time, or the boundary a mouth is predicted for.")
      .def_property_readonly(
          "point", [](const RegionExitRecord& e) { return ToNumpy(e.point); },
          "The state, or the mouth's centre.")
      .def_readonly("excess", &RegionExitRecord::excess,
                    "A state: its distance outside; a mouth: R - depth of its centre.")
      .def_readonly("radius", &RegionExitRecord::radius, "The mouth's R (0 for a state).");

  py::class_<InHorizonRecord>(m, "InHorizonRecord", R"doc(
One measurement inside a horizon checked against the tube R(s) of Theorem 1,
s = t - t_k (RobustCoverMpc.monitor; run_closed_loop's in-horizon check).)doc")
      .def_readonly("horizon", &InHorizonRecord::horizon,
                    "k of the horizon [t_k, t_k + delta], from 0.")
      .def_readonly("time", &InHorizonRecord::time, "t (absolute).")
      .def_readonly("elapsed", &InHorizonRecord::elapsed, "s = t - t_k, in [0, delta].")
      .def_property_readonly("measured",
                             [](const InHorizonRecord& r) { return ToNumpy(r.measured); })
      .def_property_readonly(
          "nominal", [](const InHorizonRecord& r) { return ToNumpy(r.nominal); },
          "xhat(s): the applied plan integrated to s.")
      .def_readonly("deviation", &InHorizonRecord::deviation,
                    "|measured - nominal| in the tube's norm (|.|_P with a metric).")
      .def_readonly("tube_radius", &InHorizonRecord::tube_radius, "R(s) at the tube rate.")
      .def_readonly("excess", &InHorizonRecord::excess,
                    "deviation - tube_radius (negative inside).")
      .def_readonly("integration_error", &InHorizonRecord::integration_error,
                    "Estimated bound on the nominal state's integration error (step doubling).")
      .def_readonly("tolerance", &InHorizonRecord::tolerance,
                    "The slack: exceeded is excess > tolerance.")
      .def_readonly("exceeded", &InHorizonRecord::exceeded)
      .def_readonly("region_excess", &InHorizonRecord::region_excess)
      .def_readonly("outside_region", &InHorizonRecord::outside_region);

  py::class_<RobustCoverMpc, std::unique_ptr<RobustCoverMpc, ReleasingDelete>>(m, "RobustCoverMpc",
                                                                               R"doc(
The paper's robust cover MPC (Sec. III): during each horizon it covers the
predicted tube mouth with balls of radius eps and plans, on a thread pool,
from every centre; at the boundary it applies the plan of the centre nearest
to the measured state.)doc")
      .def(py::init([](const NominalPolicy& policy, double delta, double eps, double lipschitz,
                       double eps0, double horizon, const std::string& lipschitz_kind,
                       const std::string& cover, const std::string& lattice, std::uint64_t seed,
                       int threads, std::shared_ptr<CoverCache> cache,
                       std::optional<double> tube_rate, std::optional<Region> rate_region,
                       bool asynchronous_plans, const py::object& metric) {
             RobustCoverMpcOptions o;
             o.delta = delta;
             o.horizon = horizon;
             o.eps = eps;
             o.eps0 = eps0;
             o.lipschitz = lipschitz;
             o.lipschitz_kind = lipschitz_kind;
             o.cover = CoverKindArg(cover);
             o.lattice = lattice;
             o.seed = seed;
             o.threads = threads;
             o.cover_cache = std::move(cache);
             o.tube_rate = tube_rate;
             o.rate_region = std::move(rate_region);
             o.asynchronous_plans = asynchronous_plans;
             o.metric = MetricArg(metric);
             o.Validate();
             return std::unique_ptr<RobustCoverMpc, ReleasingDelete>(new RobustCoverMpc(policy, o));
           }),
           py::keep_alive<1, 2>(), py::arg("policy"), py::arg("delta"), py::arg("eps"),
           py::arg("lipschitz"), py::arg("eps0") = 0.0, py::arg("horizon") = 0.0,
           py::arg("lipschitz_kind") = "given", py::arg("cover") = "best",
           py::arg("lattice") = "best", py::arg("seed") = 1, py::arg("threads") = 0,
           py::arg("cover_cache") = nullptr, py::arg("tube_rate") = py::none(),
           py::arg("rate_region") = py::none(), py::arg("asynchronous_plans") = false,
           py::arg("metric") = py::none(), R"doc(
delta: control horizon; eps: radius of the cover balls (the reset tube
radius); lipschitz: L of Theorem 1 for the policy's closed loop; tube_rate:
the rate of the tube radius, e.g. the one-sided constant l of the closed
loop (estimate_one_sided_lipschitz; any sign; None: lipschitz); eps0: the
initial state's uncertainty; horizon: prediction horizon (0: delta); cover:
'centered', 'optimized', 'refined' or 'best'; lattice: a catalog name or
'best'; threads: 0 for all cores; cover_cache: a CoverCache to share covers;
rate_region: the Region the rate holds on (e.g. the estimate's domain): every
state and predicted mouth that leaves it is reported in region_exits (not
acted on); asynchronous_plans: compute the next horizon's plans in the
background, so that boundary returns once the chosen plan is applied (the
next boundary, or wait_for_plans, joins them and raises what the policy
raised there; the records are the same as without it, apart from the
timings); metric: a symmetric positive definite (n, n) matrix P, so that
every deviation, eps, eps0, mu and the rate are in |x|_P = sqrt(x' P x) and
the mouths are covered by ellipsoids (next_cover has ball P; None: the
Euclidean norm). The policy is kept alive by the controller.)doc")
      .def(
          "reset",
          [](RobustCoverMpc& c, const py::object& x0, double t0) {
            const Eigen::VectorXd x = ToVector(x0, "x0", c.policy().system().state_dim());
            py::gil_scoped_release release;
            c.Reset(x, t0);
          },
          py::arg("x0"), py::arg("t0") = 0.0,
          "Starts at x0: computes the covers, plans, precomputes.")
      .def(
          "control",
          [](const RobustCoverMpc& c, double t, const py::object& x) {
            const Eigen::VectorXd xv = ToVector(x, "x", c.policy().system().state_dim());
            py::gil_scoped_release release;
            return c.Control(t, xv);
          },
          py::arg("t"), py::arg("x"),
          "The input at time t of the current horizon for the true state x.")
      .def(
          "boundary",
          [](RobustCoverMpc& c, const py::object& measured) {
            const Eigen::VectorXd x =
                ToVector(measured, "measured", c.policy().system().state_dim());
            py::gil_scoped_release release;
            return c.Boundary(x);
          },
          py::arg("measured"),
          "The boundary t_{k+1}: picks the next plan; returns its BoundaryRecord.")
      .def(
          "wait_for_plans",
          [](RobustCoverMpc& c) {
            py::gil_scoped_release release;
            return c.WaitForPlans();
          },
          "Waits for the next boundary's plans (asynchronous_plans) and raises what the policy "
          "raised; returns "
          "the seconds waited.")
      .def(
          "monitor",
          [](RobustCoverMpc& c, double t, const py::object& measured) {
            const Eigen::VectorXd x =
                ToVector(measured, "measured", c.policy().system().state_dim());
            py::gil_scoped_release release;
            return c.Monitor(t, x);
          },
          py::arg("t"), py::arg("measured"), R"doc(
A measurement at time t in the current horizon [t_k, t_k + delta]: checks
|measured - xhat(t - t_k)| against R(t - t_k) and returns the
InHorizonRecord; an exceedance is also kept in ``exceedances``. Raises
InvalidArgumentError for a t outside the horizon or a measured state of the
wrong size or not finite.)doc")
      .def_property_readonly("exceedances", &RobustCoverMpc::exceedances,
                             "Every monitored measurement since reset that exceeded the tube.")
      .def_property_readonly("monitored", &RobustCoverMpc::monitored,
                             "Measurements monitor checked since reset.")
      .def_property_readonly(
          "region_exits", &RobustCoverMpc::region_exits,
          "Every state and predicted mouth since reset that left the rate region.")
      .def_property_readonly("current_plan", &RobustCoverMpc::current_plan)
      .def_property_readonly("horizon_start", &RobustCoverMpc::horizon_start)
      .def_property_readonly("predicted",
                             [](const RobustCoverMpc& c) { return ToNumpy(c.predicted()); })
      .def_property_readonly("predicted_error", &RobustCoverMpc::predicted_error,
                             "Estimated bound on the integration error of predicted.")
      .def_property_readonly("tube_radius", &RobustCoverMpc::tube_radius)
      .def_property_readonly("steady_bound", &RobustCoverMpc::steady_bound,
                             "R* of (8), at the tube rate.")
      .def_property_readonly("first_bound", &RobustCoverMpc::first_bound,
                             "R1 from eps0, at the tube rate.")
      .def_property_readonly(
          "tube_rate", [](const RobustCoverMpc& c) { return c.options().TubeRate(); },
          "The rate of R: tube_rate if given, else lipschitz.")
      .def_property_readonly("records", &RobustCoverMpc::records)
      .def_property_readonly("violations", &RobustCoverMpc::violations)
      .def_property_readonly("setup_seconds", &RobustCoverMpc::setup_seconds)
      .def_property_readonly("next_cover", &RobustCoverMpc::next_cover)
      .def_property_readonly(
          "metric", [](const RobustCoverMpc& c) { return MetricResult(c.options().metric); },
          "The metric P of the tube's norm ((n, n) array), None when Euclidean.");

  py::class_<Perturbation>(m, "Perturbation",
                           "An additive uncertainty g(t, x, u) of (5) with its claimed bound mu.")
      .def(py::init(&MakePythonPerturbation), py::arg("g"), py::arg("bound"),
           py::arg("name") = "python",
           py::arg("lipschitz") = std::numeric_limits<double>::quiet_NaN(),
           "g(t, x, u) -> (n,) array, a Python function (called under the GIL).")
      .def_readonly("name", &Perturbation::name)
      .def_readonly("bound", &Perturbation::bound)
      .def_readonly("lipschitz", &Perturbation::lipschitz)
      .def(
          "__call__",
          [](const Perturbation& p, double t, const py::object& x, const py::object& u) {
            const Eigen::VectorXd xv = ToVector(x, "x");
            const Eigen::VectorXd uv = ToVector(u, "u");
            if (!p.g) return ToNumpy(Eigen::VectorXd(Eigen::VectorXd::Zero(xv.size())));
            return ToNumpy(p.g(t, xv, uv));
          },
          py::arg("t"), py::arg("x"), py::arg("u"),
          "g(t, x, u) (zeros for the zero perturbation).");
  m.def("zero_perturbation", &ZeroPerturbation, "g = 0 (bound 0).");
  m.def(
      "paper_perturbation",
      [](const py::object& x0, double amplitude) {
        return PaperPerturbation(ToVector(x0, "x0"), amplitude);
      },
      py::arg("x0"), py::arg("amplitude") = 0.1,
      "The paper's Delta = amplitude sin(x0 - x) (Sec. V), bound amplitude (holds while |x - x0| "
      "<= 1).");
  m.def("random_admissible_perturbation", &RandomAdmissiblePerturbation, py::arg("dim"),
        py::arg("mu"), py::arg("lipschitz"), py::arg("seed"), py::arg("modes") = 6,
        "A seeded random smooth field with |g| <= mu everywhere and Lipschitz constant <= "
        "lipschitz.");

  py::class_<HorizonLog>(m, "HorizonLog", "One horizon of the closed loop.")
      .def_readonly("t0", &HorizonLog::t0)
      .def_property_readonly("times", [](const HorizonLog& h) { return ToNumpy(h.times); })
      .def_property_readonly(
          "states", [](const HorizonLog& h) { return StackRows(h.states, 0); }, "(steps, n).")
      .def_property_readonly("nominal", [](const HorizonLog& h) { return StackRows(h.nominal, 0); })
      .def_property_readonly("nominal_times",
                             [](const HorizonLog& h) { return ToNumpy(h.nominal_times); })
      .def_property_readonly(
          "cover_centers", [](const HorizonLog& h) { return ColumnsToRows(h.cover_centers); },
          "(N, n) centres of this horizon's mouth cover.");

  py::class_<ClosedLoopResult>(m, "ClosedLoopResult",
                               "The logs of run_closed_loop (paper Figs. 3 and 4).")
      .def_readonly("horizons", &ClosedLoopResult::horizons)
      .def_readonly("boundaries", &ClosedLoopResult::boundaries)
      .def_readonly("max_boundary_deviation", &ClosedLoopResult::max_boundary_deviation)
      .def_readonly("steady_bound", &ClosedLoopResult::steady_bound)
      .def_readonly("first_bound", &ClosedLoopResult::first_bound)
      .def_readonly("violations", &ClosedLoopResult::violations)
      .def_readonly("max_perturbation", &ClosedLoopResult::max_perturbation)
      .def_readonly("perturbation_bound_exceeded", &ClosedLoopResult::perturbation_bound_exceeded)
      .def_readonly("max_perturbation_tube_norm", &ClosedLoopResult::max_perturbation_tube_norm,
                    "The largest |g| in the tube's norm (|g|_P with a metric).")
      .def_readonly("tube_mu_exceeded", &ClosedLoopResult::tube_mu_exceeded,
                    "max_perturbation_tube_norm > mu: the premise of Theorem 1 failed.")
      .def_readonly("min_clearance", &ClosedLoopResult::min_clearance)
      .def_readonly("collisions", &ClosedLoopResult::collisions)
      .def_readonly("setup_seconds", &ClosedLoopResult::setup_seconds)
      .def_readonly("max_compute_seconds", &ClosedLoopResult::max_compute_seconds)
      .def_readonly("mean_compute_seconds", &ClosedLoopResult::mean_compute_seconds)
      .def_readonly("horizons_over_delta", &ClosedLoopResult::horizons_over_delta)
      .def_property_readonly("final_state",
                             [](const ClosedLoopResult& r) { return ToNumpy(r.final_state); })
      .def_property_readonly(
          "ending", [](const ClosedLoopResult& r) { return std::string(ToString(r.ending)); },
          "'completed', 'stopped' (by stop(x)) or 'simulation_failed'.")
      .def_readonly("termination", &ClosedLoopResult::termination)
      .def_readonly("in_horizon_checks", &ClosedLoopResult::in_horizon_checks,
                    "Points of the true trajectory inside the horizons checked against R(t).")
      .def_readonly("in_horizon_exceedances", &ClosedLoopResult::in_horizon_exceedances,
                    "Every one that exceeded it: a list of InHorizonRecord.")
      .def_readonly("in_horizon_exceedance_count", &ClosedLoopResult::in_horizon_exceedance_count)
      .def_readonly("in_horizon_exceeded_horizons", &ClosedLoopResult::in_horizon_exceeded_horizons,
                    "Horizons with at least one in-horizon exceedance.")
      .def_readonly("lipschitz", &ClosedLoopResult::lipschitz, "L the controller was given.")
      .def_readonly("lipschitz_kind", &ClosedLoopResult::lipschitz_kind, "'given' or 'estimated'.")
      .def_readonly("tube_rate", &ClosedLoopResult::tube_rate,
                    "The rate l of R (L unless a one-sided rate was given).")
      .def_readonly("eps", &ClosedLoopResult::eps)
      .def_readonly("eps0", &ClosedLoopResult::eps0)
      .def_readonly("delta", &ClosedLoopResult::delta)
      .def_readonly("mu", &ClosedLoopResult::mu, "mu of (6), the system's.")
      .def_readonly("cover", &ClosedLoopResult::cover,
                    "The cover kind asked for ('centered', ..., 'best').")
      .def_readonly("lattice", &ClosedLoopResult::lattice, "A catalog name or 'best'.")
      .def_readonly("metric", &ClosedLoopResult::metric,
                    "The norm of the tubes: 'euclidean', or 'P' with a metric.")
      .def_property_readonly(
          "metric_matrix", [](const ClosedLoopResult& r) { return MetricResult(r.metric_matrix); },
          "The metric P ((n, n) array), None when Euclidean.")
      .def_readonly("rate_region", &ClosedLoopResult::rate_region,
                    "The rate region in words ('' without one).")
      .def_readonly("region_exits", &ClosedLoopResult::region_exits, "A list of RegionExitRecord.")
      .def_readonly("region_state_exits", &ClosedLoopResult::region_state_exits)
      .def_readonly("region_mouth_exits", &ClosedLoopResult::region_mouth_exits)
      .def_property_readonly(
          "trajectory",
          [](const ClosedLoopResult& r) {
            std::vector<double> t;
            std::vector<Eigen::VectorXd> x;
            for (const HorizonLog& h : r.horizons) {
              t.insert(t.end(), h.times.begin(), h.times.end());
              x.insert(x.end(), h.states.begin(), h.states.end());
            }
            return py::make_tuple(ToNumpy(t), StackRows(x, r.final_state.size()));
          },
          "(times, states): the true trajectory over all horizons.")
      .def(
          "csv",
          [](const ClosedLoopResult& r, const std::string& table) {
            ClosedLoopTable t;
            if (table == "trajectory")
              t = ClosedLoopTable::kTrajectory;
            else if (table == "nominal")
              t = ClosedLoopTable::kNominal;
            else if (table == "boundaries")
              t = ClosedLoopTable::kBoundaries;
            else if (table == "covers")
              t = ClosedLoopTable::kCovers;
            else if (table == "exceedances")
              t = ClosedLoopTable::kExceedances;
            else
              throw InvalidArgumentError(
                  "table: expected trajectory, nominal, boundaries, covers or exceedances, got '" +
                  table + "'");
            return ClosedLoopCsv(r, t);
          },
          py::arg("table"),
          "The log as CSV text: 'trajectory', 'nominal', 'boundaries', 'covers' or 'exceedances'.")
      .def("json", &ClosedLoopJson, py::arg("with_boundaries") = false, "A JSON summary.");

  m.def(
      "run_closed_loop",
      [](RobustCoverMpc& mpc, const Perturbation& g, const py::object& x0, int horizons,
         const SphereWorld* world, bool log_covers, const py::object& stop, double abs_tol,
         double rel_tol, double max_step, const std::string& on_failure, bool monitor,
         int monitor_points_per_horizon) {
        CheckOnFailure(on_failure);
        ClosedLoopOptions o;
        o.horizons = horizons;
        o.log_covers = log_covers;
        o.monitor = monitor;
        o.monitor_points_per_horizon = monitor_points_per_horizon;
        o.simulation.abs_tol = abs_tol;
        o.simulation.rel_tol = rel_tol;
        o.simulation.max_step = max_step;
        // Ctrl-C: checked at every boundary and, through the plant's
        // integrator, at its steps; the N plans of a boundary are not
        // interrupted (RobustCoverMpc has no hook).
        auto interrupt = std::make_shared<InterruptCheck>();
        std::shared_ptr<PyRef> ref;
        if (!stop.is_none()) ref = std::make_shared<PyRef>(stop);
        o.stop = [ref, interrupt](const Eigen::VectorXd& x) {
          if ((*interrupt)()) return true;
          if (!ref) return false;
          py::gil_scoped_acquire gil;
          return ref->obj(ToNumpy(x)).cast<bool>();
        };
        o.simulation.stop = [interrupt](double, const Eigen::VectorXd&) { return (*interrupt)(); };
        const Eigen::VectorXd x = ToVector(x0, "x0", mpc.policy().system().state_dim());
        ClosedLoopResult r;
        {
          py::gil_scoped_release release;
          r = RunClosedLoop(mpc, g, x, o, world);
        }
        // Before on_failure: an interrupted integration ends the run as a
        // failed simulation, but what happened is the interrupt.
        interrupt->RaiseIfInterrupted();
        if (r.ending == ClosedLoopResult::Ending::kSimulationFailed && on_failure == "raise") {
          const std::string what = "run_closed_loop: " + r.termination;  // before r is moved
          RaiseSimulationError(what, std::move(r));
        }
        return r;
      },
      py::arg("mpc"), py::arg("perturbation"), py::arg("x0"), py::arg("horizons") = 100,
      py::arg("world") = nullptr, py::arg("log_covers") = true, py::arg("stop") = py::none(),
      py::arg("abs_tol") = 1e-9, py::arg("rel_tol") = 1e-9,
      py::arg("max_step") = std::numeric_limits<double>::infinity(),
      py::arg("on_failure") = "raise", py::arg("monitor") = true,
      py::arg("monitor_points_per_horizon") = 0,
      R"doc(
Runs the controller from x0 for ``horizons`` horizons against the true plant
f + g (Dormand-Prince, tolerances abs_tol/rel_tol); ``world`` (optional)
measures clearance; ``stop(x)`` (optional) ends the run at a boundary.
``monitor`` checks every integrator point inside each horizon against R(t)
(``in_horizon_exceedances``); ``monitor_points_per_horizon`` adds that many
equally spaced output times inside each horizon.
Returns a ClosedLoopResult (``ending``: 'completed' or 'stopped'). When the
integration fails (a non-finite state from f or g, a step-size underflow) it
raises SimulationError, whose .result is the partial result;
``on_failure='return'`` returns that result instead (``ending`` is then
'simulation_failed'). The GIL is released; Python callbacks take it.)doc");

  py::class_<SimulationResult>(m, "SimulationResult", "The result of simulate.")
      .def_property_readonly(
          "termination",
          [](const SimulationResult& r) { return std::string(ToString(r.termination)); })
      .def_readonly("message", &SimulationResult::message)
      .def_property_readonly("times", [](const SimulationResult& r) { return ToNumpy(r.times); })
      .def_property_readonly("states",
                             [](const SimulationResult& r) { return StackRows(r.states, 0); })
      .def_property_readonly("inputs",
                             [](const SimulationResult& r) { return StackRows(r.inputs, 0); })
      .def_readonly("max_perturbation", &SimulationResult::max_perturbation)
      .def_readonly("bound_exceeded", &SimulationResult::bound_exceeded)
      .def_readonly("steps", &SimulationResult::steps)
      .def_readonly("evaluations", &SimulationResult::evaluations)
      .def_readonly("seconds", &SimulationResult::seconds)
      .def("brief_report", &SimulationResult::BriefReport,
           "'simulate: completed to t = ..., ... steps'.");
  m.def(
      "simulate",
      [](const System& s, const py::object& control, const Perturbation& g, const py::object& x0,
         double t0, double t1, double abs_tol, double rel_tol, double max_step,
         const std::string& on_failure) {
        CheckOnFailure(on_failure);
        ControlLaw law;
        if (!control.is_none()) {
          if (!PyCallable_Check(control.ptr()))
            throw InvalidArgumentError("control: expected a callable u(t, x)");
          auto ref = std::make_shared<PyRef>(control);
          const int mi = s.input_dim();
          law = [ref, mi](double t, const Eigen::VectorXd& x) {
            py::gil_scoped_acquire gil;
            Eigen::VectorXd u =
                ToVector(ref->obj(t, ToNumpy(x)), "control u(t, x) (returned value)", mi, false);
            return u;
          };
        }
        SimulationOptions o;
        o.abs_tol = abs_tol;
        o.rel_tol = rel_tol;
        o.max_step = max_step;
        const Eigen::VectorXd x = ToVector(x0, "x0", s.state_dim());
        SimulationResult r;
        {
          py::gil_scoped_release release;
          r = Simulate(s, law, g, x, t0, t1, o);
        }
        // Python's simulate sets no stop, so any unfinished run is a failure
        // of the integration.
        const bool failed = r.termination != SimulationResult::Termination::kCompleted &&
                            r.termination != SimulationResult::Termination::kStopped;
        if (failed && on_failure == "raise") {
          const std::string what =
              "simulate: " + std::string(ToString(r.termination)) + ": " + r.message;
          RaiseSimulationError(what, std::move(r));
        }
        return r;
      },
      py::arg("system"), py::arg("control"), py::arg("perturbation"), py::arg("x0"), py::arg("t0"),
      py::arg("t1"), py::arg("abs_tol") = 1e-9, py::arg("rel_tol") = 1e-9,
      py::arg("max_step") = std::numeric_limits<double>::infinity(),
      py::arg("on_failure") = "raise",
      "Integrates xdot = f(x, u) + g(t, x, u), u = control(t, x) (a Python function or None), over "
      "[t0, t1]. "
      "An unfinished integration (a non-finite state, a step-size underflow, the step limit) "
      "raises "
      "SimulationError (.result: the partial SimulationResult) unless on_failure='return'.");
}

}  // namespace

void BindMpc(py::module_& m) {
  BindWorld(m);
  BindTubes(m);
  BindSystems(m);
  BindOcp(m);
  BindController(m);
}

}  // namespace spherecover::python
