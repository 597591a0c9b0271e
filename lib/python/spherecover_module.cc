// Copyright 2026 The spherecover Authors.
// The Python module `spherecover._spherecover` (issue 5, docs/python.md):
// errors, lattices and the catalog, closest-point decoders, ball covers,
// refinement and certificates, cover and lattice files. The mpc module
// (systems, tubes, the robust cover MPC) is bound in mpc_bindings.cc.
//
// The docstrings are the Python API reference. Arrays follow one rule: a
// batch of points is a (count, dim) C-ordered float64 array; centres of a
// cover, which the C++ library keeps as dim x N columns, are returned as
// (N, dim) rows. Every function that may run for long (batched decoding,
// covers, certificates, refinement) releases the GIL while it computes.
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "conversions.h"
// The lattice covers' cost model, which the library keeps private
// (lib/src/cover/placement.cc); the bindings refuse with it as the program does.
#include "spherecover/core/data_dir.h"
#include "spherecover/core/error.h"
#include "spherecover/cover/ball_cover.h"
#include "spherecover/cover/certificate.h"
#include "spherecover/cover/cover_io.h"
#include "spherecover/cover/fewest_cover.h"
#include "spherecover/cover/lattice_cover.h"
#include "spherecover/cover/nearest_center.h"
#include "spherecover/cover/refine.h"
#include "spherecover/cover/shell_cover.h"
#include "spherecover/lattice/catalog.h"
#include "spherecover/lattice/closest_point.h"
#include "spherecover/lattice/covering_radius.h"
#include "spherecover/lattice/enumeration.h"
#include "spherecover/lattice/lattice.h"
#include "spherecover/lattice/lattice_io.h"

namespace spherecover::python {
namespace {

// ---------------------------------------------------------------------------
// Errors. The library throws InvalidArgumentError (misuse: a value outside a
// contract), DataFileError (a file that cannot be read or fails validation)
// and OverflowError; their messages name the argument (or file and field)
// and the value. They become spherecover.InvalidArgumentError (a
// ValueError), spherecover.DataFileError (an OSError and a ValueError, like
// io.UnsupportedOperation, with .file and .field) and Python's
// OverflowError. A plain std::invalid_argument stays pybind11's ValueError.

PyObject* g_invalid_argument = nullptr;
PyObject* g_data_file = nullptr;

void BindErrors(py::module_& m) {
  g_invalid_argument = PyErr_NewExceptionWithDoc(
      "spherecover.InvalidArgumentError",
      "A value outside a function's contract (eps <= 0, NaN, a wrong shape, a Gram matrix that is\n"
      "not positive definite). A ValueError; the message names the argument and the value.",
      PyExc_ValueError, nullptr);
  py::tuple bases = py::make_tuple(py::handle(PyExc_OSError), py::handle(PyExc_ValueError));
  g_data_file = PyErr_NewExceptionWithDoc(
      "spherecover.DataFileError",
      "A data file (lattice or cover file) could not be read or failed validation. Both an\n"
      "OSError and a ValueError; .file and .field say where, and str() is\n"
      "\"<file>: field '<field>': <reason>\".",
      bases.ptr(), nullptr);
  if (g_invalid_argument == nullptr || g_data_file == nullptr) throw py::error_already_set();
  // The module keeps a reference; the globals stay valid for its lifetime.
  m.attr("InvalidArgumentError") = py::handle(g_invalid_argument);
  m.attr("DataFileError") = py::handle(g_data_file);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const DataFileError& e) {
      py::object exc = py::reinterpret_borrow<py::object>(g_data_file)(e.what());
      exc.attr("file") = e.file();
      exc.attr("field") = e.field();
      PyErr_SetObject(g_data_file, exc.ptr());
    } catch (const InvalidArgumentError& e) {
      PyErr_SetString(g_invalid_argument, e.what());
    } catch (const OverflowError& e) {
      PyErr_SetString(PyExc_OverflowError, e.what());
    }
  });
}

// ---------------------------------------------------------------------------
// Lattices and the catalog.

// A name ("A2*", "best", an alias) resolved in the catalog, or a Lattice.
// The catalog is a process-wide immutable cache, so a reference into it
// stays valid; a Lattice argument is referenced for the call only.
const Lattice& ResolveLattice(const py::handle& obj, int dim) {
  if (py::isinstance<Lattice>(obj)) return obj.cast<const Lattice&>();
  if (!py::isinstance<py::str>(obj))
    throw InvalidArgumentError("lattice: expected a catalog name or a spherecover.Lattice, got " +
                               std::string(Py_TYPE(obj.ptr())->tp_name));
  return Catalog::Default().Resolve(obj.cast<std::string>(), dim);
}

std::optional<std::string> ExactString(const std::optional<Rational>& r) {
  if (!r) return std::nullopt;
  return r->ToString();
}

// A user lattice from a floating Gram matrix, with its minimal norm and
// covering radius established by the catalog's own path
// (BuildCatalogLattice): exactly from the Voronoi cell for dim <= 8,
// otherwise the adversarial lower bound (which lattice covers refuse).
Lattice UserLattice(const py::handle& gram_obj, const std::string& name, bool certify) {
  const RowMatrix gram = ToMatrix(gram_obj, "gram");
  if (gram.rows() != gram.cols() || gram.rows() < 1) {
    std::ostringstream os;
    os << "gram: expected a square matrix, got shape (" << gram.rows() << ", " << gram.cols()
       << ")";
    throw InvalidArgumentError(os.str());
  }
  Lattice lattice(name, Eigen::MatrixXd(gram));
  if (!certify) return lattice;
  CatalogEntry entry;
  entry.name = name;
  entry.build = [lattice]() { return lattice; };
  entry.method = lattice.dim() <= 8 ? RadiusMethod::kVoronoi : RadiusMethod::kLowerBound;
  entry.source = "user Gram matrix (Python)";
  py::gil_scoped_release release;
  return BuildCatalogLattice(entry);
}

// A decoder with, when built from a lattice, a copy of that lattice for the
// coefficients of decoded points.
struct PyDecoder {
  std::shared_ptr<const ClosestPointDecoder> decoder;
  std::optional<Lattice> lattice;
};

