// Copyright 2026 The spherecover Authors.
#include "spherecover/mpc/lipschitz.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mpc/metric_internal.h"
#include "mpc/sampling_internal.h"
#include "spherecover/core/error.h"

namespace spherecover::mpc {
namespace {

constexpr char kEstimateL[] = "EstimateLipschitz";
constexpr char kEstimateOneSided[] = "EstimateOneSidedLipschitz";

[[noreturn]] void Fail(const char* function, const std::string& what) {
  throw InvalidArgumentError(std::string(function) + ": " + what);
}

double SpectralNorm(const Eigen::MatrixXd& J) {
  if (J.size() == 0) return 0.0;
  if (!J.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  return svd.singularValues()(0);
}

// The logarithmic norm mu_2(J) = lambda_max((J + J^T)/2) of a square J.
double LogNorm(const Eigen::MatrixXd& J) {
  if (J.size() == 0) return 0.0;
  if (!J.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::MatrixXd S = 0.5 * (J + J.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S, Eigen::EigenvaluesOnly);
  return eig.eigenvalues().maxCoeff();
}

// Which supremum an estimate seeks.
enum class Quantity { kLipschitz, kOneSided };

// The objective of an estimate at a Jacobian J: |J|_2 or mu_2(J), or with a
// metric P = U'U the same of U J U^{-1}, the Jacobian in the coordinates
// y = U x where |.|_P is Euclidean (lipschitz.h, "In a weighted norm").
struct JacobianNorm {
  Quantity quantity = Quantity::kLipschitz;
  Eigen::MatrixXd U, U_inv;  // empty: Euclidean

  double operator()(const Eigen::MatrixXd& J) const {
    const auto norm = quantity == Quantity::kLipschitz ? SpectralNorm : LogNorm;
    if (U.size() == 0 || J.size() == 0) return norm(J);
    if (!J.allFinite()) return std::numeric_limits<double>::quiet_NaN();
    return norm(U * J * U_inv);
  }
};

// The search space of one estimate: z = (x, u) with x in the region and u
// in a box (u empty for a field).
struct Problem {
  const Region* region = nullptr;
  Eigen::VectorXd u_lower, u_upper;
  // |dF/dx|_2 (or mu_2(dF/dx)) at z; NaN when the Jacobian is not finite.
  std::function<double(const Eigen::VectorXd& z)> objective;

  int n() const { return region->dim(); }
  int m() const { return static_cast<int>(u_lower.size()); }

  bool Admissible(const Eigen::VectorXd& z) const { return region->Contains(z.head(n())); }

  // The x part onto the region (Region::Project; for a world the caller
  // still checks Admissible(), since the radial rounds need not converge
  // when inflated obstacles touch) and the u part clamped to its bounds.
  Eigen::VectorXd Project(Eigen::VectorXd z) const {
    z.head(n()) = region->Project(z.head(n()));
    if (m() > 0) z.tail(m()) = z.tail(m()).cwiseMax(u_lower).cwiseMin(u_upper);
    return z;
  }
};

struct Candidate {
  double value;
  Eigen::VectorXd z;
};

// Projected ascent of the objective from `start` with central-difference
// gradients. Only admissible points are ever accepted, so the returned
// value is attained inside the set.
Candidate Ascend(const Problem& p, Candidate start, const LipschitzOptions& options,
                 std::int64_t* evaluations) {
  const int d = static_cast<int>(start.z.size());
  const double scale_x = p.region->Scale();
  Eigen::VectorXd scale(d);
  for (int k = 0; k < d; ++k) {
    scale[k] = k < p.n() ? scale_x : std::max(1e-12, p.u_upper[k - p.n()] - p.u_lower[k - p.n()]);
  }
  Candidate best = std::move(start);
  double step = 0.01;  // in units of `scale`
  for (int it = 0; it < options.ascent_iterations && step > 1e-10; ++it) {
    Eigen::VectorXd grad(d);
    for (int k = 0; k < d; ++k) {
      const double h = 1e-6 * scale[k];
      Eigen::VectorXd zp = best.z, zm = best.z;
      zp[k] += h;
      zm[k] -= h;
      const double fp = p.objective(zp), fm = p.objective(zm);
      *evaluations += 2;
      grad[k] = std::isfinite(fp) && std::isfinite(fm) ? (fp - fm) / (2.0 * h) : 0.0;
    }
    // Ascend in the scaled coordinates so that x and u steps are comparable.
    const Eigen::VectorXd direction = grad.cwiseProduct(scale);
    const double norm = direction.norm();
    if (!(norm > 0.0)) break;
    const Eigen::VectorXd trial = p.Project(best.z + (step / norm) * direction.cwiseProduct(scale));
    // An inadmissible trial is rejected outright; -inf (not a sentinel such
    // as -1) because a one-sided objective may itself be negative.
    const double value =
        p.Admissible(trial) ? p.objective(trial) : -std::numeric_limits<double>::infinity();
    ++*evaluations;
    if (std::isfinite(value) && value > best.value) {
      best.value = value;
      best.z = trial;
      step = std::min(2.0 * step, 0.1);
    } else {
      step *= 0.5;
    }
  }
  return best;
}

// The sampled maximum of the objective and the best of the local ascents.
struct Search {
  Candidate best;
  double sampled = 0.0;
  std::size_t starts = 0;
  std::int64_t evaluations = 0;
};

Search Maximise(const Problem& p, const std::vector<Eigen::VectorXd>& starts_z,
                const LipschitzOptions& options, const char* function, const std::string& what) {
  std::vector<Candidate> ranked;
  ranked.reserve(starts_z.size());
  Search s;
  for (const Eigen::VectorXd& z : starts_z) {
    const double v = p.objective(z);
    ++s.evaluations;
    if (!std::isfinite(v)) {
      std::ostringstream os;
      os << what << " has a non-finite Jacobian at a sample of the region (" << p.region->Describe()
         << ")";
      Fail(function, os.str());
    }
    ranked.push_back({v, z});
  }
  s.starts = std::min(ranked.size(), static_cast<std::size_t>(options.ascent_starts));
  std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(s.starts),
                    ranked.end(),
                    [](const Candidate& a, const Candidate& b) { return a.value > b.value; });
  s.best = ranked.front();
  s.sampled = s.best.value;
  for (std::size_t i = 0; i < s.starts; ++i) {
    Candidate c = Ascend(p, ranked[i], options, &s.evaluations);
    if (c.value > s.best.value) s.best = std::move(c);
  }
  return s;
}

std::string Method(const Search& s, const Problem& p, int samples, std::uint64_t seed,
                   Quantity quantity, const std::string& what, bool metric) {
  std::ostringstream os;
  os.precision(6);
  if (metric) {
    if (quantity == Quantity::kLipschitz) {
      os << "max |U J U^-1|_2, J = d" << what << "/dx, P = U'U (the norm |.|_P),";
    } else {
      os << "max mu_P(J) = lambda_max((M + M^T)/2), M = U J U^-1, J = d" << what << "/dx, P = U'U,";
    }
  } else if (quantity == Quantity::kLipschitz) {
    os << "max |d" << what << "/dx|_2";
  } else {
    os << "max lambda_max((J + J^T)/2), J = d" << what << "/dx,";
  }
  if (p.region->kind() == Region::Kind::kWorld) {
    os << " over " << samples << " admissible samples (margin " << p.region->margin() << ", seed "
       << seed;
  } else {
    os << " over " << samples << " samples of the " << p.region->Describe() << " (seed " << seed;
  }
  os << "; sampled max " << s.sampled << "), then projected ascent from the best " << s.starts
     << " (central differences), " << s.evaluations
     << " Jacobian evaluations; a lower bound on the supremum, not certified";
  return os.str();
}

// The set an estimate holds on, in words.
std::string RegionText(const Problem& p) {
  return p.region->Describe() + (p.m() > 0 ? ", u in the input bounds" : "");
}

LipschitzConstant Estimate(const Problem& p, const std::vector<Eigen::VectorXd>& starts_z,
                           int samples, std::uint64_t seed, const LipschitzOptions& options,
                           const std::string& what) {
  const Search s = Maximise(p, starts_z, options, kEstimateL, what);
  LipschitzConstant L;
  L.value = s.best.value;
  L.norm = options.metric.size() > 0 ? "P" : "euclidean";
  L.metric = options.metric;
  L.kind = LipschitzConstant::Kind::kEstimated;
  L.samples = samples;
  L.seed = seed;
  L.argmax = s.best.z;
  L.margin = p.region->margin();
  L.region = RegionText(p);
  L.domain = *p.region;
  L.method = Method(s, p, samples, seed, Quantity::kLipschitz, what, options.metric.size() > 0);
  return L;
}

OneSidedLipschitzConstant EstimateOneSided(const Problem& p,
                                           const std::vector<Eigen::VectorXd>& starts_z,
                                           int samples, std::uint64_t seed,
                                           const LipschitzOptions& options,
                                           const std::string& what) {
  const Search s = Maximise(p, starts_z, options, kEstimateOneSided, what);
  OneSidedLipschitzConstant l;
  l.value = s.best.value;
  l.norm = options.metric.size() > 0 ? "P" : "euclidean";
  l.metric = options.metric;
  l.kind = LipschitzConstant::Kind::kEstimated;
  l.samples = samples;
  l.seed = seed;
  l.argmax = s.best.z;
  l.margin = p.region->margin();
  l.region = RegionText(p);
  l.domain = *p.region;
  l.method = Method(s, p, samples, seed, Quantity::kOneSided, what, options.metric.size() > 0);
  return l;
}

void CheckSamples(const char* function, int samples, const LipschitzOptions& options) {
  if (samples < 1) {
    std::ostringstream os;
    os << "samples = " << samples << " (must be >= 1)";
    Fail(function, os.str());
  }
  std::string why;
  if (!options.IsValid(&why)) Fail(function, "options: " + why);
}

// The world overloads' region, with their own message for a bad margin.
Region WorldRegion(const char* function, const SphereWorld& world, double margin) {
  if (std::isnan(margin) || margin < 0.0 || margin >= world.workspace_radius()) {
    std::ostringstream os;
    os.precision(17);
    os << "margin = " << margin
       << " (must be in [0, workspace_radius = " << world.workspace_radius() << "))";
    Fail(function, os.str());
  }
  return Region::Admissible(world, margin);
}

}  // namespace

const char* ToString(LipschitzConstant::Kind kind) {
  switch (kind) {
    case LipschitzConstant::Kind::kGiven:
      return "given";
    case LipschitzConstant::Kind::kEstimated:
      return "estimated";
  }
  return "unknown";
}

LipschitzConstant LipschitzConstant::Given(double value, std::string norm) {
  if (!std::isfinite(value) || value < 0.0) {
    std::ostringstream os;
    os.precision(17);
    os << "LipschitzConstant::Given: value = " << value << " (must be finite and >= 0)";
    throw InvalidArgumentError(os.str());
  }
  if (norm != "euclidean" && norm != "l1" && norm != "linf") {
    throw InvalidArgumentError("LipschitzConstant::Given: norm = \"" + norm +
                               "\" (must be \"euclidean\", \"l1\" or \"linf\")");
  }
  LipschitzConstant L;
  L.value = value;
  L.norm = std::move(norm);
  L.kind = Kind::kGiven;
  L.method = "given by the user";
  return L;
}

std::string LipschitzConstant::BriefReport() const {
  std::ostringstream os;
  os.precision(6);
  os << "L = " << value << " (" << ToString(kind) << ", " << norm;
  if (kind == Kind::kEstimated) {
    os << ", " << samples << " samples, seed " << seed << ", margin " << margin << ", at (";
    for (Eigen::Index i = 0; i < argmax.size(); ++i) os << (i ? ", " : "") << argmax[i];
    os << ")";
  }
  os << ")";
  return os.str();
}

bool LipschitzOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (ascent_starts < 0) {
    os << "ascent_starts = " << ascent_starts << " (must be >= 0)";
  } else if (ascent_iterations < 0) {
    os << "ascent_iterations = " << ascent_iterations << " (must be >= 0)";
  } else if (const std::string rule = internal::MetricViolation(metric); !rule.empty()) {
    os << "metric = " << internal::MetricText(metric) << "; " << rule << ")";
  } else {
    return true;
  }
  if (why != nullptr) *why = os.str();
  return false;
}

namespace {

// The objective of `quantity` in the options' metric, whose size is checked
// against the region's dimension n (after IsValid).
JacobianNorm MakeJacobianNorm(const char* function, Quantity quantity,
                              const LipschitzOptions& options, int n) {
  JacobianNorm norm;
  norm.quantity = quantity;
  if (options.metric.size() == 0) return norm;
  if (options.metric.rows() != n) {
    std::ostringstream os;
    os << "options.metric is " << options.metric.rows() << "x" << options.metric.cols()
       << ", but the region has dimension " << n << " (it must be n x n)";
    Fail(function, os.str());
  }
  const Eigen::MatrixXd P = 0.5 * (options.metric + options.metric.transpose());
  norm.U = Eigen::LLT<Eigen::MatrixXd>(P).matrixU();
  norm.U_inv = norm.U.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(n, n));
  return norm;
}

// The problem of a field estimate: x in the region, objective `norm` of
// dF/dx.
Problem FieldProblem(const char* function, const DifferentiableMap& field, const Region& region,
                     int samples, const LipschitzOptions& options, Quantity quantity) {
  const int n = region.dim();
  if (!field.eval || field.in_dim != n || field.out_dim != n) {
    std::ostringstream os;
    os << "field maps R^" << field.in_dim << " -> R^" << field.out_dim << ", expected R^" << n
       << " -> R^" << n << (field.eval ? "" : " (and it is empty)");
    Fail(function, os.str());
  }
  CheckSamples(function, samples, options);
  const JacobianNorm norm = MakeJacobianNorm(function, quantity, options, n);
  Problem p;
  p.region = &region;
  p.objective = [&field, n, norm](const Eigen::VectorXd& z) {
    Eigen::VectorXd out(n);
    Eigen::MatrixXd J(n, n);
    field.eval(z.data(), out.data(), J.data());
    return norm(J);
  };
  return p;
}

// The same for f(x, u) of a system: z = (x, u), u in the input bounds,
// objective `norm` of df/dx; *zs receives the starting points.
Problem SystemProblem(const char* function, const System& system, const Region& region, int samples,
                      std::uint64_t seed, const LipschitzOptions& options, Quantity quantity,
                      std::vector<Eigen::VectorXd>* zs) {
  const int n = region.dim();
  const int m = system.input_dim();
  if (system.state_dim() != n) {
    std::ostringstream os;
    os << "system.state_dim() = " << system.state_dim() << ", but the "
       << (region.kind() == Region::Kind::kWorld ? "world" : "region") << " has dimension " << n;
    Fail(function, os.str());
  }
  if (!system.map().eval) Fail(function, "system has no dynamics (default-constructed System)");
  CheckSamples(function, samples, options);
  const JacobianNorm norm = MakeJacobianNorm(function, quantity, options, n);
  const InputBounds& bounds = system.bounds();
  if (m > 0 && (!bounds.bounded() || !bounds.lower.allFinite() || !bounds.upper.allFinite())) {
    Fail(function, "system \"" + system.name() +
                       "\" has inputs but no finite input bounds (u is sampled uniformly in them)");
  }
  Problem p;
  p.region = &region;
  if (m > 0) {
    p.u_lower = bounds.lower;
    p.u_upper = bounds.upper;
  }
  const DifferentiableMap& f = system.map();
  p.objective = [&f, n, norm](const Eigen::VectorXd& z) {
    Eigen::VectorXd out(n);
    Eigen::MatrixXd J(n, f.in_dim);
    f.eval(z.data(), out.data(), J.data());
    return norm(J.leftCols(n));
  };
  const std::vector<Eigen::VectorXd> xs = region.Sample(samples, seed);
  // u from its own stream, so that the x samples equal those of the field
  // overload with the same seed.
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  zs->clear();
  zs->reserve(xs.size());
  for (const Eigen::VectorXd& x : xs) {
    Eigen::VectorXd z(n + m);
    z.head(n) = x;
    for (int k = 0; k < m; ++k) {
      z[n + k] = bounds.lower[k] + (bounds.upper[k] - bounds.lower[k]) * internal::Uniform01(rng);
    }
    zs->push_back(std::move(z));
  }
  return p;
}

}  // namespace

