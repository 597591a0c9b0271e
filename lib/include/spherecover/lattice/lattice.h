// Copyright 2026 The spherecover Authors.
/// \file
/// A full-rank lattice in R^n, given by its Gram matrix.
///
/// A Lattice is the set {B c : c in Z^n} for a basis B whose Gram matrix is
/// G = B' B. The Gram matrix is the primary data: exact (rational) where the
/// lattice has an exact description, otherwise floating. The floating basis is
/// derived from G by Cholesky, so basis() is upper triangular with a positive
/// diagonal and points are expressed in that frame ("the Cholesky frame").
///
/// A lattice built by a named construction (A_n, E8, Leech, ...) may also carry
/// its natural embedding: a matrix M (m x n, m >= n, M' M = G) whose columns
/// are the same basis vectors in the coordinates the literature uses (A_n in
/// the hyperplane sum x = 0 of R^{n+1}, Leech in Z^24 / sqrt 8). Fast decoders
/// work in those coordinates; ToNatural/FromNatural map between the frames.
///
/// Invariants: dim() >= 1; G symmetric positive definite (checked exactly when
/// G is rational). Thickness is Theta = V_n rho^n / sqrt(det G) (Conway &
/// Sloane SPLAG ch. 2 sec. 1.3; docs/theory.md, section 3).
///
/// Thread safety: a Lattice is an immutable value after construction except
/// for the set_* metadata mutators; const methods may be called concurrently.
#ifndef SPHERECOVER_LATTICE_LATTICE_H_
#define SPHERECOVER_LATTICE_LATTICE_H_

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "spherecover/core/rational.h"

namespace spherecover {

/// Which fast decoder (if any) applies to a lattice's natural embedding.
enum class LatticeFamily {
  kGeneric,  ///< no closed-form decoder: use Schnorr-Euchner enumeration
  kZn,       ///< Z^n in R^n
  kAn,       ///< A_n in {x in Z^{n+1} : sum x = 0}
  kAnStar,   ///< A_n* in the hyperplane sum x = 0 of R^{n+1}
  kDn,       ///< D_n: x in Z^n, sum x even
  kDnStar,   ///< D_n* = Z^n u (Z^n + (1/2,...,1/2))
  kE8,       ///< E8 = D8 u (D8 + (1/2)^8), even coordinate system
  kLeech,    ///< Leech lattice in Z^24 / sqrt(8) (Golay-code construction)
};
/// Short name of a family ("generic", "Zn", "An", "An*", "Dn", "Dn*", "E8",
/// "Leech"), as used in lattice files and reports; "?" for an invalid value.
const char* ToString(LatticeFamily family);

/// How the covering radius stored with a lattice is known.
enum class RadiusCertificate {
  kUnknown,     ///< not determined; only a lower bound may be present
  kComputed,    ///< exactly: the Voronoi cell's vertices, or a Delaunay certificate
  kLiterature,  ///< a published value (source() cites it), checked both ways
  kLowerBound,  ///< neither computable here nor published: the stored value is
                ///< the largest distance the adversarial search found
  kUpperBound,  ///< a proven upper bound (source() states the proof), checked
                ///< against the adversarial search: a lattice scaled so that
                ///< the bound is eps covers at radius eps, and thickness() is
                ///< an upper bound on the true thickness. No deep hole.
};
/// Name of a certificate ("unknown", "computed", "literature",
/// "lower_bound", "upper_bound"), as used in lattice files and reports; "?"
/// if invalid.
const char* ToString(RadiusCertificate certificate);

/// The covering radius of a lattice (the circumradius of its Voronoi cell;
/// covering_radius.h) with how it is known.
struct CoveringRadius {
  /// Squared covering radius at the lattice's stored scale.
  double squared = 0.0;
  /// Exact value when known (computed from a rational Voronoi cell, or a
  /// closed form from the literature).
  std::optional<Rational> squared_exact;
  /// How `squared` is known: kComputed and kLiterature certify the value,
  /// kUpperBound certifies an upper bound (enough for a cover), kLowerBound
  /// and kUnknown certify nothing.
  RadiusCertificate certificate = RadiusCertificate::kUnknown;
  /// A point attaining the covering radius (a deep hole), in the Cholesky
  /// frame. Empty if not known.
  Eigen::VectorXd deep_hole;
  /// Citation for kLiterature, or a short description of the method.
  std::string source;
};

/// A full-rank lattice in R^n given by its Gram matrix, with optional
/// natural embedding and metadata (see the file comment for the frames, the
/// invariants and thread safety).
class Lattice {
 public:
  /// Exact Gram matrix. Throws InvalidArgumentError (naming `name`) if gram is
  /// empty, not square, not symmetric or not positive definite, or if its
  /// scale det^(1/n) lies outside [1e-12, 1e12] (basis vectors of length
  /// about 1e-6 to 1e6; beyond, the library's absolute tolerances fail).
  Lattice(std::string name, RationalMatrix gram);
  /// Floating Gram matrix, for user lattices with no exact form. Same checks,
  /// with a relative symmetry tolerance of 1e-12 and a Cholesky test; NaN or
  /// inf entries are rejected.
  Lattice(std::string name, const Eigen::MatrixXd& gram);

