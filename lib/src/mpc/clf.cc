// Copyright 2026 The spherecover Authors.
#include "spherecover/mpc/clf.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "mpc/check_internal.h"
#include "spherecover/core/error.h"

namespace spherecover::mpc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void CheckMaps(const char* function, const System& system, const DifferentiableMap& V,
               const DifferentiableMap& q) {
  const int n = system.state_dim();
  const int m = system.input_dim();
  if (!V.eval || V.in_dim != n || V.out_dim != 1) {
    std::ostringstream os;
    os << function << ": V is a map R^" << V.in_dim << " -> R^" << V.out_dim << " (need R^" << n
       << " -> R)";
    throw InvalidArgumentError(os.str());
  }
  if (q.eval && (q.in_dim != n + m || q.out_dim != 1)) {
    std::ostringstream os;
    os << function << ": q is a map R^" << q.in_dim << " -> R^" << q.out_dim << " (need R^" << n + m
       << " -> R of (x, u))";
    throw InvalidArgumentError(os.str());
  }
}

// h(u) = grad V' f(x, u) + q(x, u) and its gradient in u.
struct InnerProblem {
  const System& system;
  const DifferentiableMap& q;
  const Eigen::VectorXd& x;
  const Eigen::VectorXd& grad_v;

  double Value(const Eigen::VectorXd& u, Eigen::VectorXd* grad_u) const {
    const int n = system.state_dim();
    const int m = system.input_dim();
    Eigen::MatrixXd A, B;
    const Eigen::VectorXd fx = grad_u ? system.Linearize(x, u, &A, &B) : system.Evaluate(x, u);
    double h = grad_v.dot(fx);
    if (grad_u) *grad_u = B.transpose() * grad_v;
    if (q.eval) {
      Eigen::VectorXd xu(n + m);
      xu << x, u;
      if (grad_u) {
        Eigen::MatrixXd J;
        h += q.Linearize(xu, &J)(0);
        *grad_u += J.row(0).tail(m).transpose();
      } else {
        h += q.Value(xu)(0);
      }
    }
    return h;
  }
};

// Projected gradient descent with Armijo backtracking on the box.
double MinimiseOverBox(const InnerProblem& p, const Eigen::VectorXd& lower,
                       const Eigen::VectorXd& upper, Eigen::VectorXd u, int iterations,
                       Eigen::VectorXd* u_out) {
  auto clamp = [&](const Eigen::VectorXd& v) { return v.cwiseMax(lower).cwiseMin(upper); };
  u = clamp(u);
  Eigen::VectorXd g;
  double h = p.Value(u, &g);
  double step = 1.0;
  for (int it = 0; it < iterations; ++it) {
    bool moved = false;
    for (int halvings = 0; halvings < 80; ++halvings) {
      const Eigen::VectorXd cand = clamp(u - step * g);
      const Eigen::VectorXd d = cand - u;
      if (d.lpNorm<Eigen::Infinity>() <= 1e-15 * (1.0 + u.lpNorm<Eigen::Infinity>())) break;
      Eigen::VectorXd gc;
      const double hc = p.Value(cand, &gc);
      if (std::isfinite(hc) && hc <= h + 1e-4 * g.dot(d)) {
        u = cand;
        h = hc;
        g = gc;
        step *= 2.0;
        moved = true;
        break;
      }
      step *= 0.5;
    }
    if (!moved) break;
    if (u.lpNorm<Eigen::Infinity>() > 1e12 || h < -1e300) {
      if (u_out) *u_out = u;
      return -kInf;
    }
  }
  if (u_out) *u_out = u;
  return h;
}

bool InExcluded(const Eigen::VectorXd& x, const std::vector<Sphere>& excluded) {
  for (const Sphere& s : excluded)
    if ((x - s.center).norm() < s.radius) return true;
  return false;
}

