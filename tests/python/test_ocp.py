# Copyright 2026 The spherecover Authors.
"""The OCP policy (3) and NominalPolicy subclasses from Python.

Oracles:
- the scalar integrator x' = u with J = int_0^T (q x^2 + r u^2) dt + s x(T)^2:
  the Riccati equation -P' = q - P^2 / r, P(T) = s, solved in closed form,
  P(t) = sqrt(q r) tanh(sqrt(q / r) (T - t) + atanh(s / sqrt(q r))) for
  s < sqrt(q r) (Anderson & Moore, Optimal Control: Linear Quadratic
  Methods, 1990, sec. 2.3; the tanh form is checked by substitution in the
  comment of riccati_p0), gives the optimal cost P(0) x0^2 and first input
  -P(0) x0 / r;
- the double integrator from (1, 0): the optimal first input pushes the
  position towards 0, so it is negative (the costate sign), and the bounds
  |u| <= 1 hold at every knot;
- the closed loops: Theorem 1 of the paper, checked by the controller's own
  boundary test against the true plant (0 violations) with a perturbation
  whose bound holds everywhere (random_admissible_perturbation);
- the hand-written policy's plan is the exact solution x0 e^{-k t} of
  x' = -k x.
"""
import math
import unittest

import numpy as np

import spherecover as sc

MU = 0.05


def double_integrator():
    a = np.array([[0.0, 1.0], [0.0, 0.0]])
    b = np.array([[0.0], [1.0]])
    return sc.System("double integrator (Python)", 2, 1, lambda x, u: a @ x + b @ u, mu=0.0,
                     jacobian=lambda x, u: (a, b), lower=[-1.0], upper=[1.0])


def scalar_integrator():
    return sc.System("scalar integrator (Python)", 1, 1, lambda x, u: u, mu=0.0,
                     jacobian=lambda x, u: (np.zeros((1, 1)), np.eye(1)))


def riccati_p0(q, r, s, T):
    # P(tau) = k tanh(a tau + c), tau = T - t, k = sqrt(q r), a = sqrt(q / r):
    # dP/dtau = k a (1 - tanh^2) = q - P^2 / r, and P(0) = k tanh(c) = s.
    k, a = math.sqrt(q * r), math.sqrt(q / r)
    assert s < k
    return k * math.tanh(a * T + math.atanh(s / k))


def run_loop(policy, lipschitz, horizons, x0, delta=0.1, threads=2):
    eps = sc.tube_radius(0.0, MU, lipschitz, delta)
    mpc = sc.RobustCoverMpc(policy, delta=delta, eps=eps, lipschitz=lipschitz, horizon=4 * delta,
                            cover="centered", lattice="A2*", threads=threads)
    g = sc.random_admissible_perturbation(2, MU, 1.0, seed=7)
    return mpc, sc.run_closed_loop(mpc, g, x0, horizons=horizons, log_covers=False)