  /// Catalog or user name ("A6*", "E8", "Leech").
  const std::string& name() const { return name_; }
  /// Dimension n >= 1 (the lattice has rank n in R^n).
  int dim() const { return static_cast<int>(gram_.rows()); }
  /// Exact Gram matrix, if the lattice has one.
  const std::optional<RationalMatrix>& exact_gram() const { return exact_gram_; }
  /// Floating Gram matrix G (n x n, symmetric positive definite); the
  /// rounded exact_gram() when that exists.
  const Eigen::MatrixXd& gram() const { return gram_; }
  /// Upper-triangular basis B (columns are basis vectors), B' B = gram().
  const Eigen::MatrixXd& basis() const { return basis_; }
  double det() const { return det_; }  ///< det of the Gram matrix
  /// Exact det G when the Gram matrix is exact; empty otherwise, and empty
  /// if the determinant does not fit in a Rational.
  std::optional<Rational> exact_det() const;

  /// Coefficients c (B c = x) of a point x in the Cholesky frame.
  Eigen::VectorXd Coefficients(const Eigen::VectorXd& x) const;

  /// --- Metadata set by constructions and the catalog ---------------------
  LatticeFamily family() const { return family_; }
  /// Columns are the basis vectors in natural coordinates (m x n).
  const Eigen::MatrixXd& natural_basis() const { return natural_basis_; }
  /// Sets the natural embedding. Throws InvalidArgumentError unless
  /// M' M == gram() to 1e-9 relative.
  void set_natural_embedding(LatticeFamily family, Eigen::MatrixXd natural_basis);
  /// x (Cholesky frame, R^n) -> natural coordinates (R^m), and back. Without a
  /// natural embedding both are the identity.
  ///@{
  Eigen::VectorXd ToNatural(const Eigen::VectorXd& x) const;
  Eigen::VectorXd FromNatural(const Eigen::VectorXd& y) const;
  ///@}

  /// Other names the catalog accepts for this lattice ("A2" for "A2*").
  ///@{
  const std::vector<std::string>& aliases() const { return aliases_; }
  void set_aliases(std::vector<std::string> aliases) { aliases_ = std::move(aliases); }
  ///@}
  /// How the lattice was built ("A_n* as the dual of A_n, n = 6").
  ///@{
  const std::string& construction() const { return construction_; }
  void set_construction(std::string c) { construction_ = std::move(c); }
  ///@}

  /// Minimal norm (squared length of a shortest nonzero vector), floating
  /// and exact; empty until set by a construction, the catalog or
  /// FindShortestVector. set_min_norm does not verify the value.
  ///@{
  const std::optional<double>& min_norm() const { return min_norm_; }
  const std::optional<Rational>& exact_min_norm() const { return exact_min_norm_; }
  void set_min_norm(double value, std::optional<Rational> exact = std::nullopt);
  ///@}

  /// The stored covering radius at this lattice's scale, with its
  /// certificate; empty until set (by the catalog or the user). The setter
  /// does not verify it: CheckLattice (catalog.h) does.
  ///@{
  const std::optional<CoveringRadius>& covering_radius() const { return covering_radius_; }
  void set_covering_radius(CoveringRadius rho) { covering_radius_ = std::move(rho); }
  ///@}

  /// Theta = V_n rho^n / sqrt(det), and Theta / V_n. Empty without a covering
  /// radius or when only a lower bound is known; an upper bound on the true
  /// values when the radius is a kUpperBound (a thickness the lattice is
  /// certified to achieve).
  ///@{
  std::optional<double> thickness() const;
  std::optional<double> normalized_thickness() const;
  ///@}

 private:
  void Init();

  std::string name_;
  std::optional<RationalMatrix> exact_gram_;
  Eigen::MatrixXd gram_;
  Eigen::MatrixXd basis_;
  Eigen::MatrixXd basis_inverse_;
  double det_ = 0.0;
  std::optional<Rational> exact_det_;  ///< set by Init when it fits
  LatticeFamily family_ = LatticeFamily::kGeneric;
  Eigen::MatrixXd natural_basis_;
  Eigen::MatrixXd natural_to_coeff_;  ///< left inverse of natural_basis_
  std::vector<std::string> aliases_;
  std::string construction_;
  std::optional<double> min_norm_;
  std::optional<Rational> exact_min_norm_;
  std::optional<CoveringRadius> covering_radius_;
};

/// Volume of the unit ball in R^n, pi^{n/2} / Gamma(n/2 + 1).
double UnitBallVolume(int n);

/// Thickness from a squared covering radius and a Gram determinant.
double Thickness(int n, double covering_radius_squared, double det);

}  // namespace spherecover

#endif  // SPHERECOVER_LATTICE_LATTICE_H_
