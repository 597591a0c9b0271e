// Copyright 2026 The spherecover Authors.
#include "spherecover/mpc/simulation.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/controlled_step_result.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mpc/check_internal.h"
#include "mpc/sampling_internal.h"
#include "spherecover/core/error.h"

namespace spherecover::mpc {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

using internal::CheckFiniteNonNegative;
using internal::Fail;

// One random Fourier mode of RandomAdmissiblePerturbation.
struct Mode {
  double weight;
  Eigen::VectorXd direction;  // v_k, unit
  Eigen::VectorXd frequency;  // w_k
  double time_frequency;      // nu_k
  double phase;               // phi_k
};

}  // namespace

Perturbation ZeroPerturbation() {
  Perturbation p;
  p.name = "zero";
  p.bound = 0.0;
  p.lipschitz = 0.0;
  return p;
}

Perturbation PaperPerturbation(const Eigen::VectorXd& x0, double amplitude) {
  if (x0.size() == 0 || !x0.allFinite()) {
    Fail("PaperPerturbation", "x0 is empty or not finite (size " + std::to_string(x0.size()) + ")");
  }
  CheckFiniteNonNegative("PaperPerturbation", "amplitude", amplitude);
  Perturbation p;
  std::ostringstream os;
  os << amplitude << " sin(x0 - x)";
  p.name = os.str();
  p.bound = amplitude;
  p.lipschitz = amplitude;
  const Eigen::VectorXd start = x0;
  p.g = [start, amplitude](double, const Eigen::VectorXd& x, const Eigen::VectorXd&) {
    return Eigen::VectorXd(amplitude * (start - x).array().sin());
  };
  return p;
}

Perturbation RandomAdmissiblePerturbation(int dim, double mu, double lipschitz, std::uint64_t seed,
                                          int modes) {
  const char* kFn = "RandomAdmissiblePerturbation";
  if (dim < 1) Fail(kFn, "dim = " + std::to_string(dim) + " (must be >= 1)");
  CheckFiniteNonNegative(kFn, "mu", mu);
  CheckFiniteNonNegative(kFn, "lipschitz", lipschitz);
  if (modes < 1) Fail(kFn, "modes = " + std::to_string(modes) + " (must be >= 1)");
  std::mt19937_64 rng(seed);
  const double spatial = mu > 0.0 ? lipschitz / mu : 0.0;
  const double nu_max = std::max(1.0, spatial);
  auto table = std::make_shared<std::vector<Mode>>();
  double total = 0.0;
  for (int k = 0; k < modes; ++k) {
    Mode m;
    m.weight = 0.5 + 0.5 * internal::Uniform01(rng);
    m.direction = internal::UniformDirection(dim, rng);
    m.frequency = spatial * internal::UniformDirection(dim, rng);
    m.time_frequency = nu_max * internal::Uniform01(rng);
    m.phase = 2.0 * internal::kPi * internal::Uniform01(rng);
    total += m.weight;
    table->push_back(std::move(m));
  }
  for (Mode& m : *table) m.weight *= mu / total;  // now sum_k a_k = mu
  Perturbation p;
  std::ostringstream os;
  os << "random Fourier field (" << modes << " modes, mu = " << mu << ", L = " << lipschitz
     << ", seed " << seed << ")";
  p.name = os.str();
  p.bound = mu;
  p.lipschitz = lipschitz;
  p.g = [table, dim](double t, const Eigen::VectorXd& x, const Eigen::VectorXd&) {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(dim);
    for (const Mode& m : *table) {
      out +=
          (m.weight * std::cos(m.frequency.dot(x) + m.time_frequency * t + m.phase)) * m.direction;
    }
    return out;
  };
  return p;
}

bool SimulationOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (!std::isfinite(abs_tol) || abs_tol < 0.0) {
    os << "abs_tol = " << abs_tol << " (must be finite and >= 0)";
  } else if (!std::isfinite(rel_tol) || rel_tol < 0.0) {
    os << "rel_tol = " << rel_tol << " (must be finite and >= 0)";
  } else if (abs_tol == 0.0 && rel_tol == 0.0) {
    os << "abs_tol and rel_tol are both 0 (one must be > 0)";
  } else if (!std::isfinite(initial_step) || initial_step <= 0.0) {
    os << "initial_step = " << initial_step << " (must be finite and > 0)";
  } else if (std::isnan(max_step) || max_step <= 0.0) {
    os << "max_step = " << max_step << " (must be > 0 or +inf)";
  } else if (max_steps < 1) {
    os << "max_steps = " << max_steps << " (must be >= 1)";
  } else {
    for (std::size_t j = 0; j < output_times.size(); ++j) {
      if (!std::isfinite(output_times[j])) {
        os << "output_times[" << j << "] = " << output_times[j] << " (must be finite)";
        break;
      }
    }
    if (os.str().empty()) return true;
  }
  if (why != nullptr) *why = os.str();
  return false;
}

