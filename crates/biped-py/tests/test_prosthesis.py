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
        (biped.Prosthesis(lambda obs: (0.0, 0.0)), "Python"),  # type: ignore[arg-type]
    ],
)
def test_bad_devices_are_refused_naming_the_field(device, needle):
    with pytest.raises(ValueError, match=needle):
        biped.walk("average", steps=2, prosthesis=device)