// The fields of ClfCheckOptions that do not depend on a SphereWorld (the
// sampling and the effort); the message as ClfCheckOptions::IsValid's.
bool EffortIsValid(const ClfCheckOptions& o, std::string* why) {
  std::ostringstream os;
  if (o.samples < 1) {
    os << "samples = " << o.samples << " (must be >= 1)";
  } else if (o.ascent_starts < 0) {
    os << "ascent_starts = " << o.ascent_starts << " (must be >= 0)";
  } else if (o.ascent_iterations < 0) {
    os << "ascent_iterations = " << o.ascent_iterations << " (must be >= 0)";
  } else if (o.input_iterations < 1) {
    os << "input_iterations = " << o.input_iterations << " (must be >= 1)";
  } else if (!(o.tolerance >= 0.0) || !std::isfinite(o.tolerance)) {
    os << "tolerance = " << o.tolerance << " (must be finite and >= 0)";
  }
  *why = os.str();
  return why->empty();
}

}  // namespace

bool ClfCheckOptions::IsValid(const SphereWorld& world, std::string* why) const {
  std::ostringstream os;
  std::string effort;
  if (!EffortIsValid(*this, &effort)) {
    os << effort;
  } else if (!(margin >= 0.0) || margin >= world.workspace_radius()) {
    os << "margin = " << margin << " (must be >= 0 and < the workspace radius "
       << world.workspace_radius() << ")";
  } else {
    for (std::size_t i = 0; i < excluded.size(); ++i) {
      const Sphere& s = excluded[i];
      if (s.center.size() != world.dim() || !s.center.allFinite() || !(s.radius > 0.0) ||
          !std::isfinite(s.radius)) {
        os << "excluded[" << i << "]: center of size " << s.center.size() << " (world dimension "
           << world.dim() << "), radius " << s.radius << " (need finite entries and radius > 0)";
        break;
      }
    }
  }
  const std::string msg = os.str();
  if (why) *why = msg;
  return msg.empty();
}

std::string ClfCheck::BriefReport() const {
  std::ostringstream os;
  os.precision(4);
  os << "robust CLF (10) " << (holds ? "holds" : "FAILS") << " (" << kind << "): worst " << worst
     << " at " << internal::FormatPoint(worst_state, 4) << ", " << samples << " samples (seed "
     << seed << ") + " << ascent_evaluations << " ascent evaluations";
  if (failing > 0)
    os << ", " << failing << " failing within " << failing_radius << " of "
       << internal::FormatPoint(failing_centroid, 4);
  return os.str();
}

double RobustClfValue(const System& system, const DifferentiableMap& V, const DifferentiableMap& q,
                      const Eigen::VectorXd& x, Eigen::VectorXd* u_out, int input_iterations) {
  CheckMaps("RobustClfValue", system, V, q);
  const int n = system.state_dim();
  const int m = system.input_dim();
  if (x.size() != n) {
    std::ostringstream os;
    os << "RobustClfValue: x has size " << x.size() << " (need " << n << ")";
    throw InvalidArgumentError(os.str());
  }
  if (input_iterations < 1) {
    std::ostringstream os;
    os << "RobustClfValue: input_iterations = " << input_iterations << " (must be >= 1)";
    throw InvalidArgumentError(os.str());
  }
  Eigen::MatrixXd JV;
  V.Linearize(x, &JV);
  const Eigen::VectorXd grad_v = JV.row(0).transpose();
  const double robust = system.mu() * grad_v.norm();  // max over |g| <= mu of grad V' g
  const InnerProblem p{system, q, x, grad_v};
  Eigen::VectorXd lower = Eigen::VectorXd::Constant(m, -kInf);
  Eigen::VectorXd upper = Eigen::VectorXd::Constant(m, kInf);
  if (system.bounds().bounded()) {
    lower = system.bounds().lower;
    upper = system.bounds().upper;
  }
  if (m == 0) {
    if (u_out) *u_out = Eigen::VectorXd();
    return p.Value(Eigen::VectorXd(), nullptr) + robust;
  }
  // Start 1: the box point minimising the linearisation at the point of the
  // box nearest 0. Start 2: that nearest point itself.
  const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(m).cwiseMax(lower).cwiseMin(upper);
  Eigen::VectorXd c0;
  p.Value(u0, &c0);
  Eigen::VectorXd u1 = u0;
  for (int j = 0; j < m; ++j) {
    const double b = c0[j] > 0 ? lower[j] : c0[j] < 0 ? upper[j] : u0[j];
    if (std::isfinite(b)) u1[j] = b;
  }
  Eigen::VectorXd ua, ub;
  const double ha = MinimiseOverBox(p, lower, upper, u1, input_iterations, &ua);
  const double hb = MinimiseOverBox(p, lower, upper, u0, input_iterations, &ub);
  const bool first = ha <= hb;
  if (u_out) *u_out = first ? ua : ub;
  const double h = first ? ha : hb;
  return h == -kInf ? -kInf : h + robust;
}

