"""A small fall-risk study from Python, without a notebook (docs/python.md).

Runs Table I on a reduced scale (versions 1-3, three subjects, a few walks of 50 steps), prints
it, and walks one version-3 subject to look at its step durations. With matplotlib installed it
plots the completion rates and the step durations into fall_risk.png (or the file given).

    python crates/biped-py/examples/fall_risk.py [--sims 5] [--steps 50] [--out fall_risk.png]
"""

from __future__ import annotations

import argparse

import numpy as np

import biped


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sims", type=int, default=5, help="walks per version and subject")
    p.add_argument("--steps", type=int, default=50, help="steps per walk")
    p.add_argument("--seed", type=int, default=2016, help="study seed")
    p.add_argument("--out", default="fall_risk.png", help="figure file (needs matplotlib)")
    args = p.parse_args()

    table = biped.table1(sims=args.sims, steps=args.steps, seed=args.seed)
    print(f"Table I: walks completing {args.steps} steps (seed {args.seed})")
    print(f"{'version':>7} {'subject':>8} {'completed':>9} {'falls/step':>11}  steps before each fall")
    for r in table:
        st = r["statistics"]
        falls = ", ".join(map(str, r["steps_before_fall"])) or "-"
        print(
            f"{r['version']:>7} {r['subject']:>8} {r['completed']:>4}/{r['sims']:<4} "
            f"{st['fall_probability_per_step']:>11.4f}  {falls}"
        )

    w = biped.walk("average", 3, seed=args.seed, steps=args.steps)
    d = w["duration"]
    print(
        f"\none version-3 walk, average subject: {w['steps_completed']} steps, "
        f"step duration {d.mean():.3f} ± {d.std(ddof=1):.3f} s, outcome {w['outcome']['kind']}"
    )
    if len(d) >= 2 * 3 + 10:
        g = biped.gait_measures(d, w["length"], w["speed"])
        print(f"stride-time CV {g['stride_time']['cv_percent']:.2f} % over {g['strides']} strides")

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("\n(matplotlib is not installed: no figure)")
        return

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    subjects = list(dict.fromkeys(r["subject"] for r in table))
    versions = list(dict.fromkeys(r["version"] for r in table))
    width = 0.8 / len(versions)
    for i, v in enumerate(versions):
        rows = {r["subject"]: r for r in table if r["version"] == v}
        rate = [rows[s]["statistics"]["completion_rate"] for s in subjects]
        lo = [rate[k] - rows[s]["statistics"]["completion_rate_95"][0] for k, s in enumerate(subjects)]
        hi = [rows[s]["statistics"]["completion_rate_95"][1] - rate[k] for k, s in enumerate(subjects)]
        x = np.arange(len(subjects)) + (i - (len(versions) - 1) / 2) * width
        ax1.bar(x, rate, width, yerr=[lo, hi], capsize=3, label=f"version {v}")
    ax1.set_xticks(np.arange(len(subjects)), subjects)
    ax1.set_ylim(0, 1.3)
    ax1.set_ylabel(f"walks completing {args.steps} steps (95 % CI)")
    ax1.set_title("Table I")
    ax1.legend(loc="upper center", ncol=len(versions), fontsize="small")
    ax2.plot(np.arange(len(d)), d, marker=".")
    ax2.set_xlabel("step")
    ax2.set_ylabel("duration [s]")
    ax2.set_title("version 3, average subject")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"\nwrote {args.out}")


if __name__ == "__main__":
    main()
