# Copyright 2026 The spherecover Authors.
"""Ctrl-C stops a long call that runs in C++ without the GIL (docs/python.md,
"Interrupts").

Each case runs in a child interpreter that starts the call, says so on
stdout, and catches the KeyboardInterrupt; the parent sends SIGINT half a
second later and expects the child to report the interrupt within a couple
of seconds. Without the bindings' check the call below would run for
hours (a million horizons of a C++ system and law).
"""
import os
import signal
import subprocess
import sys
import textwrap
import time
import unittest

CHILD = textwrap.dedent("""
    import sys, time
    import numpy as np
    import spherecover as sc
    case = sys.argv[1]
    x0 = np.array([0.4, 0.6])
    world = sc.SphereWorld.paper_example()
    # The C++ system and law: no Python code runs during the call.
    policy = sc.FeedbackPolicy(sc.single_integrator(2, 0.1),
                               sc.navigation_feedback_law(world, 2.3, 0.01), 0.005)
    eps = sc.tube_radius(0.0, 0.1, 3.0, 0.1)
    mpc = sc.RobustCoverMpc(policy, delta=0.1, eps=eps, lipschitz=3.0, cover="optimized",
                            lattice="A2*", threads=1)
    g = sc.paper_perturbation(x0, 0.1)
    kwargs = dict(horizons=10**6, log_covers=False, monitor=False)
    if case == "with_stop":
        kwargs["stop"] = lambda x: False  # the caller's stop and the interrupt together
    call = lambda: sc.run_closed_loop(mpc, g, x0, **kwargs)
    print("started", flush=True)
    start = time.monotonic()
    try:
        call()
    except KeyboardInterrupt:
        print("KeyboardInterrupt after %.3f s" % (time.monotonic() - start), flush=True)
        sys.exit(0)
    print("finished without an interrupt", flush=True)
    sys.exit(1)
""")


class InterruptTest(unittest.TestCase):
    def interrupt(self, case):
        env = dict(os.environ)
        child = subprocess.Popen([sys.executable, "-c", CHILD, case], stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, text=True, env=env)
        try:
            line = child.stdout.readline()
            self.assertEqual(line.strip(), "started", child.stderr.read() if not line else line)
            time.sleep(0.5)
            self.assertIsNone(child.poll(), "the call ended before the interrupt")
            sent = time.monotonic()
            child.send_signal(signal.SIGINT)
            out, err = child.communicate(timeout=3.0)
            waited = time.monotonic() - sent
        finally:
            if child.poll() is None:
                child.kill()
                child.communicate()
        self.assertEqual(child.returncode, 0, out + err)
        self.assertIn("KeyboardInterrupt", out)
        self.assertLess(waited, 2.0, out)

    def test_run_closed_loop(self):
        self.interrupt("run_closed_loop")

    def test_run_closed_loop_with_a_stop_callback(self):
        self.interrupt("with_stop")


if __name__ == "__main__":
    unittest.main()