DifferentiableMap StateOnlyCost(DifferentiableMap W, int input_dim, double weight) {
  if (!W.eval || W.out_dim != 1 || W.in_dim < 1 || input_dim < 0 || !std::isfinite(weight) ||
      weight < 0) {
    std::ostringstream os;
    os << "StateOnlyCost: W is R^" << W.in_dim << " -> R^" << W.out_dim
       << ", input_dim = " << input_dim << ", weight = " << weight
       << " (need W: R^n -> R, input_dim >= 0, weight finite and >= 0)";
    throw InvalidArgumentError(os.str());
  }
  const int n = W.in_dim;
  DifferentiableMap q;
  q.in_dim = n + input_dim;
  q.out_dim = 1;
  q.eval = [W, n, input_dim, weight](const double* in, double* out, double* jac) {
    W.eval(in, out, jac);
    out[0] *= weight;
    if (jac) {
      for (int i = 0; i < n; ++i) jac[i] *= weight;
      for (int j = 0; j < input_dim; ++j) jac[n + j] = 0.0;
    }
  };
  return q;
}

ClfCheck CheckRobustClf(const System& system, const DifferentiableMap& V,
                        const DifferentiableMap& q, const ClfSampledSet& set,
                        const ClfCheckOptions& options, const ClfSampleVisitor& visit) {
  CheckMaps("CheckRobustClf", system, V, q);
  std::string why;
  if (!EffortIsValid(options, &why)) throw InvalidArgumentError("CheckRobustClf: options: " + why);
  if (!set.contains || !set.sample || !(set.scale > 0.0) || !std::isfinite(set.scale)) {
    std::ostringstream os;
    os << "CheckRobustClf: the set needs contains, sample and a finite scale > 0 (contains "
       << (set.contains ? "set" : "empty") << ", sample " << (set.sample ? "set" : "empty")
       << ", scale " << set.scale << ")";
    throw InvalidArgumentError(os.str());
  }
  const int n = system.state_dim();
  ClfCheck out;
  out.seed = options.seed;
  out.method =
      "max over |g| <= mu in closed form (mu |grad V|); min over the input box by projected "
      "gradient descent "
      "(Armijo) from the vertex minimising the linearisation and from the point nearest 0 (exact "
      "when f is "
      "affine in u and q does not depend on u)";
  auto value = [&](const Eigen::VectorXd& x, Eigen::VectorXd* u) {
    return RobustClfValue(system, V, q, x, u, options.input_iterations);
  };

  const std::vector<Eigen::VectorXd> points = set.sample(options.samples, options.seed);
  if (static_cast<int>(points.size()) != options.samples) {
    std::ostringstream os;
    os << "CheckRobustClf: set.sample(" << options.samples << ", " << options.seed << ") gave "
       << points.size() << " points";
    throw InvalidArgumentError(os.str());
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].size() != n || !set.contains(points[i])) {
      std::ostringstream os;
      os << "CheckRobustClf: sample " << i << " (of size " << points[i].size()
         << ", state dimension " << n << ") is not in the set (set.contains is false)";
      throw InvalidArgumentError(os.str());
    }
  }
  out.samples = static_cast<std::int64_t>(points.size());

  std::vector<std::pair<double, int>> ranked;
  ranked.reserve(points.size());
  out.worst = -kInf;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(n);
  std::vector<int> failing;
  for (std::size_t i = 0; i < points.size(); ++i) {
    Eigen::VectorXd u;
    const double c = value(points[i], &u);
    if (visit) visit(points[i], c);
    ranked.emplace_back(c, static_cast<int>(i));
    if (c > out.worst || out.worst_state.size() == 0) {
      out.worst = c;
      out.worst_state = points[i];
      out.worst_input = u;
    }
    if (c > options.tolerance) {
      failing.push_back(static_cast<int>(i));
      sum += points[i];
      if (out.failing_lower.size() == 0) {
        out.failing_lower = out.failing_upper = points[i];
      } else {
        out.failing_lower = out.failing_lower.cwiseMin(points[i]);
        out.failing_upper = out.failing_upper.cwiseMax(points[i]);
      }
    }
  }
  out.failing = static_cast<std::int64_t>(failing.size());
  if (!failing.empty()) {
    out.failing_centroid = sum / static_cast<double>(failing.size());
    for (int i : failing)
      out.failing_radius = std::max(
          out.failing_radius, (points[static_cast<std::size_t>(i)] - out.failing_centroid).norm());
  }

  // Adversarial local ascent from the worst samples (finite values only).
  std::sort(ranked.begin(), ranked.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  const double scale = set.scale;
  const int starts = std::min<int>(options.ascent_starts, static_cast<int>(ranked.size()));
  for (int s = 0; s < starts; ++s) {
    if (!std::isfinite(ranked[static_cast<std::size_t>(s)].first)) continue;
    Eigen::VectorXd x =
        points[static_cast<std::size_t>(ranked[static_cast<std::size_t>(s)].second)];
    double cx = ranked[static_cast<std::size_t>(s)].first;
    double step = 0.01 * scale;
    const double h = 1e-7 * scale;
    for (int it = 0; it < options.ascent_iterations && step > 1e-12 * scale; ++it) {
      Eigen::VectorXd grad(n);
      bool ok = true;
      for (int k = 0; k < n && ok; ++k) {
        Eigen::VectorXd xp = x, xm = x;
        xp[k] += h;
        xm[k] -= h;
        if (!set.contains(xp) || !set.contains(xm)) {
          ok = false;
          break;
        }
        const double cp = value(xp, nullptr), cm = value(xm, nullptr);
        out.ascent_evaluations += 2;
        grad[k] = (cp - cm) / (2 * h);
      }
      if (!ok || !grad.allFinite() || grad.norm() == 0.0) break;
      const Eigen::VectorXd dir = grad / grad.norm();
      bool improved = false;
      while (step > 1e-12 * scale) {
        const Eigen::VectorXd cand = x + step * dir;
        if (set.contains(cand)) {
          Eigen::VectorXd u;
          const double cc = value(cand, &u);
          ++out.ascent_evaluations;
          if (cc > cx) {
            x = cand;
            cx = cc;
            improved = true;
            if (cc > out.worst) {
              out.worst = cc;
              out.worst_state = cand;
              out.worst_input = u;
            }
            step *= 1.5;
            break;
          }
        }
        step *= 0.5;
      }
      if (!improved) break;
    }
  }
  out.holds = out.worst <= options.tolerance;
  return out;
}

