"""A device controller written in Python, screened against the intact walker (docs/python.md,
"A controller in Python"): ``python crates/biped-py/examples/my_controller.py [SIMS]``.

The controller is a spring-damper at each joint whose knee equilibrium follows the leg's role
(flexed in swing, nearly straight in stance), the kind of sketch one writes before a state
machine. It walks version 3 of the average subject on SIMS of the study's streams, each once
intact and once with the device sampled at 200 Hz, and prints the paired completions.
"""

from __future__ import annotations

import math
import sys

import biped


class RoleImpedance:
    name = "role-impedance"

    def __init__(self, stance_knee_deg: float = 15.0, swing_knee_deg: float = 45.0) -> None:
        self.eq = {"stance": math.radians(stance_knee_deg), "swing": math.radians(swing_knee_deg)}

    def reset(self, obs) -> None:  # no state to reset
        pass

    def __call__(self, obs):
        knee = -120.0 * (obs.knee.angle - self.eq[obs.role]) - 3.0 * obs.knee.velocity
        ankle = -60.0 * obs.ankle.angle - 0.5 * obs.ankle.velocity
        return knee, ankle


def main() -> None:
    sims = int(sys.argv[1]) if len(sys.argv) > 1 else 10
    both = only_intact = only_device = neither = 0
    steps_with = []
    for sim in range(sims):
        intact = biped.walk("average", version=3, seed=1, walk=sim, steps=100)
        device = biped.walk(
            "average",
            version=3,
            seed=1,
            walk=sim,
            steps=100,
            prosthesis=biped.Prosthesis(RoleImpedance()),
        )
        steps_with.append(device["steps_completed"])
        a, b = intact["completed"], device["completed"]
        both += a and b
        only_intact += a and not b
        only_device += b and not a
        neither += not a and not b
    print(
        f"{sims} walks: both {both}, only intact {only_intact}, only with the device {only_device}, "
        f"neither {neither}; steps walked with the device: {steps_with}"
    )


if __name__ == "__main__":
    main()
