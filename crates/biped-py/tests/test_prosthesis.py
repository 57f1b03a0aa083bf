"""A device on one leg from Python (docs/prosthesis.md): `biped.walk(prosthesis=...)` is
`biped walk --prosthesis --json`, the continuous oracle is the intact walk, `biped.table1`
pairs every walk, and bad devices are refused naming the field."""

from __future__ import annotations

import numpy as np
import pytest

import biped


def test_the_continuous_oracle_walks_the_intact_walk():
    intact = biped.walk("fast", version=3, steps=20)
    oracle = biped.walk(
        "fast",
        version=3,
        steps=20,
        prosthesis=biped.Prosthesis("oracle", rate_hz=None, limits="none"),
    )
    assert oracle["steps_completed"] == 20 and oracle["completed"]
    np.testing.assert_allclose(oracle["duration"], intact["duration"], rtol=0, atol=1e-9)
    assert oracle["prosthesis_role"][:3] == ["stance", "swing", "stance"]
    assert oracle["controller"] == "oracle"


def test_a_sampled_device_reports_per_step_and_a_name_is_a_device():
    w = biped.walk("average", steps=4, prosthesis="oracle")
    assert w["steps_completed"] == 4
    step = w["steps"][0]
    for field in ("device_peak_torque_nm", "device_net_work_j", "samples", "stance_grf_first_peak_bw"):
        assert field in step, field
    assert w["grf_first_peak_bw"]["intact"] > 1.0


def test_table1_pairs_every_walk_with_the_device():
    t = biped.table1(sims=2, steps=10, seed=3, versions=[3], subjects=["average"], prosthesis="zero")
    assert t.prosthesis is not None
    (cell,) = t.prosthesis["cells"]
    assert cell["sims"] == 2 and cell["device_completed"] == 0
    assert cell["intact_completed"] == t[0]["completed"]
    assert all("device" in w for w in t.walks)
    assert biped.table1(sims=1, steps=5, versions=[3], subjects=["average"]).prosthesis is None


@pytest.mark.parametrize(
    "device,needle",
    [
        (biped.Prosthesis("nope"), "nope"),
        (biped.Prosthesis("oracle", rate_hz=0.5), "1 to 100000"),
        (biped.Prosthesis("osl-fsm", rate_hz=None), "sampled only"),
        (biped.Prosthesis("oracle", leg="left"), "stance"),
        (biped.Prosthesis("oracle", mass="osl"), "intact"),
        (biped.Prosthesis(lambda obs: (0.0, 0.0)), "reset"),  # type: ignore[arg-type]
    ],
)
def test_bad_devices_are_refused_naming_the_field(device, needle):
    with pytest.raises(ValueError, match=needle):
        biped.walk("average", steps=2, prosthesis=device)


class Passive:
    """The bundled `passive` controller written in Python: a spring-damper at each joint,
    computed as the Rust one computes it (the same operations in the same order)."""

    name = "passive-in-python"

    def __init__(self) -> None:
        import math

        self.knee = (99.372, 3.180, math.radians(5.0))
        self.ankle = (19.874, 0.0, math.radians(-2.0))
        self.calls = 0

    def reset(self, obs) -> None:
        self.calls = 0

    def __call__(self, obs):
        self.calls += 1
        k, b, eq = self.knee
        knee = -k * (obs.knee.angle - eq) - b * obs.knee.velocity
        k, b, eq = self.ankle
        ankle = -k * (obs.ankle.angle - eq) - b * obs.ankle.velocity
        return knee, ankle


def test_a_controller_in_python_walks_as_the_same_controller_in_rust_bit_for_bit():
    rust = biped.walk("average", steps=3, prosthesis="passive")
    c = Passive()
    python = biped.walk("average", steps=3, prosthesis=biped.Prosthesis(c))
    assert python["controller"] == "passive-in-python"
    assert python["controller_error"] is None
    assert python["outcome"] == rust["outcome"]
    np.testing.assert_array_equal(python["duration"], rust["duration"])
    assert [s["device_peak_torque_nm"] for s in python["steps"]] == [
        s["device_peak_torque_nm"] for s in rust["steps"]
    ]
    assert c.calls > 0


class Observer:
    """Records what it sees; applies nothing."""

    def __init__(self) -> None:
        self.seen = []

    def reset(self, obs) -> None:
        self.seen.append(("reset", obs.role))

    def __call__(self, obs):
        self.seen.append((obs.role, obs.knee.angle, obs.load, obs.cop, obs.body_mass))
        return 0.0, 0.0


def test_a_python_controller_sees_named_fields():
    o = Observer()
    biped.walk("average", steps=1, prosthesis=biped.Prosthesis(o))
    assert o.seen[0] == ("reset", "stance")
    role, knee, load, cop, mass = o.seen[1]
    assert role == "stance" and isinstance(knee, float) and load > 0 and cop is not None
    assert mass > 50


class Raises:
    def reset(self, obs) -> None:
        pass

    def __call__(self, obs):
        if obs.t > 0.02:
            raise RuntimeError("the knee motor overheated")
        return 0.0, 0.0


class BadReturn:
    def reset(self, obs) -> None:
        pass

    def __call__(self, obs):
        return (float("nan"), 0.0)


def test_a_failing_python_controller_ends_its_walk_with_the_exception_recorded():
    w = biped.walk("average", steps=5, prosthesis=biped.Prosthesis(Raises()))
    assert not w["completed"]
    e = w["controller_error"]
    assert e["kind"] == "RuntimeError" and "overheated" in e["message"]
    assert "__call__" in e["traceback"] and e["t"] > 0.02
    w = biped.walk("average", steps=5, prosthesis=biped.Prosthesis(BadReturn()))
    assert not w["completed"]
    assert "not two finite numbers" in w["controller_error"]["message"]
    with pytest.raises(ValueError, match="sampled only"):
        biped.walk("average", steps=2, prosthesis=biped.Prosthesis(Raises(), rate_hz=None))
    with pytest.raises(ValueError, match="biped.walk"):
        biped.table1(sims=1, steps=2, versions=[3], subjects=["average"], prosthesis=biped.Prosthesis(Raises()))