ClfCheck CheckRobustClf(const System& system, const DifferentiableMap& V,
                        const DifferentiableMap& q, const SphereWorld& world,
                        const ClfCheckOptions& options) {
  CheckMaps("CheckRobustClf", system, V, q);
  if (world.dim() != system.state_dim()) {
    std::ostringstream os;
    os << "CheckRobustClf: world.dim() = " << world.dim()
       << " != system.state_dim() = " << system.state_dim();
    throw InvalidArgumentError(os.str());
  }
  std::string why;
  if (!options.IsValid(world, &why)) throw InvalidArgumentError("CheckRobustClf: options: " + why);
  std::int64_t rejected_excluded = 0;
  ClfSampledSet set;
  set.scale = world.workspace_radius();
  set.contains = [&](const Eigen::VectorXd& x) {
    return world.Clearance(x).distance >= options.margin && !InExcluded(x, options.excluded);
  };
  // The samples, in batches of SampleAdmissible with derived seeds, until
  // `count` fall outside the excluded balls.
  set.sample = [&](int count, std::uint64_t seed0) {
    std::vector<Eigen::VectorXd> points;
    points.reserve(static_cast<std::size_t>(count));
    for (std::uint64_t batch = 0; static_cast<int>(points.size()) < count; ++batch) {
      if (batch > 1000) {
        std::ostringstream os;
        os << "CheckRobustClf: options.excluded leave too little of the set: " << points.size()
           << " of " << count << " samples after " << rejected_excluded << " excluded draws";
        throw InvalidArgumentError(os.str());
      }
      const int want = count - static_cast<int>(points.size());
      const std::uint64_t seed = seed0 + batch * 0x9E3779B97F4A7C15ULL;
      for (Eigen::VectorXd& x : world.SampleAdmissible(want, options.margin, seed)) {
        if (InExcluded(x, options.excluded)) {
          ++rejected_excluded;
          continue;
        }
        points.push_back(std::move(x));
      }
    }
    return points;
  };
  ClfCheck out = CheckRobustClf(system, V, q, set, options);
  out.rejected_excluded = rejected_excluded;
  return out;
}

