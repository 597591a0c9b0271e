// Copyright 2026 The spherecover Authors.
/// \file
/// Shell covers: a ball covered by the balls centred on a scaled spherical
/// code, with or without a ball at the centre (docs/covers.md "Shell covers
/// and the fewest cover"; the proof is docs/theory.md section 4a).
///
/// For a code U of covering angle theta (lattice/spherical_code.h, c = cos
/// theta) and the ball B(0, R), put the centres at t u, u in U, and perhaps
/// one at 0. A point x = s w (|w| = 1, s <= R) has a code point u within
/// angle theta of w, so its distance to t u is at most
/// sqrt(s^2 + t^2 - 2 s t c), a convex function of s. Hence the largest gap
/// of the cover is at most
///
///   g = max(t, sqrt(R^2 + t^2 - 2 R t c))        without a central ball,
///   g = max(t / (2c), sqrt(R^2 + t^2 - 2 R t c)) with one
///
/// (with the central ball, points with s <= t/(2c) are nearer the centre).
/// g is homogeneous in R, g = R gamma, and the best shell radius gives
///
///   no central ball: gamma = sin theta (t = R c) if theta >= 45 deg,
///                    else 1/(2c) (t = R/(2c));
///   central ball:    gamma = sin theta (t = R c) if theta >= 30 deg,
///                    else 1/(4c^2 - 1) (t = R/(2c(1 - 1/(4c^2)))).
///
/// So a code covers the ratios R/eps <= 1/gamma, and no shell radius does
/// better (the bound is attained on the sphere in the direction of a deep
/// hole of the code). For the unit ball the simplex (n + 1 balls) gives
/// r = sqrt(1 - 1/n^2), the optimum for n + 1 balls (the Euler inequality
/// R >= n r of an n-simplex's circum- and inradius; docs/theory.md), and the
/// cross-polytope (2n balls) gives sqrt(1 - 1/n).
///
/// Certificate: kind kShell, covered = true, max_gap = g plus the rounding
/// allowance of the stored centres (zero at the origin; as for a lattice
/// cover far from the origin, the cover is built at eps' = eps - allowance):
/// a proof by construction, valid in every dimension.
///
/// Thread safety: the functions are reentrant.
#ifndef SPHERECOVER_COVER_SHELL_COVER_H_
#define SPHERECOVER_COVER_SHELL_COVER_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "spherecover/cover/ball_cover.h"

namespace spherecover {

/// The best shell radius for a code of covering angle cos_angle = cos theta
/// in (0, 1]: returns gamma = g / R and sets *shell_factor = t / R (formulas
/// in the file comment). Throws InvalidArgumentError unless 0 < cos_angle <= 1.
double ShellGapFactor(double cos_angle, bool central_ball, double* shell_factor);

/// Settings of PlanShellCover and MakeShellCover.
struct ShellCoverOptions {
  /// Codes with more points than this are not considered. >= 1.
  std::int64_t max_centres = 1'000'000;
  /// False, with *why naming the field and value, if out of range.
  bool IsValid(std::string* why) const;
};

/// One shell design for the ratio R/eps.
struct ShellCoverDesign {
  std::string code;              ///< SphericalCode::name
  std::string code_certificate;  ///< SphericalCode::certificate
  /// SphericalCode::angle_is_bound: the code's angle is only bounded, so
  /// the cover's witness is the deepest point known, not a point at the
  /// largest gap.
  bool code_angle_is_bound = false;
  int code_size = 0;          ///< points of the code
  bool central_ball = false;  ///< a centre at the ball's centre too
  double gap_factor = 0.0;    ///< gamma: the largest gap is at most gamma R
  double shell_factor = 0.0;  ///< t / R
  /// Centres: code_size, plus one with the central ball.
  std::int64_t count() const { return code_size + (central_ball ? 1 : 0); }
  /// "cross-polytope", "E8-roots+centre", or "centre" for the central ball
  /// alone (code_size 0, which covers R/eps <= 1); BallCover::method is
  /// "shell:" and this.
  std::string name() const {
    return code_size == 0 ? code : code + (central_ball ? "+centre" : "");
  }
};

/// The design with the fewest centres among the central ball alone (for
/// R/eps <= 1) and every certified code of the dimension with or without a
/// central ball that covers the ratio R/eps = ratio, ties broken by the
/// smaller gap, then by the order of ShellCoverDesigns; nullopt when no
/// code within options.max_centres covers it. Planned from the codes'
/// descriptions (CertifiedCodeDescriptions, lattice/spherical_code.h): no
/// point set is built, so the cost does not grow with the codes' sizes.
/// Throws InvalidArgumentError for dim outside 1..24, ratio not finite and
/// > 0, or invalid options.
std::optional<ShellCoverDesign> PlanShellCover(int dim, double ratio,
                                               const ShellCoverOptions& options = {});

/// The design MakeShellCover(ball, eps, options) builds, without building
/// it: PlanShellCover at the ratio R / eps', where eps' <= eps allows for
/// the rounding of centres stored far from the origin. Throws as
/// MakeShellCover does, except that an unreachable ratio gives nullopt.
std::optional<ShellCoverDesign> PlanShellCover(const Ball& ball, double eps,
                                               const ShellCoverOptions& options = {});

/// The design of PlanShellCover(ball, eps, options), or, where no certified
/// code reaches the ratio, the InvalidArgumentError of MakeShellCover (which
/// names the largest ratio that one does). Throws as MakeShellCover.
ShellCoverDesign RequireShellCoverPlan(const Ball& ball, double eps,
                                       const ShellCoverOptions& options = {});

/// Every design PlanShellCover considers, whether it covers ratio or not,
/// with the largest ratio each covers (1 / gap_factor), for tables: the
/// central ball alone, then for each code of CertifiedCodeDescriptions(dim,
/// options.max_centres), in its order, the code alone and (when it has at
/// most max_centres - 1 points) the code with a central ball. The fields
/// are those the codes' built point sets (CertifiedCodes) give, bit for
/// bit; no point set is built.
std::vector<ShellCoverDesign> ShellCoverDesigns(int dim, const ShellCoverOptions& options = {});

/// The shell cover of `ball` (Euclidean, or an ellipsoid: built in y = L'(x -
/// c), P = L L', and mapped back) at radius eps from PlanShellCover's
/// design; of the certified codes, only the chosen one is built
/// (MakeCertifiedCode). method "shell:" + ShellCoverDesign::name();
/// certificate as in the file comment. Throws InvalidArgumentError for an
/// invalid ball, eps not finite and > 0, invalid options, a ratio that no
/// certified code covers (the message names the largest ratio that one
/// does), or a ball too far from the origin for its centres to be stored.
BallCover MakeShellCover(const Ball& ball, double eps, const ShellCoverOptions& options = {});

}  // namespace spherecover

#endif  // SPHERECOVER_COVER_SHELL_COVER_H_