LipschitzConstant EstimateLipschitz(const DifferentiableMap& field, const Region& region,
                                    int samples, std::uint64_t seed,
                                    const LipschitzOptions& options) {
  const Problem p = FieldProblem(kEstimateL, field, region, samples, options, Quantity::kLipschitz);
  return Estimate(p, region.Sample(samples, seed), samples, seed, options, "F");
}

LipschitzConstant EstimateLipschitz(const System& system, const Region& region, int samples,
                                    std::uint64_t seed, const LipschitzOptions& options) {
  std::vector<Eigen::VectorXd> zs;
  const Problem p =
      SystemProblem(kEstimateL, system, region, samples, seed, options, Quantity::kLipschitz, &zs);
  return Estimate(p, zs, samples, seed, options, "f");
}

OneSidedLipschitzConstant EstimateOneSidedLipschitz(const DifferentiableMap& field,
                                                    const Region& region, int samples,
                                                    std::uint64_t seed,
                                                    const LipschitzOptions& options) {
  const Problem p =
      FieldProblem(kEstimateOneSided, field, region, samples, options, Quantity::kOneSided);
  return EstimateOneSided(p, region.Sample(samples, seed), samples, seed, options, "F");
}

OneSidedLipschitzConstant EstimateOneSidedLipschitz(const System& system, const Region& region,
                                                    int samples, std::uint64_t seed,
                                                    const LipschitzOptions& options) {
  std::vector<Eigen::VectorXd> zs;
  const Problem p = SystemProblem(kEstimateOneSided, system, region, samples, seed, options,
                                  Quantity::kOneSided, &zs);
  return EstimateOneSided(p, zs, samples, seed, options, "f");
}

