// Copyright 2026 The spherecover Authors.
#include "spherecover/lattice/lattice.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>
#include <sstream>

#include "spherecover/core/error.h"

namespace spherecover {

const char* ToString(LatticeFamily family) {
  switch (family) {
    case LatticeFamily::kGeneric:
      return "generic";
    case LatticeFamily::kZn:
      return "Zn";
    case LatticeFamily::kAn:
      return "An";
    case LatticeFamily::kAnStar:
      return "An*";
    case LatticeFamily::kDn:
      return "Dn";
    case LatticeFamily::kDnStar:
      return "Dn*";
    case LatticeFamily::kE8:
      return "E8";
    case LatticeFamily::kLeech:
      return "Leech";
  }
  return "?";
}

const char* ToString(RadiusCertificate certificate) {
  switch (certificate) {
    case RadiusCertificate::kUnknown:
      return "unknown";
    case RadiusCertificate::kComputed:
      return "computed";
    case RadiusCertificate::kLiterature:
      return "literature";
    case RadiusCertificate::kLowerBound:
      return "lower_bound";
    case RadiusCertificate::kUpperBound:
      return "upper_bound";
  }
  return "?";
}

namespace {

Eigen::MatrixXd ToDouble(const RationalMatrix& g) {
  Eigen::MatrixXd m(g.rows(), g.cols());
  for (int i = 0; i < g.rows(); ++i)
    for (int j = 0; j < g.cols(); ++j) m(i, j) = g(i, j).ToDouble();
  return m;
}

// " (gram[0][1] = 2 but gram[1][0] = 1)": the most asymmetric pair.
std::string AsymmetryDetail(const Eigen::MatrixXd& g) {
  int bi = 0, bj = 0;
  double worst = -1.0;
  for (int i = 0; i < g.rows(); ++i)
    for (int j = i + 1; j < g.cols(); ++j)
      if (std::fabs(g(i, j) - g(j, i)) > worst) {
        worst = std::fabs(g(i, j) - g(j, i));
        bi = i;
        bj = j;
      }
  std::ostringstream os;
  os.precision(17);
  os << " (gram[" << bi << "][" << bj << "] = " << g(bi, bj) << " but gram[" << bj << "][" << bi
     << "] = " << g(bj, bi) << ")";
  return os.str();
}

// " (pivot 2 of the LDL' factorization is -3 <= 0)": where Gaussian
// elimination of a symmetric matrix first meets a non-positive pivot.
std::string DefinitenessDetail(const Eigen::MatrixXd& gram) {
  Eigen::MatrixXd a = 0.5 * (gram + gram.transpose());
  const int n = static_cast<int>(a.rows());
  for (int k = 0; k < n; ++k) {
    const double d = a(k, k);
    if (!(d > 0)) {
      std::ostringstream os;
      os.precision(6);
      os << " (pivot " << k << " of its LDL' factorization is " << d << " <= 0)";
      return os.str();
    }
    for (int i = k + 1; i < n; ++i)
      for (int j = k + 1; j < n; ++j) a(i, j) -= a(i, k) * a(k, j) / d;
  }
  return " (a leading principal minor is <= 0)";
}

}  // namespace

Lattice::Lattice(std::string name, RationalMatrix gram) : name_(std::move(name)) {
  if (gram.rows() == 0 || gram.rows() != gram.cols()) {
    std::ostringstream os;
    os << "lattice '" << name_ << "': gram must be square and non-empty, got " << gram.rows() << "x"
       << gram.cols();
    throw InvalidArgumentError(os.str());
  }
  if (!gram.IsSymmetric()) {
    throw InvalidArgumentError("lattice '" + name_ + "': gram is not symmetric" +
                               AsymmetryDetail(ToDouble(gram)));
  }
  if (!IsPositiveDefinite(gram)) {
    throw InvalidArgumentError("lattice '" + name_ + "': gram is not positive definite" +
                               DefinitenessDetail(ToDouble(gram)));
  }
  gram_ = ToDouble(gram);
  exact_gram_ = std::move(gram);
  Init();
}

Lattice::Lattice(std::string name, const Eigen::MatrixXd& gram) : name_(std::move(name)) {
  if (gram.rows() == 0 || gram.rows() != gram.cols()) {
    std::ostringstream os;
    os << "lattice '" << name_ << "': gram must be square and non-empty, got " << gram.rows() << "x"
       << gram.cols();
    throw InvalidArgumentError(os.str());
  }
  for (int i = 0; i < gram.rows(); ++i)
    for (int j = 0; j < gram.cols(); ++j)
      if (!std::isfinite(gram(i, j))) {
        std::ostringstream os;
        os << "lattice '" << name_ << "': gram[" << i << "][" << j << "] is " << gram(i, j)
           << ", not a finite number";
        throw InvalidArgumentError(os.str());
      }
  const double scale = gram.cwiseAbs().maxCoeff();
  if ((gram - gram.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    throw InvalidArgumentError("lattice '" + name_ + "': gram is not symmetric" +
                               AsymmetryDetail(gram));
  }
  gram_ = 0.5 * gram + 0.5 * gram.transpose();  // no overflow near DBL_MAX
  Init();
}

namespace {
// ln(1e12): the largest |ln det^(1/n)| a lattice may have (see Init).
constexpr double kMaxLogScale = 27.631021115928547;
}  // namespace

void Lattice::Init() {
  Eigen::LLT<Eigen::MatrixXd> llt(gram_);
  if (llt.info() != Eigen::Success ||
      (llt.matrixL().toDenseMatrix().diagonal().array() <= 0).any()) {
    throw InvalidArgumentError("lattice '" + name_ + "': gram is not positive definite" +
                               DefinitenessDetail(gram_));
  }
  basis_ = llt.matrixU();
  // The scale det^(1/n), from logarithms so that it cannot overflow. Far
  // from 1 the library's absolute tolerances stop holding (Z^3 scaled by
  // 1e-20 runs 8x slower, by 1e-30 or 1e30 it fails in the enumeration or
  // the decoder); twelve decades either way are refused up front.
  double log_scale = 0.0;
  for (int i = 0; i < dim(); ++i) log_scale += 2.0 * std::log(basis_(i, i));
  log_scale /= dim();
  if (!(std::fabs(log_scale) <= kMaxLogScale)) {
    std::ostringstream os;
    os.precision(3);
    os << "lattice '" << name_ << "': gram has scale det^(1/n) = " << std::exp(log_scale)
       << ", outside [1e-12, 1e12] where the library's tolerances hold; multiply the Gram matrix "
          "by a power of 10 (covers scale with it)";
    throw InvalidArgumentError(os.str());
  }
  basis_inverse_ =
      basis_.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(dim(), dim()));
  const double diag = basis_.diagonal().prod();
  det_ = diag * diag;
  // The exact determinant, where it fits in a Rational (it does for every
  // construction; a user's Gram with long entries may not). Computed once:
  // reading a lattice file asks for it several times.
  if (exact_gram_) {
    try {
      exact_det_ = Determinant(*exact_gram_);
    } catch (const OverflowError&) {
      exact_det_.reset();
    }
  }
  if (exact_det_) det_ = exact_det_->ToDouble();
}

std::optional<Rational> Lattice::exact_det() const { return exact_det_; }

Eigen::VectorXd Lattice::Coefficients(const Eigen::VectorXd& x) const { return basis_inverse_ * x; }

void Lattice::set_natural_embedding(LatticeFamily family, Eigen::MatrixXd natural_basis) {
  if (natural_basis.cols() != dim() || natural_basis.rows() < dim()) {
    throw InvalidArgumentError("lattice '" + name_ + "': natural basis has the wrong size");
  }
  const Eigen::MatrixXd g = natural_basis.transpose() * natural_basis;
  if ((g - gram_).cwiseAbs().maxCoeff() > 1e-9 * gram_.cwiseAbs().maxCoeff()) {
    throw InvalidArgumentError("lattice '" + name_ + "': natural basis does not match the gram");
  }
  family_ = family;
  natural_basis_ = std::move(natural_basis);
  // M' M = G, so (G^-1 M') M = I: a left inverse mapping natural
  // coordinates (in the span of M) to coefficients.
  natural_to_coeff_ = gram_.ldlt().solve(natural_basis_.transpose());
}

Eigen::VectorXd Lattice::ToNatural(const Eigen::VectorXd& x) const {
  if (natural_basis_.size() == 0) return x;
  return natural_basis_ * (basis_inverse_ * x);
}

Eigen::VectorXd Lattice::FromNatural(const Eigen::VectorXd& y) const {
  if (natural_basis_.size() == 0) return y;
  return basis_ * (natural_to_coeff_ * y);
}

void Lattice::set_min_norm(double value, std::optional<Rational> exact) {
  min_norm_ = value;
  exact_min_norm_ = std::move(exact);
}

double UnitBallVolume(int n) { return std::pow(M_PI, 0.5 * n) / std::tgamma(0.5 * n + 1.0); }

double Thickness(int n, double covering_radius_squared, double det) {
  return UnitBallVolume(n) * std::pow(covering_radius_squared, 0.5 * n) / std::sqrt(det);
}

std::optional<double> Lattice::thickness() const {
  // An upper bound on rho gives an upper bound on Theta: the thickness that
  // the lattice is certified to achieve, which is what a cover uses.
  if (!covering_radius_ || covering_radius_->certificate == RadiusCertificate::kUnknown ||
      covering_radius_->certificate == RadiusCertificate::kLowerBound) {
    return std::nullopt;
  }
  return Thickness(dim(), covering_radius_->squared, det_);
}

std::optional<double> Lattice::normalized_thickness() const {
  const auto t = thickness();
  if (!t) return std::nullopt;
  return *t / UnitBallVolume(dim());
}

}  // namespace spherecover