py::object Closest(const PyDecoder& d, const py::handle& points, bool coefficients) {
  bool one_d = false;
  const int n = d.decoder->dim();
  RowMatrix x = ToPoints(points, "points", n, &one_d);
  // Closest() rounds in doubles, exactly below 2^46 (closest_point.h):
  // checked here, with the GIL, so that the loop below may skip the checks.
  const double kLimit = std::ldexp(1.0, 46);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (std::abs(x.data()[i]) >= kLimit) {
      std::ostringstream os;
      os << "points[" << i / n << ", " << i % n << "] = " << x.data()[i]
         << " has magnitude >= 2^46";
      throw InvalidArgumentError(os.str());
    }
  }
  if (coefficients && !d.lattice)
    throw InvalidArgumentError(
        "coefficients: this decoder was not built from a Lattice (natural coordinates)");
  RowMatrix out(x.rows(), n);
  Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> coeff;
  {
    py::gil_scoped_release release;
    for (Eigen::Index i = 0; i < x.rows(); ++i)
      d.decoder->ClosestUnchecked(x.row(i).data(), out.row(i).data());
    if (coefficients) {
      coeff.resize(x.rows(), n);
      for (Eigen::Index i = 0; i < x.rows(); ++i) {
        const Eigen::VectorXd c = d.lattice->Coefficients(out.row(i).transpose());
        for (int j = 0; j < n; ++j) coeff(i, j) = std::llround(c[j]);
      }
    }
  }
  py::object p = PointsResult(out, one_d);
  if (!coefficients) return p;
  py::array_t<std::int64_t> c =
      one_d ? py::array_t<std::int64_t>(static_cast<py::ssize_t>(n))
            : py::array_t<std::int64_t>(std::vector<py::ssize_t>{static_cast<py::ssize_t>(x.rows()),
                                                                 static_cast<py::ssize_t>(n)});
  std::copy(coeff.data(), coeff.data() + coeff.size(), c.mutable_data());
  return py::make_tuple(p, c);
}

