"""mpcue.Chain: the cueing chain tick by tick gives the offline run's trajectory for the same
samples, and stays inside the platform's limits for any input."""

import math

import numpy as np
import pytest

from binding_support import require_extension

require_extension()
import mpcue  # noqa: E402


@pytest.mark.parametrize("algorithm, platform", [("washout", "generic-mid"), ("mpc", "generic-mid"),
                                                 ("washout", "generic-hexapod")])
def test_tick_by_tick_equals_the_offline_run(algorithm, platform):
    scenario = "lane-change"
    offline = mpcue.run(scenario=scenario, algorithm=algorithm, platform=platform)
    name, samples = mpcue.drive_samples(scenario)
    assert name == scenario and len(samples) == len(offline)
    chain = mpcue.Chain(algorithm=algorithm, platform=platform)
    assert chain.algorithm == algorithm and chain.preprocess == offline.preprocess
    assert chain.has_hexapod == (platform == "generic-hexapod")
    pose = np.empty((len(samples), 6))
    desired = np.empty((len(samples), 6))
    velocity = np.empty((len(samples), 6))
    limited = np.empty(len(samples))
    legs = np.empty((len(samples), 6))
    for k, s in enumerate(samples):
        tick = chain.tick(s)
        desired[k] = tick.desired.position
        limited[k] = tick.limited
        out = chain.output
        pose[k] = out.pose.position
        velocity[k] = out.pose.velocity
        legs[k] = out.leg_lengths
    for j, axis in enumerate(mpcue.AXES):
        # Bit for bit in the chain; to trajectory.csv's 9 digits is not needed here.
        np.testing.assert_array_equal(pose[:, j], offline[f"platform_{axis}"], err_msg=axis)
        np.testing.assert_array_equal(velocity[:, j], offline[f"platform_{axis}_velocity"])
        np.testing.assert_array_equal(desired[:, j], offline[f"desired_{axis}"])
    np.testing.assert_array_equal(limited, offline["limited"])
    if chain.has_hexapod:
        for i in range(6):
            np.testing.assert_array_equal(legs[:, i], offline[f"leg_{i + 1}"])
    # reset(): the same drive again gives the same commands.
    chain.reset()
    again = np.array([chain.tick(s).desired.position for s in samples[:200]])
    np.testing.assert_array_equal(again, desired[:200])


def test_a_sample_by_keywords_and_its_signs():
    chain = mpcue.Chain(algorithm="washout", preprocess="baseline")
    for k in range(300):
        # A steady left turn: lateral specific force +4 m/s^2 (y left), yaw rate > 0.
        tick = chain.tick(t=k * chain.sample_time, specific_force=[0.0, 4.0, 9.81],
                          angular_velocity=[0.0, 0.0, 0.2], velocity=[20.0, 0.0, 0.0])
    assert chain.sample_time == 0.01
    assert tick.vehicle.specific_force[1] == pytest.approx(4.0)
    # Sustained lateral force is cued by tilt: rolled by phi, gravity gives the driver
    # f_y = g sin(phi) in body axes (R = Rx(phi): f = R^T (0, 0, g)), so f_y > 0 needs phi > 0.
    assert tick.command.position[3] > 0.0


def test_commands_stay_inside_the_limits_for_any_input():
    rng = np.random.default_rng(15)
    limits = mpcue.platform("generic-mid").limits
    for algorithm in ("washout", "mpc"):
        chain = mpcue.Chain(algorithm=algorithm, platform="generic-mid")
        for k in range(400):
            s = mpcue.VehicleSample()
            s.t = k * 0.01
            values = rng.normal(0.0, 50.0, size=9)
            values[rng.random(9) < 0.05] = math.nan
            values[rng.random(9) < 0.02] = math.inf
            s.specific_force = values[:3]
            s.angular_velocity = values[3:6]
            s.velocity = values[6:]
            c = chain.tick(s).command
            for j, axis in enumerate(mpcue.AXES):
                lim = limits[axis]
                assert math.isfinite(c.position[j]) and math.isfinite(c.velocity[j])
                assert lim["min_position"] - 1e-9 <= c.position[j] <= lim["max_position"] + 1e-9
                assert abs(c.velocity[j]) <= lim["max_velocity"] + 1e-9
