// A robust cover MPC for a user-defined 4-dimensional system, built against
// an installed spherecover (see CMakeLists.txt next to this file).
//
// The system: two masses on springs, coupled, with force inputs,
//   q1'' = -q1 + c (q2 - q1) + u1,   q2'' = -q2 + c (q1 - q2) + u2,
// state x = (q1, q2, q1', q2'), and the feedback law u = -D x' (damping).
// The closed loop is linear, xdot = M x, so its Lipschitz constant is the
// spectral norm of M, computed here exactly (Eigen's SVD).
#include <Eigen/SVD>
#include <cstdio>

#include "spherecover/core/data_dir.h"
#include "spherecover/core/version.h"
#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/closed_loop.h"

namespace {

constexpr double kCoupling = 0.5;
constexpr double kDamping = 1.2;

struct Oscillators {
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    xdot[0] = x[2];
    xdot[1] = x[3];
    xdot[2] = -x[0] + kCoupling * (x[1] - x[0]) + u[0];
    xdot[3] = -x[1] + kCoupling * (x[0] - x[1]) + u[1];
  }
};

struct Damping {
  template <typename T>
  void operator()(const T* x, T* u) const {
    u[0] = -kDamping * x[2];
    u[1] = -kDamping * x[3];
  }
};

}  // namespace

int main() {
  using namespace spherecover::mpc;
  std::printf("spherecover %s (header %s), data in %s\n", spherecover::Version(),
              SPHERECOVER_VERSION_STRING, spherecover::DataDirectory().c_str());
  const double mu = 0.05;
  const System system = MakeFixedAutoDiffSystem<4, 2>("coupled oscillators", Oscillators{}, mu);
  FeedbackPolicy policy(system, MakeFixedAutoDiffMap<4, 2>(Damping{}), 1e-3);

  // L = |M|_2 for the closed loop xdot = M x (exact for a linear field).
  Eigen::MatrixXd M;
  policy.ClosedLoop().Linearize(Eigen::VectorXd::Zero(4), &M);
  const double L = Eigen::JacobiSVD<Eigen::MatrixXd>(M).singularValues()(0);

  RobustCoverMpcOptions o;
  o.delta = 0.1;
  o.eps = 0.02;
  o.lipschitz = L;
  o.cover = RobustCoverMpcOptions::CoverKind::kCentered;  // best lattice of dimension 4
  RobustCoverMpc mpc(policy, o);
  ClosedLoopOptions lo;
  lo.horizons = 20;
  const Perturbation g = RandomAdmissiblePerturbation(4, mu, 1.0, /*seed=*/42);
  const ClosedLoopResult r = RunClosedLoop(mpc, g, Eigen::Vector4d(1.0, -0.5, 0.0, 0.3), lo);
  std::printf("L = %.4f (exact), N = %d centres (%s), bound R* = %.5f\n", L,
              r.boundaries.back().n_centers, r.boundaries.back().cover_method.c_str(),
              r.steady_bound);
  std::printf(
      "%zu horizons: max boundary deviation %.5f, violations %d, compute per horizon %.2e s\n",
      r.boundaries.size(), r.max_boundary_deviation, r.violations, r.mean_compute_seconds);
  return r.violations == 0 && r.max_boundary_deviation <= r.steady_bound ? 0 : 1;
}