void BindLattices(py::module_& m) {
  py::class_<Lattice>(m, "Lattice", R"doc(
A full-rank lattice in R^n given by its Gram matrix G = B'B.

Points are in the Cholesky frame: ``basis`` is upper triangular and its
columns are the basis vectors. Catalog lattices (``spherecover.lattice``)
carry a certified covering radius; ``Lattice(gram)`` builds your own.)doc")
      .def(py::init([](const py::object& gram, const std::string& name, bool certify) {
             return UserLattice(gram, name, certify);
           }),
           py::arg("gram"), py::arg("name") = "user", py::arg("certify") = true, R"doc(
A lattice from a symmetric positive definite Gram matrix (n x n floats).

The matrix is validated (square, finite, symmetric to 1e-12 relative,
positive definite); a violation raises InvalidArgumentError naming it. With
``certify`` (the default) the minimal norm and the covering radius are
established as for the catalog: exactly from the Voronoi cell for n <= 8
(certificate "computed"), otherwise an adversarial lower bound
(certificate "lower_bound", which lattice_cover refuses).)doc")
      .def_property_readonly("name", &Lattice::name, "Catalog name (or the name given).")
      .def_property_readonly("dim", &Lattice::dim, "Dimension n.")
      .def_property_readonly(
          "gram", [](const Lattice& l) { return ToNumpy(RowMatrix(l.gram())); },
          "Gram matrix G (n x n floats).")
      .def_property_readonly(
          "exact_gram",
          [](const Lattice& l) -> py::object {
            if (!l.exact_gram()) return py::none();
            const RationalMatrix& g = *l.exact_gram();
            py::list rows;
            for (int i = 0; i < g.rows(); ++i) {
              py::list row;
              for (int j = 0; j < g.cols(); ++j) row.append(g(i, j).ToString());
              rows.append(row);
            }
            return std::move(rows);
          },
          "The exact Gram matrix as lists of rational strings (\"-1/3\"), or None.")
      .def_property_readonly(
          "basis", [](const Lattice& l) { return ToNumpy(RowMatrix(l.basis())); },
          "Upper-triangular basis B (columns are basis vectors), B'B = gram.")
      .def_property_readonly("det", &Lattice::det, "Determinant of the Gram matrix.")
      .def_property_readonly(
          "min_norm", [](const Lattice& l) { return l.min_norm(); },
          "Squared length of a shortest nonzero vector, or None.")
      .def_property_readonly(
          "covering_radius",
          [](const Lattice& l) -> std::optional<double> {
            if (!l.covering_radius() ||
                l.covering_radius()->certificate == RadiusCertificate::kUnknown)
              return std::nullopt;
            return std::sqrt(l.covering_radius()->squared);
          },
          "Covering radius rho at the stored scale (see covering_radius_certificate), or None.")
      .def_property_readonly(
          "covering_radius_certificate",
          [](const Lattice& l) -> py::object {
            if (!l.covering_radius()) return py::none();
            const CoveringRadius& c = *l.covering_radius();
            py::dict d;
            d["squared"] = c.squared;
            d["squared_exact"] = ExactString(c.squared_exact);
            d["certificate"] = ToString(c.certificate);
            d["deep_hole"] = ToNumpy(c.deep_hole);
            d["source"] = c.source;
            return std::move(d);
          },
          "How rho is known: dict with squared, squared_exact (rational string or None),\n"
          "certificate ('computed', 'literature', 'lower_bound', 'unknown'), deep_hole, source.")
      .def_property_readonly("thickness", &Lattice::thickness,
                             "Theta = V_n rho^n / sqrt(det), or None without a certified radius.")
      .def_property_readonly("normalized_thickness", &Lattice::normalized_thickness,
                             "Theta / V_n, or None.")
      .def_property_readonly("aliases", &Lattice::aliases,
                             "Other catalog names (e.g. 'hexagonal' for A2*).")
      .def_property_readonly("construction", &Lattice::construction, "How the lattice was built.")
      .def_property_readonly(
          "family", [](const Lattice& l) { return std::string(ToString(l.family())); },
          "Fast-decoder family ('generic', 'Zn', 'An*', 'E8', ...).")
      .def(
          "coefficients",
          [](const Lattice& l, const py::object& x) {
            return ToNumpy(l.Coefficients(ToVector(x, "x", l.dim())));
          },
          py::arg("x"), "Coefficients c with basis @ c = x (floats).")
      .def("to_json", &LatticeToJson, "The spherecover-lattice/1 JSON text of this lattice.")
      .def("to_nebe_sloane", &LatticeToNebeSloane, py::arg("lower_triangle") = false,
           "The Nebe-Sloane '%GRAM' text of this lattice.")
      .def("__repr__", [](const Lattice& l) {
        std::ostringstream os;
        os << "<spherecover.Lattice " << l.name() << " dim=" << l.dim();
        if (l.thickness()) os << " thickness=" << *l.thickness();
        os << '>';
        return os.str();
      });

  m.def(
      "catalog",
      [](std::optional<int> dim) {
        std::vector<std::string> names;
        for (const Lattice& l : Catalog::Default().lattices())
          if (!dim || l.dim() == *dim) names.push_back(l.name());
        return names;
      },
      py::arg("dim") = py::none(), R"doc(
Names of the catalog's lattices (all, or those of dimension ``dim``), in the
catalog's order. Aliases are listed by ``Lattice.aliases``.)doc");
  m.def(
      "lattice",
      [](const std::string& name, std::optional<int> dim) {
        if (name == "best" && !dim) throw InvalidArgumentError("lattice: name 'best' needs dim");
        return Catalog::Default().Resolve(name, dim.value_or(0));
      },
      py::arg("name"), py::arg("dim") = py::none(), R"doc(
A catalog lattice by name or alias ('A2*', 'hexagonal', 'E8', 'Leech', ...),
or 'best' with ``dim`` (the thinnest certified covering of that dimension).
Unknown names raise InvalidArgumentError listing close names.)doc");
  m.def(
      "best_covering", [](int n) { return best_covering(n); }, py::arg("n"),
      "The thinnest lattice covering the catalog certifies in dimension n (1 <= n <= 24).");
  m.def(
      "best_known_covering_record",
      [](int n) {
        const CoveringRecord r = BestKnownCoveringRecord(n);
        py::dict d;
        d["dim"] = r.dim;
        d["thickness"] = r.thickness;
        d["lattice"] = r.lattice;
        d["source"] = r.source;
        return d;
      },
      py::arg("n"),
      "The literature's thinnest lattice covering of dimension n (an independent oracle): dict.");
  m.def("read_lattice", &ReadLatticeFile, py::arg("path"), py::call_guard<py::gil_scoped_release>(),
        "Reads a lattice file (spherecover-lattice/1 JSON or Nebe-Sloane %GRAM); DataFileError on "
        "failure.");
  m.def("lattice_from_json", &LatticeFromJson, py::arg("text"), py::arg("file") = "<memory>",
        "Parses and validates spherecover-lattice/1 text (DataFileError naming the field).");
  m.def(
      "voronoi_cell",
      [](const Lattice& l, int max_dim) {
        VoronoiOptions o;
        o.max_dim = max_dim;
        VoronoiCellSummary s;
        {
          py::gil_scoped_release release;
          s = ComputeVoronoiCell(l, o);
        }
        py::dict d;
        d["dim"] = s.dim;
        d["relevant_vectors"] = s.num_relevant_vectors;
        d["vertices"] = s.num_vertices;
        d["covering_radius"] = std::sqrt(s.covering_radius_squared);
        d["covering_radius_squared"] = s.covering_radius_squared;
        d["covering_radius_squared_exact"] = ExactString(s.covering_radius_squared_exact);
        d["deep_hole"] = ToNumpy(s.deep_hole);
        d["deep_hole_vertices"] = s.num_deep_hole_vertices;
        d["seconds"] = s.seconds;
        d["method"] = s.method;
        return d;
      },
      py::arg("lattice"), py::arg("max_dim") = 8,
      "The exact Voronoi cell (n <= max_dim): dict with the covering radius, deep hole, vertex "
      "count.");
  m.def(
      "delaunay_certificate",
      [](const Lattice& l, bool check_every_simplex, int max_dim) {
        DelaunayCertificateOptions o;
        o.max_dim = max_dim;
        o.check_every_simplex = check_every_simplex;
        DelaunayCertificate c;
        {
          py::gil_scoped_release release;
          c = CertifyCoveringRadiusByDelaunay(l, o);
        }
        py::dict d;
        d["certified"] = c.certified;
        d["failure"] = c.failure;
        d["dim"] = c.dim;
        d["simplex_classes"] = c.num_simplex_classes;
        d["facet_classes"] = c.num_facet_classes;
        d["deep_hole_classes"] = c.num_deep_hole_classes;
        d["points_decided"] = c.num_points_decided;
        d["covering_radius"] = std::sqrt(c.covering_radius_squared);
        d["covering_radius_squared"] = c.covering_radius_squared;
        d["covering_radius_squared_exact"] = c.covering_radius_squared_text;
        d["deep_hole"] = ToNumpy(c.deep_hole);
        d["seconds"] = c.seconds;
        d["method"] = c.method;
        return d;
      },
      py::arg("lattice"), py::arg("check_every_simplex") = false, py::arg("max_dim") = 10,
      "The covering radius proved from a Delaunay triangulation (exact): dict; 'certified' is "
      "False, "
      "with 'failure', when the floating witness does not prove it (use voronoi_cell then).");
  m.def(
      "adversarial_covering_search",
      [](const Lattice& l, std::int64_t random_starts, int ascent_iterations, std::uint64_t seed) {
        AdversarialOptions o{random_starts, ascent_iterations, seed};
        AdversarialResult r;
        {
          py::gil_scoped_release release;
          const auto decoder = MakeDecoder(l);
          r = AdversarialCoveringSearch(l, *decoder, o);
        }
        py::dict d;
        d["max_distance"] = std::sqrt(r.max_distance_squared);
        d["point"] = ToNumpy(r.point);
        d["samples"] = r.samples;
        d["seed"] = r.seed;
        return d;
      },
      py::arg("lattice"), py::arg("random_starts") = 2000, py::arg("ascent_iterations") = 200,
      py::arg("seed") = 1,
      "A lower bound on the covering radius (random starts plus local ascent): dict.");

  py::class_<PyDecoder>(m, "Decoder", R"doc(
An exact closest-point decoder: for every query the returned lattice point is
a nearest one. Immutable; safe to share between threads.)doc")
      .def_property_readonly(
          "dim", [](const PyDecoder& d) { return d.decoder->dim(); }, "Query dimension.")
      .def_property_readonly(
          "name", [](const PyDecoder& d) { return d.decoder->name(); },
          "'generic', 'Zn', 'Dn', 'Dn*', 'An', 'An*', 'E8' or 'Leech-hexacode'.")
      .def("closest", &Closest, py::arg("points"), py::arg("coefficients") = false, R"doc(
Nearest lattice points of a batch: ``points`` is (m, n) (or one point (n,)),
the result has the same shape. With ``coefficients=True`` returns
``(points, coeffs)``, coeffs the integer (int64) coordinates in the basis.
NaN, inf, entries >= 2^46 in magnitude and wrong shapes raise
InvalidArgumentError. The loop runs without the GIL.)doc")
      .def("__repr__", [](const PyDecoder& d) {
        return "<spherecover.Decoder " + d.decoder->name() +
               " dim=" + std::to_string(d.decoder->dim()) + ">";
      });
  m.def(
      "decoder",
      [](const py::object& lat) {
        const Lattice& l = ResolveLattice(lat, 0);
        return PyDecoder{std::shared_ptr<const ClosestPointDecoder>(MakeDecoder(l)), l};
      },
      py::arg("lattice"), R"doc(
The fastest exact decoder of a lattice (a Lattice or a catalog name), in its
Cholesky frame: the closed-form decoder of its family where it applies,
otherwise the generic one.)doc");
  m.def(
      "generic_decoder",
      [](const py::object& lat) {
        const Lattice& l = ResolveLattice(lat, 0);
        return PyDecoder{std::shared_ptr<const ClosestPointDecoder>(MakeGenericDecoder(l)), l};
      },
      py::arg("lattice"),
      "The generic exact decoder (Schnorr-Euchner enumeration, Agrell et al. 2002) in the Cholesky "
      "frame.");
  m.def(
      "family_decoder",
      [](const std::string& family, int n) {
        std::unique_ptr<ClosestPointDecoder> d;
        if (family == "Zn")
          d = MakeZnDecoder(n);
        else if (family == "Dn")
          d = MakeDnDecoder(n);
        else if (family == "Dn*")
          d = MakeDnStarDecoder(n);
        else if (family == "An")
          d = MakeAnDecoder(n);
        else if (family == "An*")
          d = MakeAnStarDecoder(n);
        else if (family == "E8")
          d = MakeE8Decoder();
        else if (family == "Leech")
          d = MakeLeechDecoder();
        else
          throw InvalidArgumentError("family: '" + family +
                                     "' is not one of Zn, Dn, Dn*, An, An*, E8, Leech");
        return PyDecoder{std::shared_ptr<const ClosestPointDecoder>(std::move(d)), std::nullopt};
      },
      py::arg("family"), py::arg("n") = 8, R"doc(
A closed-form decoder in natural coordinates (SPLAG ch. 20): 'Zn', 'Dn', 'Dn*'
(R^n), 'An', 'An*' (R^(n+1), projected onto sum x = 0), 'E8', 'Leech' (n
ignored). Scales as in spherecover/lattice/closest_point.h.)doc");
}

// ---------------------------------------------------------------------------
// Covers, certificates, refinement, files.

Ball MakeBall(const py::object& center, double radius, const py::object& P) {
  Ball b;
  b.center = ToVector(center, "center");
  b.radius = radius;
  if (!P.is_none()) b.P = Eigen::MatrixXd(ToMatrix(P, "P", b.dim(), b.dim()));
  b.Validate();
  return b;
}

// The ball of lattice_cover and friends: `center` given, or the origin of
// dimension `dim`.
Ball BallArgs(const py::object& dim, const py::object& center, double radius, const py::object& P) {
  if (center.is_none()) {
    if (dim.is_none()) throw InvalidArgumentError("dim: give dim or center");
    const int n = dim.cast<int>();
    if (n < 1) throw InvalidArgumentError("dim: must be >= 1, got " + std::to_string(n));
    return MakeBall(py::cast(Eigen::VectorXd(Eigen::VectorXd::Zero(n))), radius, P);
  }
  Ball b = MakeBall(center, radius, P);
  if (!dim.is_none() && dim.cast<int>() != b.dim())
    throw InvalidArgumentError("dim: " + std::to_string(dim.cast<int>()) +
                               " differs from the centre's size " + std::to_string(b.dim()));
  return b;
}

LatticeCoverOptions CoverOptions(const std::string& placement, std::uint64_t seed, int starts,
                                 std::int64_t max_points, const py::object& anchor) {
  LatticeCoverOptions o;
  if (placement == "centered" || placement == "centred")
    o.placement = LatticeCoverOptions::Placement::kCentered;
  else if (placement == "optimized" || placement == "optimised")
    o.placement = LatticeCoverOptions::Placement::kOptimized;
  else if (placement == "anchored")
    o.placement = LatticeCoverOptions::Placement::kAnchored;
  else
    throw InvalidArgumentError("placement: expected 'centered', 'optimized' or 'anchored', got '" +
                               placement + "'");
  if (!anchor.is_none()) o.anchor = anchor.cast<Eigen::VectorXd>();
  o.seed = seed;
  o.optimization_starts = starts;
  o.max_points = max_points;
  std::string why;
  if (!o.IsValid(&why)) throw InvalidArgumentError(why);
  return o;
}

// The program's caps on a lattice cover (README.md): a cover of at most 5e7
// candidates (about 10 GB of centres; a larger max_points ran to
// MemoryError), which the library leaves to its caller, and a clip and
// offset search estimated within an hour (a large optimization_starts, or
// the optimised placement in 8-D at R/eps = 4, ran for hours), which the
// library also refuses (LatticeCoverOptions::max_seconds); checked here
// first for a message in the bindings' own terms.
void CheckLatticeCoverCost(const Ball& ball, double eps, const Lattice& lattice,
                           const LatticeCoverOptions& o, bool builds_cover) {
  constexpr std::int64_t kMaxPoints = 50'000'000;
  if (builds_cover && o.max_points > kMaxPoints) {
    throw InvalidArgumentError("max_points: at most " + std::to_string(kMaxPoints) +
                               " (about 10 GB of centres), got " + std::to_string(o.max_points));
  }
  const double seconds = spherecover::LatticeCoverSeconds(ball, eps, lattice, o, builds_cover);
  if (seconds > spherecover::kMaxLatticeCoverSeconds) {
    std::ostringstream os;
    os.precision(2);
    os << "lattice cover of radius " << ball.radius << " at eps " << eps << " in dimension "
       << ball.dim() << " with placement '" << ToString(o.placement) << "', optimization_starts "
       << o.optimization_starts << " and max_points " << o.max_points << " would take about "
       << seconds << " s (estimate; the limit is " << spherecover::kMaxLatticeCoverSeconds
       << " s): use a larger eps, fewer optimization_starts "
       << "or placement 'centered'";
    throw InvalidArgumentError(os.str());
  }
}

RefineOptions MakeRefineOptions(int starts, int max_iterations, std::uint64_t seed, int hops,
                                int chains = RefineOptions{}.chains) {
  RefineOptions o;
  o.starts = starts;
  o.hops = hops;
  o.chains = chains;
  o.max_iterations = max_iterations;
  o.seed = seed;
  std::string why;
  if (!o.IsValid(&why)) throw InvalidArgumentError(why);
  return o;
}

EmpiricalOptions MakeEmpiricalOptions(std::int64_t samples, int ascent_starts, std::uint64_t seed) {
  EmpiricalOptions o;
  o.samples = samples;
  o.ascent_starts = ascent_starts;
  o.seed = seed;
  std::string why;
  if (!o.IsValid(&why)) throw InvalidArgumentError(why);
  return o;
}

void BindCovers(py::module_& m) {
  py::class_<Ball>(m, "Ball", R"doc(
The set to cover: the ball B(center, radius), or with P (SPD, dim x dim) the
ellipsoid {x : (x-c)' P (x-c) <= radius^2} with distances in |x|_P.)doc")
      .def(py::init(&MakeBall), py::arg("center"), py::arg("radius"), py::arg("P") = py::none(),
           "Validated: finite centre, radius finite and > 0, P symmetric positive definite.")
      .def_property_readonly("center", [](const Ball& b) { return ToNumpy(b.center); })
      .def_property_readonly("radius", [](const Ball& b) { return b.radius; })
      .def_property_readonly(
          "P",
          [](const Ball& b) -> py::object {
            if (b.euclidean()) return py::none();
            return ToNumpy(RowMatrix(b.P));
          },
          "None for the Euclidean norm.")
      .def_property_readonly("dim", &Ball::dim)
      .def_property_readonly("euclidean", &Ball::euclidean)
      .def("__repr__", [](const Ball& b) {
        std::ostringstream os;
        os << "<spherecover.Ball dim=" << b.dim() << " radius=" << b.radius
           << (b.euclidean() ? "" : " ellipsoid") << '>';
        return os.str();
      });

  py::class_<Certificate>(m, "Certificate", R"doc(
How a cover was checked: kind ('lattice', 'exact', 'empirical', 'shell', 'none'),
covered (max_gap <= eps), max_gap (the largest distance from a point of the
ball to its nearest centre that the check found: exact for 'exact', a lower
bound for 'empirical'), witness (a point attaining it; when
witness_attains_gap is False, as for a shell cover on a code whose angle is
only bounded, the deepest point known, whose gap is smaller), samples, seed
and a one-line method.)doc")
      .def_property_readonly("kind",
                             [](const Certificate& c) { return std::string(ToString(c.kind)); })
      .def_readonly("covered", &Certificate::covered)
      .def_readonly("max_gap", &Certificate::max_gap)
      .def_property_readonly("witness", [](const Certificate& c) { return ToNumpy(c.witness); })
      .def_readonly("witness_attains_gap", &Certificate::witness_attains_gap)
      .def_readonly("samples", &Certificate::samples)
      .def_readonly("seed", &Certificate::seed)
      .def_readonly("method", &Certificate::method)
      .def(
          "brief_report", [](const Certificate& c, double eps) { return BriefReport(c, eps); },
          py::arg("eps"), "'exact: covered, max_gap = ... (eps = ...) at (..)'.")
      .def("__repr__", [](const Certificate& c) {
        std::ostringstream os;
        os << "<spherecover.Certificate " << ToString(c.kind)
           << (c.covered ? " covered" : " NOT covered") << " max_gap=" << c.max_gap << '>';
        return os.str();
      });

  py::class_<BallCover>(m, "BallCover", R"doc(
A cover of a ball by equal balls of radius eps: ``centers`` is (N, dim), with
its ``certificate``, ``method`` ('lattice:A2*:centered', 'refined', ...) and
``lattice`` (catalog name of a lattice cover, else '').)doc")
      .def(py::init([](const Ball& ball, double eps, const py::object& centers) {
             BallCover c;
             c.ball = ball;
             c.eps = eps;
             c.centers = ToMatrix(centers, "centers", -1, ball.dim()).transpose();
             c.method = "python";
             return c;
           }),
           py::arg("ball"), py::arg("eps"), py::arg("centers"),
           "A cover from your own centres ((N, dim) array), uncertified: check it with "
           "verify_cover.")
      .def_property_readonly("ball", [](const BallCover& c) { return c.ball; })
      .def_readonly("eps", &BallCover::eps)
      .def_property_readonly(
          "centers", [](const BallCover& c) { return ColumnsToRows(c.centers); },
          "(N, dim) array of the centres.")
      .def_property_readonly("certificate", [](const BallCover& c) { return c.certificate; })
      .def_readonly("method", &BallCover::method)
      .def_readonly("lattice", &BallCover::lattice)
      .def_property_readonly("count", &BallCover::count, "N, the number of centres.")
      .def_property_readonly("dim", [](const BallCover& c) { return c.ball.dim(); })
      .def_property_readonly(
          "is_lattice_cover", [](const BallCover& c) { return c.frame.valid(); },
          "True when the centres are a clipped scaled lattice (one decode finds the nearest).")
      .def("__len__", &BallCover::count)
      .def(
          "to_json",
          [](const BallCover& c, const std::string& command, std::uint64_t seed) {
            return CoverToJson(c, Provenance{command, "", seed});
          },
          py::arg("command") = "python", py::arg("seed") = 0, "spherecover-cover/1 JSON text.")
      .def("__repr__", [](const BallCover& c) {
        std::ostringstream os;
        os << "<spherecover.BallCover N=" << c.count() << " dim=" << c.ball.dim()
           << " radius=" << c.ball.radius << " eps=" << c.eps << " method=" << c.method
           << " certificate=" << ToString(c.certificate.kind) << '>';
        return os.str();
      });

  m.def(
      "lattice_cover",
      [](double radius, double eps, const py::object& dim, const py::object& center,
         const py::object& lattice, const std::string& placement, std::uint64_t seed,
         const py::object& P, int optimization_starts, std::int64_t max_points,
         const py::object& anchor) {
        const Ball ball = BallArgs(dim, center, radius, P);
        const LatticeCoverOptions o =
            CoverOptions(placement, seed, optimization_starts, max_points, anchor);
        const Lattice& l = ResolveLattice(lattice, ball.dim());
        CheckLatticeCoverCost(ball, eps, l, o, /*builds_cover=*/true);
        py::gil_scoped_release release;
        return MakeLatticeCover(ball, eps, l, o);
      },
      py::arg("radius"), py::arg("eps"), py::arg("dim") = py::none(),
      py::arg("center") = py::none(), py::arg("lattice") = "best",
      py::arg("placement") = "centered", py::arg("seed") = 1, py::arg("P") = py::none(),
      py::arg("optimization_starts") = 24, py::arg("max_points") = 5000000,
      py::arg("anchor") = py::none(), R"doc(
The lattice cover of B(center, radius) (or of the ball of dimension ``dim`` at
the origin) at radius ``eps`` (paper Sec. III-B): the lattice scaled to
covering radius eps, placed ('centered': a lattice point at the centre, the
paper's Fig. 2; 'optimized': the offset minimising N, seeded; 'anchored': a
lattice point at ``anchor``, default the origin, so that covers of different
balls share one fixed lattice) and clipped
conservatively. ``lattice`` is a catalog name, 'best' or a Lattice. The
certificate is 'lattice' (by construction). Raises InvalidArgumentError for
eps <= 0 or non-finite, an invalid ball, more than max_points candidates,
max_points above 5e7, or an estimated time (the clip and the offset search)
above an hour, as the program does.)doc");
  m.def(
      "count_lattice_cover",
      [](double radius, double eps, const py::object& dim, const py::object& center,
         const py::object& lattice, const std::string& placement, std::uint64_t seed,
         const py::object& P, std::int64_t max_points, const py::object& anchor,
         std::int64_t estimate_paths) {
        const Ball ball = BallArgs(dim, center, radius, P);
        LatticeCoverOptions o = CoverOptions(placement, seed, 24, max_points, anchor);
        o.estimate_paths = estimate_paths;
        std::string why;
        if (!o.IsValid(&why)) throw InvalidArgumentError(why);
        const Lattice& l = ResolveLattice(lattice, ball.dim());
        CheckLatticeCoverCost(ball, eps, l, o, /*builds_cover=*/false);
        LatticeCoverCount c;
        {
          py::gil_scoped_release release;
          c = CountLatticeCover(ball, eps, l, o);
        }
        return py::make_tuple(c.count, c.exact, c.method, c.standard_error);
      },
      py::arg("radius"), py::arg("eps"), py::arg("dim") = py::none(),
      py::arg("center") = py::none(), py::arg("lattice") = "best",
      py::arg("placement") = "centered", py::arg("seed") = 1, py::arg("P") = py::none(),
      py::arg("max_points") = 5000000, py::arg("anchor") = py::none(),
      py::arg("estimate_paths") = 4000, R"doc(
The number of centres lattice_cover would give, without listing them:
``(count, exact, method, standard_error)``. exact is False for the estimate
used when the candidates exceed max_points: estimate_paths random descents of
the enumeration tree (standard error given; 0 selects the volume formula,
which has none).)doc");

  m.def(
      "shell_cover",
      [](double radius, double eps, const py::object& dim, const py::object& center,
         const py::object& P, std::int64_t max_centres) {
        const Ball ball = BallArgs(dim, center, radius, P);
        ShellCoverOptions o;
        o.max_centres = max_centres;
        py::gil_scoped_release release;
        return MakeShellCover(ball, eps, o);
      },
      py::arg("radius"), py::arg("eps"), py::arg("dim") = py::none(),
      py::arg("center") = py::none(), py::arg("P") = py::none(), py::arg("max_centres") = 1000000,
      R"doc(
The shell cover of the ball (or ellipsoid, with P) at radius eps: centres on a
scaled spherical code of certified covering angle (simplex, cross-polytope,
D_n roots, E8 roots), with a central ball where it helps; the fewest centres
of any code with at most max_centres points that covers the ratio. The
certificate is 'shell' (by construction, any dimension; docs/theory.md
section 4a). Raises InvalidArgumentError beyond every code's reach, naming
the largest ratio covered.)doc");
  m.def(
      "fewest_cover",
      [](double radius, double eps, const py::object& dim, const py::object& center,
         const py::object& P, const std::string& placement, std::uint64_t seed,
         std::int64_t max_points, bool refine, int starts, int hops,
         bool count_only) -> py::object {
        const Ball ball = BallArgs(dim, center, radius, P);
        FewestCoverOptions o;
        o.lattice = CoverOptions(placement, seed, 24, max_points, py::none());
        o.refine = refine;
        o.refine_options = MakeRefineOptions(starts, 300, seed, hops);
        FewestCoverRanking ranking;
        BallCover cover;
        {
          py::gil_scoped_release release;
          if (count_only) {
            ranking = CountFewestCover(ball, eps, Catalog::Default(), o);
          } else {
            cover = MakeFewestCover(ball, eps, Catalog::Default(), o, &ranking);
          }
        }
        py::list candidates;
        for (const CoverCandidate& c : ranking.candidates) {
          candidates.append(py::make_tuple(c.method, c.count, c.exact));
        }
        if (count_only) return candidates;
        return py::make_tuple(cover, candidates);
      },
      py::arg("radius"), py::arg("eps"), py::arg("dim") = py::none(),
      py::arg("center") = py::none(), py::arg("P") = py::none(), py::arg("placement") = "centered",
      py::arg("seed") = 1, py::arg("max_points") = 5000000, py::arg("refine") = true,
      py::arg("starts") = 120, py::arg("hops") = RefineOptions{}.hops,
      py::arg("count_only") = false, R"doc(
The fewest certified cover over every method: the lattice clip of every
certified catalog lattice (with ``placement``), the shell covers and, in 2-D
and 3-D with ``refine``, the refinement of the fewest lattice cover. Returns
``(cover, candidates)``, or with ``count_only`` just ``candidates``: a list of
``(method, count, exact)``, fewest first (exact is False for a lattice
estimate beyond max_points). Same as ``spherecover cover --method fewest``.)doc");

  m.def("certify_exact", &CertifyExact, py::arg("cover"), py::call_guard<py::gil_scoped_release>(),
        R"doc(
The exact largest gap of a cover in dimension 1, 2 or 3 (Voronoi diagram of
the centres, CGAL): a Certificate of kind 'exact'.)doc");
  m.def(
      "certify_empirical",
      [](const BallCover& c, std::int64_t samples, int ascent_starts, std::uint64_t seed) {
        const EmpiricalOptions o = MakeEmpiricalOptions(samples, ascent_starts, seed);
        py::gil_scoped_release release;
        return CertifyEmpirical(c, o);
      },
      py::arg("cover"), py::arg("samples") = 20000, py::arg("ascent_starts") = 200,
      py::arg("seed") = 1, R"doc(
A lower bound on the largest gap in any dimension (uniform samples plus
adversarial ascent, seeded): a Certificate of kind 'empirical', which never
proves a cover.)doc");
  m.def(
      "verify_cover",
      [](const BallCover& c, std::int64_t samples, int ascent_starts, std::uint64_t seed) {
        VerifyOptions o;
        o.empirical = MakeEmpiricalOptions(samples, ascent_starts, seed);
        py::gil_scoped_release release;
        return VerifyCover(c, o);
      },
      py::arg("cover"), py::arg("samples") = 20000, py::arg("ascent_starts") = 200,
      py::arg("seed") = 1, R"doc(
The independent verifier of ``spherecover verify``: certify_exact for dim <= 3,
certify_empirical above. The cover's own certificate is ignored.)doc");

  py::class_<RefineSummary>(m, "RefineSummary", R"doc(
The result of a refinement: termination ('converged', 'no_improvement',
'reached_budget'), the best cover, its certified radius (largest gap),
starts_run, hops_run (minimal_covering_radius in 2-D), initial_count
(fewer_balls: N of the optimised lattice cover), seconds and a message.)doc")
      .def_property_readonly(
          "termination",
          [](const RefineSummary& s) { return std::string(ToString(s.termination)); })
      .def_property_readonly("cover", [](const RefineSummary& s) { return s.cover; })
      .def_readonly("radius", &RefineSummary::radius)
      .def_readonly("starts_run", &RefineSummary::starts_run)
      .def_readonly("hops_run", &RefineSummary::hops_run)
      .def_readonly("initial_count", &RefineSummary::initial_count)
      .def_readonly("seconds", &RefineSummary::seconds)
      .def_readonly("message", &RefineSummary::message)
      .def("brief_report", &RefineSummary::BriefReport,
           "'refine: N = 9, radius = ... (exact), ... starts, ... s'.")
      .def("__repr__", [](const RefineSummary& s) {
        return "<spherecover.RefineSummary " + s.BriefReport() + ">";
      });
  m.def(
      "minimal_covering_radius",
      [](int dim, int count, int starts, int max_iterations, std::uint64_t seed, int hops,
         int chains) {
        const RefineOptions o = MakeRefineOptions(starts, max_iterations, seed, hops, chains);
        py::gil_scoped_release release;
        return MinimalCoveringRadius(dim, count, o);
      },
      py::arg("dim"), py::arg("count"), py::arg("starts") = 120, py::arg("max_iterations") = 300,
      py::arg("seed") = 1, py::arg("hops") = RefineOptions{}.hops,
      py::arg("chains") = RefineOptions{}.chains,
      R"doc(
The smallest radius found at which ``count`` equal balls cover the unit ball
of dimension ``dim`` (multi-start Chebyshev-centre iteration and a Ceres
polish, then in 2-D ``hops`` moves of an iterated local search shared among
the ``chains`` best starts; certified exactly in 2-D and 3-D). count <= dim
gives radius 1, the proven optimum; a certified shell construction competes
(exactly checked in 2-D and 3-D) and is returned above 3-D (termination
'construction'). Returns a RefineSummary.)doc");
  m.def(
      "fewer_balls",
      [](double radius, double eps, const py::object& dim, const py::object& center,
         const py::object& lattice, int starts, int max_iterations, std::uint64_t seed,
         const py::object& P, int hops) {
        const Ball ball = BallArgs(dim, center, radius, P);
        const RefineOptions o = MakeRefineOptions(starts, max_iterations, seed, hops);
        const Lattice& l = ResolveLattice(lattice, ball.dim());
        py::gil_scoped_release release;
        return FewerBalls(ball, eps, l, o);
      },
      py::arg("radius"), py::arg("eps"), py::arg("dim") = py::none(),
      py::arg("center") = py::none(), py::arg("lattice") = "best", py::arg("starts") = 120,
      py::arg("max_iterations") = 300, py::arg("seed") = 1, py::arg("P") = py::none(),
      py::arg("hops") = RefineOptions{}.hops,
      R"doc(
A cover of the ball (or, with P, of the ellipsoid (x-c)' P (x-c) <= radius^2
with gaps in |.|_P) at radius eps with fewer centres than the optimised
lattice cover: centres are removed one by one while the certified gap stays
<= eps (paper Sec. V: 9 instead of 12); in 2-D up to ``hops`` moves of the
iterated local search follow each fresh multi-start. Returns a RefineSummary whose cover
is certified: 'exact' in 2-D/3-D and, above, for covers of few centres (the exact n-D
check); else 'empirical' after a sampled check of up to 1,000,000 points.)doc");
  m.def(
      "fewer_balls_from",
      [](const BallCover& start, int starts, int max_iterations, std::uint64_t seed, int hops) {
        const RefineOptions o = MakeRefineOptions(starts, max_iterations, seed, hops);
        py::gil_scoped_release release;
        return FewerBalls(start, o);
      },
      py::arg("start"), py::arg("starts") = 120, py::arg("max_iterations") = 300,
      py::arg("seed") = 1, py::arg("hops") = RefineOptions{}.hops,
      R"doc(
fewer_balls from ``start``, any cover (a shell cover, a lattice cover, an earlier
refinement) instead of the optimised lattice cover: the same removal search and
certificates; ``start`` itself comes back when no centre can be removed. ``start`` must
be proved to cover (verify_cover gives it a certificate that is covered and not
'empirical'), else InvalidArgumentError. In 4-D, fewest_cover starts the refinement from
the shell cover this way.)doc");

  m.def(
      "read_cover", [](const std::string& path) { return ReadCoverFile(path); }, py::arg("path"),
      py::call_guard<py::gil_scoped_release>(),
      "Reads and validates a spherecover-cover/1 file; DataFileError naming the file and field.");
  m.def(
      "write_cover",
      [](const std::string& path, const BallCover& c, const std::string& command,
         std::uint64_t seed) {
        WriteCoverFile(path, c, Provenance{command, "", seed});
      },
      py::arg("path"), py::arg("cover"), py::arg("command") = "python", py::arg("seed") = 0,
      "Writes a cover file (JSON, with its provenance).");
  m.def(
      "cover_from_json",
      [](const std::string& text, const std::string& file) { return CoverFromJson(text, file); },
      py::arg("text"), py::arg("file") = "<memory>",
      "Parses and validates spherecover-cover/1 text.");

  // The nearest centre to measured states (the controller's step at a
  // horizon boundary). The holder keeps a copy of the lattice the index
  // was built from, since NearestCenterIndex takes it by pointer.
  struct PyNearest {
    std::optional<Lattice> lattice;
    std::unique_ptr<NearestCenterIndex> index;
  };
  py::class_<PyNearest>(m, "NearestCenterIndex", R"doc(
Finds the nearest centre of a cover: one exact decode for a lattice cover
(when the lattice is known), else a scan.)doc")
      .def(py::init([](const BallCover& c, const py::object& lattice) {
             auto h = std::make_unique<PyNearest>();
             if (!lattice.is_none()) {
               h->lattice = ResolveLattice(lattice, c.ball.dim());
             } else if (c.frame.valid() && !c.lattice.empty()) {
               if (const Lattice* l = Catalog::Default().Find(c.lattice)) h->lattice = *l;
             }
             h->index =
                 std::make_unique<NearestCenterIndex>(c, h->lattice ? &*h->lattice : nullptr);
             return h;
           }),
           py::arg("cover"), py::arg("lattice") = py::none(),
           "The lattice defaults to the catalog lattice the cover names.")
      .def_property_readonly("uses_decoder",
                             [](const PyNearest& h) { return h.index->uses_decoder(); })
      .def(
          "nearest",
          [](const PyNearest& h, const py::object& points) {
            bool one_d = false;
            const RowMatrix x = ToPoints(points, "points", h.index->cover().ball.dim(), &one_d);
            std::vector<std::int64_t> idx(static_cast<std::size_t>(x.rows()));
            std::vector<double> dist(idx.size());
            {
              py::gil_scoped_release release;
              for (Eigen::Index i = 0; i < x.rows(); ++i) {
                const NearestCenterResult r = h.index->Nearest(x.row(i).transpose());
                idx[static_cast<std::size_t>(i)] = r.index;
                dist[static_cast<std::size_t>(i)] = r.distance;
              }
            }
            if (one_d) return py::make_tuple(idx[0], dist[0]);
            return py::make_tuple(
                py::array_t<std::int64_t>(static_cast<py::ssize_t>(idx.size()), idx.data()),
                ToNumpy(dist));
          },
          py::arg("points"),
          "(index, distance) of the nearest centre, as arrays for a (m, dim) batch, scalars for "
          "one point.");
}

}  // namespace

void BindLatticeAndCover(py::module_& m) {
  BindErrors(m);
  BindLattices(m);
  BindCovers(m);
}

}  // namespace spherecover::python

PYBIND11_MODULE(_spherecover, m) {
  namespace py = pybind11;
  m.doc() = R"doc(
spherecover: ball covers from the best known covering lattices, for the
robust cover MPC of the paper (Python bindings of the C++ library; see
docs/python.md). Lattices and the catalog, exact closest-point decoders
(batched over numpy arrays), ball covers with certificates, refinement,
the tubes of Theorem 1 and the robust cover MPC with systems defined in
Python or C++.)doc";
  m.attr("__version__") = spherecover::Version();
  m.def("data_directory", &spherecover::DataDirectory, "Where the catalog data is read from.");
  spherecover::python::BindLatticeAndCover(m);
  spherecover::python::BindMpc(m);
}