// The SphereWorld overloads: the region of the admissible points at the
// margin (the same samples, projection and step scale).
LipschitzConstant EstimateLipschitz(const DifferentiableMap& field, const SphereWorld& world,
                                    double margin, int samples, std::uint64_t seed,
                                    const LipschitzOptions& options) {
  return EstimateLipschitz(field, WorldRegion(kEstimateL, world, margin), samples, seed, options);
}

LipschitzConstant EstimateLipschitz(const System& system, const SphereWorld& world, double margin,
                                    int samples, std::uint64_t seed,
                                    const LipschitzOptions& options) {
  return EstimateLipschitz(system, WorldRegion(kEstimateL, world, margin), samples, seed, options);
}

OneSidedLipschitzConstant EstimateOneSidedLipschitz(const DifferentiableMap& field,
                                                    const SphereWorld& world, double margin,
                                                    int samples, std::uint64_t seed,
                                                    const LipschitzOptions& options) {
  return EstimateOneSidedLipschitz(field, WorldRegion(kEstimateOneSided, world, margin), samples,
                                   seed, options);
}

OneSidedLipschitzConstant EstimateOneSidedLipschitz(const System& system, const SphereWorld& world,
                                                    double margin, int samples, std::uint64_t seed,
                                                    const LipschitzOptions& options) {
  return EstimateOneSidedLipschitz(system, WorldRegion(kEstimateOneSided, world, margin), samples,
                                   seed, options);
}

OneSidedLipschitzConstant OneSidedLipschitzConstant::Given(double value) {
  if (!std::isfinite(value)) {
    std::ostringstream os;
    os.precision(17);
    os << "OneSidedLipschitzConstant::Given: value = " << value
       << " (must be finite; any sign is allowed)";
    throw InvalidArgumentError(os.str());
  }
  OneSidedLipschitzConstant l;
  l.value = value;
  l.kind = LipschitzConstant::Kind::kGiven;
  l.region = "given by the user";
  l.method = "given by the user";
  return l;
}

std::string OneSidedLipschitzConstant::BriefReport() const {
  std::ostringstream os;
  os.precision(6);
  os << "l = " << value << " (one-sided, " << ToString(kind) << ", " << norm;
  if (kind == LipschitzConstant::Kind::kEstimated) {
    os << ", " << samples << " samples, seed " << seed << ", margin " << margin << ", at (";
    for (Eigen::Index i = 0; i < argmax.size(); ++i) os << (i ? ", " : "") << argmax[i];
    os << ")";
  }
  os << ")";
  return os.str();
}

}  // namespace spherecover::mpc
