"""Python bindings against the C++ results and the physics (run by ctest with Debian's python3)."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.environ["TRACKDYN_PYTHONPATH"])
import numpy as np  # noqa: E402
import trackdyn  # noqa: E402

EXAMPLES = os.environ["TRACKDYN_EXAMPLES_DIR"]


class SteadyTest(unittest.TestCase):
    def test_level_ground_radius_follows_eq22(self):
        n = np.array([1.3, 2.0, 7.5])
        r = trackdyn.steady_sweep(os.path.join(EXAMPLES, "vehicles/cvrt.yaml"), steer_ratios=list(n))
        self.assertEqual(r["status"], ["ok"] * 3)
        expected = (n + 1) / (n - 1) * (0.858 + r["beta_outer"] * 1.31)
        np.testing.assert_allclose(r["radius_m"], expected, rtol=1e-12)
        self.assertAlmostEqual(r["radius_m"][0], 10.28, delta=0.006)

    def test_not_steerable_rows_are_nan_with_status(self):
        r = trackdyn.steady_sweep(os.path.join(EXAMPLES, "vehicles/cvrt.yaml"), steer_ratios=[2.0], gradient_deg=40)
        self.assertEqual(r["status"], ["not_steerable"])
        self.assertTrue(math.isnan(r["radius_m"][0]))

    def test_bad_input_raises_config_error(self):
        with self.assertRaises(trackdyn.ConfigError):
            trackdyn.steady_sweep(os.path.join(EXAMPLES, "vehicles/cvrt.yaml"), steer_ratios=[0.5])
        with self.assertRaises(ValueError):
            trackdyn.load_vehicle(os.path.join(EXAMPLES, "vehicles/cvrt.yaml"), ["track.gauge_m=-1"])

    def test_track_functions_round_trip(self):
        for b in (0.01, 0.3682, 4.0):
            self.assertAlmostEqual(trackdyn.slip_radius(trackdyn.track_force(b)), b, places=12)
        self.assertEqual(trackdyn.slew_moment(0.0), 0.5)

    def test_schema_has_units(self):
        s = trackdyn.schema("vehicle")
        self.assertEqual(s["track.contact_length_m"]["unit"], "m")
        self.assertEqual(trackdyn.load_vehicle(os.path.join(EXAMPLES, "vehicles/cvrt.yaml"))["mass_kg"], 8074)


class TransientTest(unittest.TestCase):
    def test_brake_turn_locks_like_the_cli(self):
        r = trackdyn.run(os.path.join(EXAMPLES, "scenarios/brake_turn_kb1.3.yaml"), output_interval_s=0.1)
        self.assertEqual(r["status"], "completed")
        self.assertEqual(r["events"][0]["what"], "brake locked")
        self.assertAlmostEqual(r["events"][0]["state"]["yaw_rate_radps"] / 0.748, 1.0, delta=0.025)
        t = r["series"]["t_s"]
        self.assertAlmostEqual(t[-1], 10.0)
        self.assertGreater(r["inputs"]["stationary_calibration"]["stationary_brake_torque_Nm"], 0)
        # every declared output column comes back, with its unit; modes as names
        self.assertEqual(r["units"]["side_slip_deg"], "deg")
        self.assertEqual(len(r["series"]["left_wheel6_load_N"]), len(t))
        self.assertIn("brake_locked", r["series"]["drive_mode"])


if __name__ == "__main__":
    unittest.main(verbosity=2)