class OcpPolicyTest(unittest.TestCase):
    def test_double_integrator(self):
        o = sc.OcpOptions()
        o.horizon, o.intervals = 3.0, 30
        o.state_weight = [1.0, 1.0]
        o.input_weight = [0.1]
        policy = sc.OcpPolicy(double_integrator(), o, name="di")
        self.assertEqual(policy.name, "di")
        self.assertEqual(policy.system.state_dim, 2)
        self.assertFalse(policy.is_feedback())
        np.testing.assert_array_equal(policy.options.state_weight, [1.0, 1.0])
        x0 = np.array([1.0, 0.0])
        plan, summary = policy.solve(x0, 3.0)
        self.assertEqual(summary.termination, "converged", summary.brief_report())
        self.assertTrue(summary.converged)
        self.assertLessEqual(summary.max_defect, o.defect_tolerance)
        self.assertEqual(summary.intervals, 30)
        self.assertEqual(summary.variables, 30 * 3)
        self.assertGreaterEqual(summary.outer_iterations, 1)
        self.assertLess(summary.cost, summary.initial_cost)
        self.assertIn("OcpSummary", repr(summary))
        self.assertLess(plan.inputs[0, 0], 0.0)
        self.assertTrue(np.all(np.abs(plan.inputs) <= 1.0))
        self.assertLess(np.linalg.norm(plan.states[-1]), np.linalg.norm(x0))
        np.testing.assert_array_equal(policy.control(plan, 0.0, [5.0, 5.0]), plan.inputs[0])
        # plan() is the same solve; a warm start from the previous plan
        # shifted by one interval converges too.
        self.assertAlmostEqual(policy.plan(x0, 3.0).cost, summary.cost, delta=1e-9)
        warm_plan, warm = policy.solve(plan.state_at(0.1), 3.0, warm=plan)
        self.assertTrue(warm.warm_started)
        self.assertTrue(warm.converged, warm.brief_report())

    def test_solve_many_predicts_the_full_solves(self):
        # Linear dynamics, quadratic cost, bounds inactive near the hub: the
        # tangential predictor is the solution, so its plans equal the full
        # solves' (the oracle: one Ceres solve per start).
        o = sc.OcpOptions()
        o.horizon, o.intervals = 1.0, 10
        o.state_weight = [1.0, 1.0]
        o.input_weight = [0.5]
        o.defect_tolerance = 1e-10
        o.mouth_plans = sc.OcpMouthPlans.sensitivity
        policy = sc.OcpPolicy(double_integrator(), o)
        hub = np.array([0.3, -0.2])
        starts = hub + 0.02 * np.array([[1.0, 0.0], [0.0, 1.0], [-0.6, 0.8]])
        plans, summary = policy.solve_many(hub, starts, 1.0, threads=2)
        full, full_summary = policy.solve_many(hub, starts, 1.0,
                                               how=sc.OcpMouthPlans.full_solves, threads=1)
        self.assertEqual((summary.predicted, summary.full_solves), (3, 0), repr(summary))
        self.assertEqual(full_summary.full_solves, 3)
        self.assertEqual(summary.predictor_unavailable, "")
        self.assertTrue(summary.hub.converged)
        self.assertIn("3 predicted", repr(summary))
        for start, p, f in zip(starts, plans, full):
            np.testing.assert_array_equal(p.start, start)
            self.assertIn("tangential predictor", p.termination)
            np.testing.assert_allclose(p.inputs, f.inputs, atol=1e-6)
        with self.assertRaisesRegex(ValueError, "starts"):
            policy.solve_many(hub, np.zeros((2, 3)), 1.0)
        o.predictor_tolerance = 0.0
        self.assertIn("predictor_tolerance", o.is_valid(double_integrator())[1])

    def test_scalar_lq_matches_riccati(self):
        q, r, s, T, x0 = 1.0, 1.0, 0.5, 1.0, 1.0
        p0 = riccati_p0(q, r, s, T)
        o = sc.OcpOptions()
        o.horizon, o.intervals = T, 100
        o.state_weight, o.input_weight = [q], [r]
        # V = s x^2 as a residual callable r_V(x) = sqrt(s) x (finite
        # differences for its Jacobian), and as a scalar callable V(x).
        o.terminal_residual = lambda x: math.sqrt(s) * x
        self.assertTrue(o.is_valid(scalar_integrator())[0])
        plan, summary = sc.OcpPolicy(scalar_integrator(), o).solve([x0], T)
        self.assertTrue(summary.converged, summary.brief_report())
        # Piecewise-constant inputs on h = 0.01: the cost is O(h^2) from the
        # optimum, the first input (the mean over [0, h]) O(h).
        self.assertAlmostEqual(summary.cost, p0 * x0 * x0, delta=1e-3 * p0)
        self.assertAlmostEqual(plan.inputs[0, 0], -p0 * x0 / r, delta=0.02 * p0)
        o.terminal_residual = None
        o.terminal_cost = lambda x: s * x[0] ** 2
        plan2, summary2 = sc.OcpPolicy(scalar_integrator(), o).solve([x0], T)
        self.assertTrue(summary2.converged, summary2.brief_report())
        self.assertAlmostEqual(plan2.inputs[0, 0], -p0 * x0 / r, delta=0.02 * p0)
        # Without the terminal cost the first input is smaller (P(0) with
        # s = 0 is tanh(1) < tanh(1 + atanh(0.5))).
        o.terminal_cost = None
        plan3, _ = sc.OcpPolicy(scalar_integrator(), o).solve([x0], T)
        self.assertAlmostEqual(plan3.inputs[0, 0], -riccati_p0(q, r, 0.0, T) * x0 / r,
                               delta=0.02 * p0)

    def test_closed_loop_without_violations(self):
        o = sc.OcpOptions()
        o.horizon, o.intervals = 0.4, 4
        o.state_weight, o.input_weight = [1.0, 1.0], [0.5, 0.5]
        policy = sc.OcpPolicy(sc.single_integrator(2, MU), o)
        # f = u: the Lipschitz constant in x, uniformly in u, is 0.
        mpc, res = run_loop(policy, 0.0, horizons=4, x0=[0.6, -0.3])
        self.assertEqual(len(res.boundaries), 4)
        self.assertEqual(res.violations, 0)
        self.assertEqual(sum(b.plans_not_converged for b in res.boundaries), 0)
        self.assertLessEqual(res.max_boundary_deviation, res.steady_bound)
        self.assertLess(np.linalg.norm(res.final_state), np.linalg.norm([0.6, -0.3]))

    def test_closed_loop_with_a_python_system(self):
        # xdot = A x + u with A a rotation generator: |A| = 1 is the
        # Lipschitz constant in x for every u. The solves run on the
        # controller's two workers, each Python call of f under the GIL.
        a = np.array([[0.0, 1.0], [-1.0, 0.0]])
        system = sc.System("rotation (Python)", 2, 2, lambda x, u: a @ x + u, mu=MU,
                           jacobian=lambda x, u: (a, np.eye(2)))
        o = sc.OcpOptions()
        o.horizon, o.intervals = 0.2, 2
        o.state_weight, o.input_weight = [1.0, 1.0], [1.0, 1.0]
        mpc, res = run_loop(sc.OcpPolicy(system, o), 1.0, horizons=2, x0=[0.6, -0.3], delta=0.05)
        self.assertEqual(len(res.boundaries), 2)
        self.assertEqual(res.violations, 0)
        self.assertEqual(sum(b.plans_not_converged for b in res.boundaries), 0)