const char* ToString(SimulationResult::Termination termination) {
  switch (termination) {
    case SimulationResult::Termination::kCompleted:
      return "completed";
    case SimulationResult::Termination::kStopped:
      return "stopped";
    case SimulationResult::Termination::kNonFinite:
      return "non-finite state";
    case SimulationResult::Termination::kStepSizeUnderflow:
      return "step size underflow";
    case SimulationResult::Termination::kMaxSteps:
      return "max steps";
  }
  return "unknown";
}

std::string SimulationResult::BriefReport() const {
  std::ostringstream os;
  os.precision(6);
  os << "simulate: " << ToString(termination) << " at t = " << (times.empty() ? 0.0 : times.back())
     << ", " << steps << " steps (" << rejected_steps
     << " rejected), max |g| = " << max_perturbation
     << (bound_exceeded ? " EXCEEDS the bound" : " within the bound");
  if (!message.empty()) os << "; " << message;
  return os.str();
}

SimulationResult Simulate(const System& system, const ControlLaw& control,
                          const Perturbation& perturbation, const Eigen::VectorXd& x0, double t0,
                          double t1, const SimulationOptions& options) {
  const char* kFn = "Simulate";
  const auto started = std::chrono::steady_clock::now();
  const int n = system.state_dim();
  const int m = system.input_dim();
  std::ostringstream os;
  os.precision(17);
  if (!system.map().eval) Fail(kFn, "system has no dynamics (default-constructed System)");
  if (x0.size() != n || !x0.allFinite()) {
    os << "x0 has size " << x0.size() << " (expected " << n << ") or is not finite";
    Fail(kFn, os.str());
  }
  if (!std::isfinite(t0) || !std::isfinite(t1) || t1 < t0) {
    os << "t0 = " << t0 << ", t1 = " << t1 << " (must be finite with t1 >= t0)";
    Fail(kFn, os.str());
  }
  // The claimed bound decides bound_exceeded and, in the closed loop, the
  // tube: NaN would compare false everywhere and pass every check.
  if (!std::isfinite(perturbation.bound) || perturbation.bound < 0.0) {
    os << "perturbation '" << perturbation.name << "': bound must be a finite number >= 0, got "
       << perturbation.bound;
    Fail(kFn, os.str());
  }
  if (!std::isnan(perturbation.lipschitz) &&
      !(perturbation.lipschitz >= 0.0 && std::isfinite(perturbation.lipschitz))) {
    os << "perturbation '" << perturbation.name
       << "': lipschitz must be a finite number >= 0 or NaN (not stated), got "
       << perturbation.lipschitz;
    Fail(kFn, os.str());
  }
  std::string why;
  if (!options.IsValid(&why)) Fail(kFn, "options: " + why);
  for (std::size_t j = 0; j < options.output_times.size(); ++j) {
    if (options.output_times[j] < t0 || options.output_times[j] > t1) {
      os << "options.output_times[" << j << "] = " << options.output_times[j]
         << " lies outside [t0, t1] = [" << t0 << ", " << t1 << "]";
      Fail(kFn, os.str());
    }
  }
  if (!control && m > 0) {
    Fail(kFn, "control is empty but the system has " + std::to_string(m) + " inputs");
  }

  // |g|_P = |U g| with the Cholesky factor P = U'U.
  Eigen::MatrixXd metric_U;
  if (options.metric.size() > 0) {
    const Eigen::MatrixXd& P = options.metric;
    if (P.rows() != n || P.cols() != n || !P.allFinite()) {
      os << "options.metric is " << P.rows() << " x " << P.cols() << " (expected " << n << " x "
         << n << ", finite)";
      Fail(kFn, os.str());
    }
    if (!(P - P.transpose()).isZero(1e-12 * std::max(1.0, P.cwiseAbs().maxCoeff()))) {
      Fail(kFn, "options.metric is not symmetric");
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (P + P.transpose()));
    if (llt.info() != Eigen::Success || !(llt.matrixLLT().diagonal().minCoeff() > 0)) {
      Fail(kFn, "options.metric is not positive definite");
    }
    metric_U = llt.matrixU();
  }

  SimulationResult result;
  result.max_perturbation_state = x0;
  result.max_perturbation_time = t0;

  // u(t, x), clamped, with its size checked.
  auto input_at = [&](double t, const Eigen::VectorXd& x) -> Eigen::VectorXd {
    if (!control) return Eigen::VectorXd(0);
    Eigen::VectorXd u = control(t, x);
    if (u.size() != m) {
      std::ostringstream e;
      e << "control returned a vector of size " << u.size() << " at t = " << t << ", expected "
        << m;
      Fail(kFn, e.str());
    }
    return system.ClampInput(u);
  };

  // The right-hand side on the current piece; `piece_end` is the largest
  // time the control and g may see on it (just below the piece's end).
  double piece_end = t1;
  Eigen::VectorXd xu(n + m);
  auto rhs = [&](const State& xs, State& dxdt, double t) {
    const double te = std::min(t, piece_end);
    const Eigen::Map<const Eigen::VectorXd> xm(xs.data(), n);
    const Eigen::VectorXd x = xm;
    const Eigen::VectorXd u = input_at(te, x);
    xu.head(n) = x;
    xu.tail(m) = u;
    Eigen::Map<Eigen::VectorXd> out(dxdt.data(), n);
    system.map().eval(xu.data(), out.data(), nullptr);
    ++result.evaluations;
    if (perturbation.g) {
      const Eigen::VectorXd g = perturbation.g(te, x, u);
      if (g.size() != n) {
        std::ostringstream e;
        e << "perturbation \"" << perturbation.name << "\" returned a vector of size " << g.size()
          << ", expected " << n;
        Fail(kFn, e.str());
      }
      const double norm = g.norm();
      if (metric_U.size() > 0) {
        const double pn = (metric_U * g).norm();
        if (pn > result.max_perturbation_in_metric || std::isnan(pn))
          result.max_perturbation_in_metric =
              std::isnan(pn) ? std::numeric_limits<double>::infinity() : pn;
      }
      if (norm > result.max_perturbation || std::isnan(norm)) {
        result.max_perturbation = std::isnan(norm) ? std::numeric_limits<double>::infinity() : norm;
        result.max_perturbation_time = te;
        result.max_perturbation_state = x;
      }
      out += g;
    }
  };

  auto record = [&](double t, const State& xs) {
    const Eigen::Map<const Eigen::VectorXd> xm(xs.data(), n);
    result.times.push_back(t);
    result.states.emplace_back(xm);
    result.inputs.push_back(
        xm.allFinite() ? input_at(t, result.states.back())
                       : Eigen::VectorXd::Constant(m, std::numeric_limits<double>::quiet_NaN()));
  };

  // Piece ends: the sorted distinct output times after t0, then t1.
  std::vector<double> ends;
  for (double t : options.output_times) {
    if (t > t0) ends.push_back(t);
  }
  ends.push_back(t1);
  std::sort(ends.begin(), ends.end());
  ends.erase(std::unique(ends.begin(), ends.end()), ends.end());

  State x(x0.data(), x0.data() + n);
  double t = t0;
  record(t, x);
  auto stepper = odeint::make_controlled(options.abs_tol, options.rel_tol,
                                         odeint::runge_kutta_dopri5<State>());
  double dt = std::min(options.initial_step, options.max_step);
  bool running = t1 > t0;
  for (std::size_t piece = 0; piece < ends.size() && running; ++piece) {
    const double b = ends[piece];
    if (!(b > t)) continue;
    piece_end = std::nextafter(b, t);
    // A fresh start on every piece: the first-same-as-last derivative of the
    // previous piece was taken at its end, where the control may switch.
    stepper.reset();
    while (t < b) {
      double trial = std::min(dt, options.max_step);
      const bool last = t + trial >= b;
      if (last) trial = b - t;
      const double natural = dt;
      const odeint::controlled_step_result r = stepper.try_step(rhs, x, t, trial);
      if (r == odeint::success) {
        ++result.steps;
        // Keep the stepper's proposal unless this step was cut short to hit b.
        dt = last ? std::max(natural, trial) : trial;
        if (last || b - t <= 1e-14 * std::max(1.0, std::abs(b))) t = b;
        record(t, x);
        const Eigen::Map<const Eigen::VectorXd> xm(x.data(), n);
        if (!xm.allFinite()) {
          result.termination = SimulationResult::Termination::kNonFinite;
          os << "the state is not finite at t = " << t;
          result.message = os.str();
          running = false;
          break;
        }
        if (options.stop && options.stop(t, result.states.back())) {
          result.termination = SimulationResult::Termination::kStopped;
          os << "stop condition met at t = " << t;
          result.message = os.str();
          running = false;
          break;
        }
        if (result.steps >= options.max_steps && t < t1) {
          result.termination = SimulationResult::Termination::kMaxSteps;
          os << "max_steps = " << options.max_steps << " reached at t = " << t;
          result.message = os.str();
          running = false;
          break;
        }
      } else {
        ++result.rejected_steps;
        dt = trial;
        if (!(dt > 1e-14 * std::max(1.0, std::abs(t)))) {
          result.termination = SimulationResult::Termination::kStepSizeUnderflow;
          os << "step size " << dt << " at t = " << t;
          result.message = os.str();
          running = false;
          break;
        }
      }
    }
  }

  result.output_indices.reserve(options.output_times.size());
  for (double want : options.output_times) {
    // The recorded times are increasing and each output time is recorded
    // exactly (it ends a piece), so an exact search suffices.
    const auto it = std::lower_bound(result.times.begin(), result.times.end(), want);
    result.output_indices.push_back(
        it != result.times.end() && *it == want ? static_cast<int>(it - result.times.begin()) : -1);
  }
  result.bound_exceeded = result.max_perturbation > perturbation.bound;
  if (metric_U.size() == 0) result.max_perturbation_in_metric = result.max_perturbation;
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace spherecover::mpc
