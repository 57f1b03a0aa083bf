"""Time `Model.dynamics` from Python: one state per call, and 10,000 states in one call.

The figures of docs/benchmarks.md ("Python package"); compare with the Rust per-state time of
`cargo bench -p biped-model --bench dynamics` run just before on the same machine. Not a test:
timings depend on the machine and its load.

    python crates/biped-py/examples/bench_dynamics.py
"""

from __future__ import annotations

import timeit

import numpy as np

import biped

MODELS = {"human6": 6, "compass": 2, "roundfoot": 2, "threelink": 3}


def best(stmt, number: int, repeat: int = 7) -> float:
    """The fastest of `repeat` runs of `number` calls, per call [s]."""
    return min(timeit.repeat(stmt, number=number, repeat=repeat)) / number


def main() -> None:
    rng = np.random.default_rng(2016)
    print(f"{'model':<10} {'call':<18} {'one state':>10} {'10,000 states':>14} {'per state':>10}")
    for name, n in MODELS.items():
        m = biped.Model(name)
        q, dq = rng.uniform(-0.5, 0.5, n), rng.uniform(-1.0, 1.0, n)
        qs, dqs = rng.uniform(-0.5, 0.5, (10_000, n)), rng.uniform(-1.0, 1.0, (10_000, n))
        for call in ["dynamics", "forward_dynamics", "energy"]:
            f = getattr(m, call)
            one = best(lambda: f(q, dq), number=20_000)
            many = best(lambda: f(qs, dqs), number=20)
            print(
                f"{name:<10} {call:<18} {one * 1e6:>8.2f} µs {many * 1e3:>11.2f} ms "
                f"{many / 1e4 * 1e9:>7.0f} ns"
            )


if __name__ == "__main__":
    main()