class Decay(sc.NominalPolicy):
    """u = -k x, planned exactly: x(t) = x0 e^{-k t}."""

    def __init__(self, system, k, knots=8):
        super().__init__(system, name="decay")
        self.k, self.knots = k, knots

    def plan(self, x0, horizon, warm):
        t = np.linspace(0.0, horizon, self.knots + 1)
        x = np.outer(np.exp(-self.k * t), x0)
        return sc.NominalPlan(x0, horizon, t, x, -self.k * x, termination="exact decay")

    def control(self, plan, t, x):
        return -self.k * np.asarray(x)

    def is_feedback(self):
        return True


class SubclassTest(unittest.TestCase):
    def test_python_policy_drives_the_controller(self):
        policy = Decay(sc.single_integrator(2, MU), k=2.0)
        self.assertEqual(policy.name, "decay")
        self.assertTrue(policy.is_feedback())
        plan = policy.plan([1.0, 0.5], 0.4, None)
        np.testing.assert_allclose(plan.states[-1], np.exp(-0.8) * np.array([1.0, 0.5]), rtol=1e-12)
        # The closed loop f(x, -k x) = -k x has Lipschitz constant k.
        mpc, res = run_loop(policy, 2.0, horizons=4, x0=[0.6, -0.3])
        self.assertEqual(len(res.boundaries), 4)
        self.assertEqual(res.violations, 0)
        self.assertLessEqual(res.max_boundary_deviation, res.steady_bound)
        self.assertEqual(mpc.current_plan.termination, "exact decay")

    def test_exception_in_plan_reaches_python(self):
        class Boom(Decay):
            calls = 0

            def plan(self, x0, horizon, warm):
                # The first plan (reset, calling thread) succeeds; the
                # next ones run on the controller's workers.
                Boom.calls += 1
                if Boom.calls > 1:
                    raise RuntimeError("boom from a worker's plan")
                return super().plan(x0, horizon, warm)

        with self.assertRaisesRegex(RuntimeError, "boom from a worker's plan"):
            run_loop(Boom(sc.single_integrator(2, MU), k=2.0), 2.0, horizons=3, x0=[0.6, -0.3])
        self.assertGreater(Boom.calls, 1)

    def test_malformed_plans_are_named(self):
        system = sc.single_integrator(2, MU)

        class WrongWidth(Decay):
            def plan(self, x0, horizon, warm):
                t = np.array([0.0, horizon])
                return sc.NominalPlan(x0, horizon, t, np.zeros((2, 2)), np.zeros((2, 3)))

        # These two go wrong only with a warm plan: on the controller's
        # workers, after reset's cold plan on the calling thread.
        class NotAPlan(Decay):
            def plan(self, x0, horizon, warm):
                return super().plan(x0, horizon, warm) if warm is None else {"states": x0}

        class ShortHorizon(Decay):
            def plan(self, x0, horizon, warm):
                return super().plan(x0, horizon if warm is None else horizon / 2, warm)

        class NoPlan(sc.NominalPolicy):
            pass

        cases = [(WrongWidth(system, 1.0), "inputs has 3 columns, expected input_dim = 2"),
                 (NotAPlan(system, 1.0), "returned dict, expected a NominalPlan"),
                 (ShortHorizon(system, 1.0), "horizon = 0.2, expected the requested horizon 0.4"),
                 (NoPlan(system, "none"), "must override plan")]
        for policy, message in cases:
            with self.subTest(message=message):
                with self.assertRaisesRegex(sc.InvalidArgumentError, message):
                    run_loop(policy, 1.0, horizons=2, x0=[0.6, -0.3])
        t = np.array([0.0, 0.5, 1.0])
        with self.assertRaisesRegex(ValueError, "states has 2 rows and inputs 3, expected one per knot"):
            sc.NominalPlan([0.0], 1.0, t, np.zeros((2, 1)), np.zeros((3, 1)))
        with self.assertRaisesRegex(ValueError, r"times\[2\] = 0.5 \(must be > times\[1\]"):
            sc.NominalPlan([0.0], 1.0, [0.0, 0.5, 0.5], np.zeros((3, 1)), np.zeros((3, 1)))


