// Copyright 2026 The spherecover Authors.
// Shell covers: centres on a scaled spherical code (shell_cover.h).
#include "spherecover/cover/shell_cover.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/format_internal.h"
#include "cover/placement_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/cover/certificate.h"
#include "spherecover/lattice/spherical_code.h"

namespace spherecover {
namespace {

// The bound of shell_cover.h for the unit ball at shell radius t: the
// largest gap of {t u} (and 0 with the central ball) is at most this.
double GapAt(double c, bool central_ball, double t) {
  const double outer = std::sqrt(std::max(0.0, (t - c) * (t - c) + 1.0 - c * c));
  const double inner = central_ball ? t / (2.0 * c) : t;
  return std::max(inner, outer);
}

using spherecover::internal::RoundTrip;

// Planning needs a code's size and angle only, so the designs come from the
// descriptions (CertifiedCodeDescriptions): building the points of every
// code to pick one would cost up to the 240 E8 roots or the 1104 D24 roots
// per plan.
ShellCoverDesign Design(const SphericalCodeDescription& code, bool central_ball) {
  ShellCoverDesign d;
  d.code = code.name;
  d.code_certificate = code.certificate;
  d.code_angle_is_bound = code.angle_is_bound;
  d.code_size = static_cast<int>(code.size);
  d.central_ball = central_ball;
  d.gap_factor = ShellGapFactor(code.cos_angle, central_ball, &d.shell_factor);
  return d;
}

void CheckOptions(const ShellCoverOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidArgumentError("shell cover: options." + why);
}

}  // namespace

double ShellGapFactor(double cos_angle, bool central_ball, double* shell_factor) {
  const double c = cos_angle;
  if (!(c > 0.0 && c <= 1.0)) {
    throw InvalidArgumentError("ShellGapFactor: cos_angle = " + RoundTrip(c) +
                               " must be in (0, 1]");
  }
  double t;
  if (c * c <= (central_ball ? 0.75 : 0.5)) {
    t = c;  // theta >= 30 (45) degrees: the sphere decides, gap sin theta
  } else if (!central_ball) {
    t = 1.0 / (2.0 * c);  // the origin and the sphere balance
  } else {
    t = 1.0 /
        (2.0 * c * (1.0 - 1.0 / (4.0 * c * c)));  // the central ball's reach and the sphere balance
  }
  if (shell_factor) *shell_factor = t;
  // Evaluated at t rather than taken from the closed form, and raised by a
  // few ulps, so that it bounds the gap of the t actually used.
  return GapAt(c, central_ball, t) * (1.0 + 8 * std::numeric_limits<double>::epsilon());
}

bool ShellCoverOptions::IsValid(std::string* why) const {
  if (max_centres >= 1) return true;
  if (why) *why = "max_centres = " + std::to_string(max_centres) + " must be >= 1";
  return false;
}

std::vector<ShellCoverDesign> ShellCoverDesigns(int dim, const ShellCoverOptions& options) {
  if (dim < 1 || dim > 24) {
    throw InvalidArgumentError("shell cover: dim = " + std::to_string(dim) + " must be in 1..24");
  }
  CheckOptions(options);
  std::vector<ShellCoverDesign> designs;
  // The degenerate design: the central ball alone covers R/eps <= 1.
  ShellCoverDesign centre;
  centre.code = "centre";
  centre.code_certificate = "one ball at the centre covers a ball of radius at most its own";
  centre.central_ball = true;
  centre.gap_factor = 1.0;
  designs.push_back(centre);
  for (const SphericalCodeDescription& code : CertifiedCodeDescriptions(dim, options.max_centres)) {
    designs.push_back(Design(code, false));
    if (code.size + 1 <= options.max_centres) designs.push_back(Design(code, true));
  }
  return designs;
}

std::optional<ShellCoverDesign> PlanShellCover(int dim, double ratio,
                                               const ShellCoverOptions& options) {
  if (!std::isfinite(ratio) || !(ratio > 0)) {
    throw InvalidArgumentError("shell cover: ratio R/eps = " + RoundTrip(ratio) +
                               " must be finite and > 0");
  }
  std::optional<ShellCoverDesign> best;
  for (const ShellCoverDesign& d : ShellCoverDesigns(dim, options)) {
    if (!(ratio * d.gap_factor <= 1.0 + kCoverTolerance)) continue;
    if (!best || d.count() < best->count() ||
        (d.count() == best->count() && d.gap_factor < best->gap_factor)) {
      best = d;
    }
  }
  return best;
}

namespace {

struct Frame {
  Eigen::MatrixXd back;  // x = c + back y (identity or L'^{-1})
  double eps_placed;     // the radius the cover is built at (PlacementEps)
};

Frame MakeFrame(const Ball& ball, double eps, const ShellCoverOptions& options) {
  ball.Validate();
  if (!std::isfinite(eps) || !(eps > 0)) {
    throw InvalidArgumentError("shell cover: eps = " + RoundTrip(eps) + " must be finite and > 0");
  }
  CheckOptions(options);
  Eigen::MatrixXd lt;
  Frame f;
  internal::NormFrame(ball, &lt, &f.back);
  // Built at eps' <= eps so that the centres as stored still cover at eps.
  f.eps_placed = internal::PlacementEps(ball, eps, lt, "shell cover");
  return f;
}

}  // namespace

std::optional<ShellCoverDesign> PlanShellCover(const Ball& ball, double eps,
                                               const ShellCoverOptions& options) {
  const Frame f = MakeFrame(ball, eps, options);
  return PlanShellCover(ball.dim(), ball.radius / f.eps_placed, options);
}

namespace {

// The plan at the ratio ratio, or the error naming the largest ratio a
// certified code covers.
ShellCoverDesign PlanOrThrow(int n, double ratio, const ShellCoverOptions& options) {
  std::optional<ShellCoverDesign> plan = PlanShellCover(n, ratio, options);
  if (plan) return *plan;
  double reach = 0.0;
  std::string by;
  for (const ShellCoverDesign& d : ShellCoverDesigns(n, options)) {
    if (1.0 / d.gap_factor > reach) {
      reach = 1.0 / d.gap_factor;
      by = d.code + " (" + std::to_string(d.count()) + " centres)";
    }
  }
  throw InvalidArgumentError(
      "shell cover: R/eps = " + RoundTrip(ratio) + " in dimension " + std::to_string(n) +
      " is beyond every certified spherical code with at most " +
      std::to_string(options.max_centres) + " points; the largest ratio covered is " +
      RoundTrip(reach) + ", by " + by);
}

}  // namespace

ShellCoverDesign RequireShellCoverPlan(const Ball& ball, double eps,
                                       const ShellCoverOptions& options) {
  const Frame f = MakeFrame(ball, eps, options);
  return PlanOrThrow(ball.dim(), ball.radius / f.eps_placed, options);
}

BallCover MakeShellCover(const Ball& ball, double eps, const ShellCoverOptions& options) {
  const Frame f = MakeFrame(ball, eps, options);
  const int n = ball.dim();
  const Eigen::MatrixXd& back = f.back;
  const double eps_placed = f.eps_placed;
  const double ratio = ball.radius / eps_placed;
  const ShellCoverDesign plan = PlanOrThrow(n, ratio, options);
  // The plan has chosen one code: only its points are built.
  SphericalCode code;
  if (plan.code_size == 0) {  // the central ball alone
    code.name = plan.code;
    code.points.resize(n, 0);
    code.deep_hole = Eigen::VectorXd::Unit(n, 0);
    code.certificate = plan.code_certificate;
  } else {
    code = MakeCertifiedCode(n, plan.code);
  }
  const double t = plan.shell_factor * ball.radius;
  BallCover cover;
  cover.ball = ball;
  cover.eps = eps;
  const int count = static_cast<int>(plan.count());
  cover.centers.resize(n, count);
  for (int k = 0; k < code.size(); ++k)
    cover.centers.col(k) = ball.center + back * (t * code.points.col(k));
  if (plan.central_ball) cover.centers.col(count - 1) = ball.center;
  cover.method = "shell:" + plan.name();
  Certificate& cert = cover.certificate;
  cert.kind = CertificateKind::kShell;
  // The construction's bound, plus what storing the centres may add (zero
  // at the origin): each stored centre is within eps - eps_placed of its
  // intended place.
  cert.max_gap = plan.gap_factor * ball.radius + (eps - eps_placed);
  cert.covered = cert.max_gap <= eps * (1.0 + kCoverTolerance);
  cert.witness = ball.center + back * (ball.radius * code.deep_hole);
  cert.witness_attains_gap = !code.angle_is_bound;
  std::ostringstream os;
  os.precision(9);
  if (code.size() == 0) {
    os << "shell construction: the central ball alone (" << code.certificate
       << "); largest gap <= R";
  } else {
    os << "shell construction: " << code.size() << " centres on the " << code.name
       << " code (cos theta = " << code.cos_angle << ", " << code.certificate << ") at radius " << t
       << (plan.central_ball ? " and one at the centre" : "")
       << "; largest gap <= " << plan.gap_factor << " R (docs/theory.md, section 4a)";
    if (code.angle_is_bound) {
      os << "; the angle is a bound, so the witness, the deepest point known, has a smaller gap";
    }
  }
  if (eps_placed < eps)
    os << "; built at eps - " << (eps - eps_placed) << " for the rounding of the stored centres";
  cert.method = os.str();
  return cover;
}

}  // namespace spherecover
