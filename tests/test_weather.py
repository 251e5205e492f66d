"""Waves and wind in the Simulator: ``Simulator(sea=..., wind=...)``.

The dicts are the task file's ``[sea]`` and ``[wind]`` sections, read by the core. Checked here:
each craft draws its own sea and wind from its own stream (the sea state's H_s band of WMO-No. 306
code table 3700, the W₂₀ range), the weather changes the motion, trajectories are bit-identical
across thread counts and through a pickle, and bad sections raise ``InvalidArgumentError`` naming
the field.
"""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import wise_gym

ROUGH_SEA = {"sea_state": [1, 3], "components": 32}
WINDY = {"w20_ms": [0.0, 15.4], "gust": {"w_ms": 1.5, "length_m": 30.0, "start_s": 2.0}}
#: WMO-No. 306 code table 3700: significant wave height bands, m, of sea states 1-3.
WMO_BANDS = {1: (0.0, 0.1), 2: (0.1, 0.5), 3: (0.5, 1.25)}


def _controls(n: int, k: int) -> np.ndarray:
    i = np.arange(n)
    return np.stack([np.ones(n), 0.1 * (((i * 7 + k * 3) % 11) / 10.0 - 0.5)], axis=1)


def _run(sim: wise_gym.Simulator, steps: int, k0: int = 0) -> np.ndarray:
    for k in range(k0, k0 + steps):
        sim.step(_controls(sim.num_craft, k))
    return sim.state.copy()


def test_each_craft_draws_its_own_sea_and_wind():
    sim = wise_gym.Simulator(num_craft=96, seed=3, sea=ROUGH_SEA, wind=WINDY)
    sim.reset()
    w = sim.weather()
    assert set(w) == {
        "time_s",
        "elevation_m",
        "elevation_under_wing_m",
        "hs_m",
        "w20_ms",
        "gust_u_ms",
        "gust_w_ms",
    }
    assert all(v.shape == (96,) for v in w.values())
    # Each realisation's H_s = 4 sqrt(m0) sits in (just under the middle of) a WMO band.
    mids = {code: 0.5 * (lo + hi) for code, (lo, hi) in WMO_BANDS.items()}
    for hs in w["hs_m"]:
        assert any(abs(hs - m) < 0.01 * m for m in mids.values()), hs
    assert len({round(float(h), 3) for h in w["hs_m"]}) == 3, "all three sea states drawn"
    assert np.all((w["w20_ms"] >= 0.0) & (w["w20_ms"] <= 15.4)) and np.ptp(w["w20_ms"]) > 5.0
    assert np.all(w["time_s"] == 0.0)
    defaults = {"spectrum": {"kind": "jonswap", "gamma": 3.3}, "hs_m": None, "tp_s": None, "heading": "head"}
    assert sim.sea == {**defaults, **ROUGH_SEA}
    _run(sim, 60)
    w = sim.weather()
    np.testing.assert_allclose(w["time_s"], 60 * sim.control_dt)
    assert np.ptp(w["elevation_m"]) > 0.1
    assert np.all(w["gust_w_ms"] != 0.0), "turbulence on by default"


def test_weather_changes_the_motion_and_is_deterministic():
    calm = wise_gym.Simulator(num_craft=80, seed=5)
    one = wise_gym.Simulator(num_craft=80, seed=5, num_threads=1, sea=ROUGH_SEA, wind=WINDY)
    two = wise_gym.Simulator(num_craft=80, seed=5, num_threads=2, sea=ROUGH_SEA, wind=WINDY)
    for s in (calm, one, two):
        s.reset()
    a, b, c = _run(calm, 200), _run(one, 200), _run(two, 200)
    np.testing.assert_array_equal(b, c)
    assert not np.array_equal(a, b)
    assert not one.faulted.any()


def test_a_pickled_simulator_keeps_its_weather_and_continues_bit_for_bit():
    sim = wise_gym.Simulator(num_craft=4, seed=9, hydro="strip", sea={"sea_state": 2}, wind=WINDY)
    sim.reset()
    _run(sim, 20)
    clone = pickle.loads(pickle.dumps(sim))
    assert clone.sea == sim.sea and clone.wind == sim.wind and clone.hydro == "strip"
    np.testing.assert_array_equal(_run(sim, 30, 20), _run(clone, 30, 20))
    for key, value in sim.weather().items():
        np.testing.assert_array_equal(value, clone.weather()[key], err_msg=key)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"sea": "rough"}, "sea"),
        ({"sea": {"sea_state": 9}}, "sea_state"),
        ({"sea": {"sea_state": 2, "swell": 1}}, "sea"),
        ({"sea": {"hs_m": 1.0}}, "sea"),
        ({"sea": {"hs_m": -1.0, "tp_s": 5.0}}, "hs_m"),
        ({"sea": {"sea_state": 2, "components": 0}}, "components"),
        ({"sea": {"sea_state": 2, "spectrum": {"kind": "jonswap", "gamma": 12.0}}}, "gamma"),
        ({"wind": {"w20_ms": -1.0}}, "w20_ms"),
        ({"wind": {"w20_ms": 5.0, "z0_m": 0.0}}, "z0"),
        ({"wind": {"w20_ms": 5.0, "gust": {"w_ms": 1.0, "length_m": -3.0, "start_s": 0.0}}}, "gust.length_m"),
        ({"wind": {"w20_ms": float("nan")}}, "wind"),
    ],
)
def test_bad_weather_is_named(kwargs, name):
    with pytest.raises(wise_gym.InvalidArgumentError, match=name):
        wise_gym.Simulator(**kwargs)