class BadOptionsTest(unittest.TestCase):
    def check(self, field, value, message):
        o = sc.OcpOptions()
        setattr(o, field, value)
        system = sc.single_integrator(2, MU)
        ok, why = o.is_valid(system)
        self.assertFalse(ok)
        self.assertRegex(why, message)
        with self.assertRaisesRegex(ValueError, message):
            sc.OcpPolicy(system, o)

    def test_fields_and_values_are_named(self):
        self.check("horizon", -1.0, r"horizon = -1 \(must be finite and > 0\)")
        self.check("intervals", 0, r"intervals = 0 \(must be >= 1\)")
        self.check("state_weight", [1.0, 1.0, 1.0], r"state_weight has size 3 \(must be empty or 2\)")
        self.check("input_weight", [1.0, float("nan")], r"input_weight\[1\] = nan")
        self.check("defect_tolerance", float("nan"), "defect_tolerance = nan")
        self.check("terminal_cost", sc.DifferentiableMap(3, 1, lambda z: z[:1]), "terminal_cost maps R\\^3")
        with self.assertRaisesRegex(ValueError, "terminal_residual: expected a DifferentiableMap"):
            sc.OcpOptions().terminal_residual = 3.0
        o = sc.OcpOptions()
        self.assertEqual(o.is_valid(sc.single_integrator(2, MU)), (True, ""))
        o.bound_handling = sc.OcpBoundHandling.ceres_parameter_bounds
        o.linear_solver = sc.OcpLinearSolver.sparse
        self.assertIn("linear_solver='sparse'", repr(o))
        self.assertEqual(o.linear_solver, sc.OcpLinearSolver.sparse)


if __name__ == "__main__":
    unittest.main()
