// Copyright 2026 The spherecover Authors.
// Private: allocation-free evaluation of the OCP transcription (ocp.h) on
// raw buffers, shared by OcpTranscription and the Ceres cost functions.
#ifndef SPHERECOVER_SRC_MPC_OCP_INTERNAL_H_
#define SPHERECOVER_SRC_MPC_OCP_INTERNAL_H_

#include <Eigen/Core>
#include <vector>

#include "spherecover/mpc/ocp.h"

namespace spherecover::mpc::internal {

// Evaluates Phi (RK4 with its exact Jacobians), the running residual and
// the terminal residual of one transcription. Holds scratch buffers, so one
// evaluator must not be used by two threads at once; the transcription it
// refers to must outlive it. Jacobians are column-major.
class OcpEvaluator {
 public:
  explicit OcpEvaluator(const mpc::OcpTranscription& transcription);

  int n() const { return n_; }
  int m() const { return m_; }
  // p of the running residual (0 if q = 0).
  int running_dim() const { return p_; }
  // Size of the terminal least-squares residual: 1 for a scalar V, p_V for
  // terminal_residual, 0 without a terminal cost.
  int terminal_dim() const { return pt_; }

  // x_next = Phi(x, u); J_x (n x n) and J_u (n x m) if not null.
  void Step(const double* x, const double* u, double* x_next, double* J_x, double* J_u);
  // r(x, u) (p values); J_x (p x n) and J_u (p x m) if not null.
  void Running(const double* x, const double* u, double* r, double* J_x, double* J_u);
  // The terminal least-squares residual rho_T with |rho_T|^2 / 2 = w V(x)
  // (+ w * offset for a scalar V) and its Jacobian (terminal_dim x n) if not
  // null.
  void TerminalResidual(const double* x, double* r, double* J);
  // w V(x) and, if not null, its gradient (n values).
  double Terminal(const double* x, double* gradient);
  // (h/2) [q(x_i, u_i) + q(x_next, u_i)] and, where not null, its
  // gradients (n, m, n values).
  double StageCost(const double* x_i, const double* u_i, const double* x_next, double* g_x_i,
                   double* g_u_i, double* g_x_next);
  // J_h, the defects d_i = x_{i+1} - Phi(x_i, u_i) and their largest
  // max-norm (NaN if any is not finite), over knot vectors as in ocp.h.
  double Cost(const std::vector<Eigen::VectorXd>& states,
              const std::vector<Eigen::VectorXd>& inputs);
  void Defects(const std::vector<Eigen::VectorXd>& states,
               const std::vector<Eigen::VectorXd>& inputs, std::vector<Eigen::VectorXd>* defects);
  double MaxDefect(const std::vector<Eigen::VectorXd>& states,
                   const std::vector<Eigen::VectorXd>& inputs);

 private:
  // f at (point, u) into k; the n x (n+m) Jacobian into jac_ if want_jac.
  void Stage(const Eigen::VectorXd& point, const double* u, Eigen::VectorXd* k, bool want_jac);

  const mpc::OcpTranscription& t_;
  int n_ = 0;
  int m_ = 0;
  int p_ = 0;
  int pt_ = 0;
  bool user_running_ = false;
  Eigen::VectorXd sqrt_q_;  // sqrt of the state weights (size n or 0)
  Eigen::VectorXd x_ref_;   // size n
  Eigen::VectorXd sqrt_r_;  // sqrt of the input weights (size m or 0)

  // Scratch.
  Eigen::VectorXd xu_;
  Eigen::MatrixXd jac_;    // n x (n+m): the Jacobian of f at a stage point
  Eigen::MatrixXd jac_r_;  // p x (n+m): the Jacobian of the user's r
  Eigen::VectorXd xs_, xt_, k1_, k2_, k3_, k4_;
  Eigen::MatrixXd d1x_, d2x_, d3x_, d4x_, d1u_, d2u_, d3u_, d4u_;
  Eigen::MatrixXd dx_, du_, sx_, su_, tx_, tu_;
  Eigen::VectorXd ra_, rb_, phi_;  // running residuals, a flow value
  Eigen::MatrixXd rax_, rau_, rbx_, rbu_;
  Eigen::VectorXd vt_;  // terminal residual values
  Eigen::MatrixXd jt_;  // terminal Jacobian
};

}  // namespace spherecover::mpc::internal

#endif  // SPHERECOVER_SRC_MPC_OCP_INTERNAL_H_