bool CriticalPointOptions::IsValid(const SphereWorld& world, std::string* why) const {
  std::ostringstream os;
  if (starts < 1) {
    os << "starts = " << starts << " (must be >= 1)";
  } else if (!(margin >= 0.0) || margin >= world.workspace_radius()) {
    os << "margin = " << margin << " (must be >= 0 and < the workspace radius)";
  } else if (iterations < 1) {
    os << "iterations = " << iterations << " (must be >= 1)";
  } else if (!(gradient_tolerance > 0.0) || !std::isfinite(gradient_tolerance)) {
    os << "gradient_tolerance = " << gradient_tolerance << " (must be finite and > 0)";
  } else if (!(merge_distance > 0.0) || !std::isfinite(merge_distance)) {
    os << "merge_distance = " << merge_distance << " (must be finite and > 0)";
  }
  const std::string msg = os.str();
  if (why) *why = msg;
  return msg.empty();
}

std::vector<CriticalPoint> FindCriticalPoints(const DifferentiableMap& V,
                                              const DifferentiableMap& gradient,
                                              const SphereWorld& world,
                                              const CriticalPointOptions& options) {
  const int n = world.dim();
  if (!V.eval || V.in_dim != n || V.out_dim != 1 || !gradient.eval || gradient.in_dim != n ||
      gradient.out_dim != n) {
    std::ostringstream os;
    os << "FindCriticalPoints: V is R^" << V.in_dim << " -> R^" << V.out_dim << " and gradient R^"
       << gradient.in_dim << " -> R^" << gradient.out_dim << " (need R^" << n << " -> R and R^" << n
       << " -> R^" << n << ")";
    throw InvalidArgumentError(os.str());
  }
  std::string why;
  if (!options.IsValid(world, &why))
    throw InvalidArgumentError("FindCriticalPoints: options: " + why);
  // Strictly inside: V may be undefined on the boundary.
  const double margin = std::max(options.margin, 1e-12 * world.workspace_radius());
  std::vector<CriticalPoint> found;
  for (const Eigen::VectorXd& start :
       world.SampleAdmissible(options.starts, margin, options.seed)) {
    Eigen::VectorXd x = start;
    Eigen::MatrixXd H;
    Eigen::VectorXd g = gradient.Linearize(x, &H);
    for (int it = 0; it < options.iterations && g.norm() > options.gradient_tolerance; ++it) {
      const Eigen::VectorXd d = -H.colPivHouseholderQr().solve(g);
      if (!d.allFinite()) break;
      double t = 1.0;
      bool moved = false;
      for (int k = 0; k < 60; ++k, t *= 0.5) {
        const Eigen::VectorXd cand = x + t * d;
        if (world.Clearance(cand).distance < margin) continue;
        Eigen::MatrixXd Hc;
        const Eigen::VectorXd gc = gradient.Linearize(cand, &Hc);
        if (gc.allFinite() && gc.norm() < g.norm()) {
          x = cand;
          g = gc;
          H = Hc;
          moved = true;
          break;
        }
      }
      if (!moved) break;
    }
    if (!(g.norm() <= options.gradient_tolerance)) continue;
    if ((x - world.goal()).norm() < options.merge_distance) continue;
    bool duplicate = false;
    for (const CriticalPoint& c : found)
      if ((c.x - x).norm() < options.merge_distance) duplicate = true;
    if (duplicate) continue;
    CriticalPoint c;
    c.x = x;
    c.value = V.Value(x)(0);
    c.gradient_norm = g.norm();
    const Eigen::MatrixXd Hs = 0.5 * (H + H.transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Hs);
    c.hessian_eigenvalues = eig.eigenvalues();
    for (Eigen::Index i = 0; i < c.hessian_eigenvalues.size(); ++i)
      if (c.hessian_eigenvalues[i] < 0) ++c.negative_eigenvalues;
    found.push_back(std::move(c));
  }
  std::sort(found.begin(), found.end(),
            [](const CriticalPoint& a, const CriticalPoint& b) { return a.value < b.value; });
  return found;
}

}  // namespace spherecover::mpc
