"""The biped walking simulator (Martin & Gregg 2016) from Python, with NumPy arrays.

Built from the project's Rust crates (crates/biped-py): every function calls the same library
function as the ``biped`` program, so the numbers are the same. See docs/python.md.

>>> import biped, numpy as np
>>> m = biped.Model("human6", subject="average")
>>> D, bias = m.dynamics(np.zeros(6), np.zeros(6))
>>> D.shape, bias.shape
((6, 6), (6,))
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable, Literal, Optional, Sequence, Union

from . import _biped
from ._biped import (
    Model,
    cycle_variability,
    dfa,
    dfa_box_sizes,
    dfa_min_len,
    gait,
    gait_measures,
    human_likeness,
    lag1_autocorrelation,
    resample,
    rms_difference,
    stance_of_cycle,
    stance_reaction,
    strides,
    summary,
    walk,
)

__version__: str = _biped.__version__

__all__ = [
    "Model",
    "Prosthesis",
    "Table1",
    "cycle_variability",
    "dfa",
    "dfa_box_sizes",
    "dfa_min_len",
    "gait",
    "gait_measures",
    "human_likeness",
    "lag1_autocorrelation",
    "resample",
    "rms_difference",
    "stance_of_cycle",
    "stance_reaction",
    "strides",
    "summary",
    "table1",
    "walk",
]


@dataclass(frozen=True)
class Prosthesis:
    """A powered knee-ankle prosthesis on one leg (docs/prosthesis.md), for ``biped.walk`` and
    ``biped.table1``: ``controller`` a bundled controller's name (``"oracle"``, ``"zero"``,
    ``"passive"``, ``"osl-fsm"``, ``"osl-fsm-tuned"``, ``"thigh-phase"``), a controller file,
    or (for ``biped.walk``) a Python object with ``reset(obs)`` and ``__call__(obs) -> (knee,
    ankle)`` in N·m, called at every sample with the observation's named fields (``t``,
    ``t_in_step``, ``step``, ``role``, ``knee``/``ankle``/``thigh`` with ``angle`` and
    ``velocity``, ``load``, ``grf``, ``cop``, ``body_weight``, ``body_mass``; docs/python.md);
    ``rate_hz`` the sample rate (``None``: continuous, stateless controllers only); ``latency``
    in samples; ``limits`` ``"osl"`` or ``"none"``; ``leg`` the prosthetic leg's role in the
    first step (``"stance"`` or ``"swing"``); ``mass`` ``"intact"`` (the prosthetic leg's own
    body is not built yet). A plain string is ``Prosthesis(that string)``. Bad values are a
    ValueError naming the field and the allowed range. A Python controller that raises or
    returns something other than two finite numbers ends its walk, with the exception in the
    walk's ``controller_error``."""

    controller: Any
    rate_hz: Optional[float] = 200.0
    latency: int = 0
    limits: Literal["osl", "none"] = "osl"
    leg: Literal["stance", "swing"] = "stance"
    mass: Literal["intact"] = "intact"


class Table1(list[dict[str, Any]]):
    """The rows of Table I, one dict per version and subject (as in ``table1.json``).

    ``spec`` is the study that produced them and ``walks`` one dict per walk (as the lines of
    ``walks.jsonl``: steps completed, fall, per-step durations and speeds). With a device,
    ``prosthesis`` is the paired study (as ``prosthesis.json``: per subject and version the
    intact and device completions, the paired table and the exact McNemar p); otherwise None.
    """

    spec: dict[str, Any]
    walks: list[dict[str, Any]]
    prosthesis: Optional[dict[str, Any]]

    def __init__(
        self,
        rows: Iterable[dict[str, Any]],
        spec: dict[str, Any],
        walks: list[dict[str, Any]],
        prosthesis: Optional[dict[str, Any]] = None,
    ) -> None:
        super().__init__(rows)
        self.spec = spec
        self.walks = walks
        self.prosthesis = prosthesis

    def to_pandas(self) -> Any:
        """The rows as a pandas DataFrame, nested fields flattened (``falls_forward``,
        ``statistics_completion_rate``, …). Needs pandas."""
        try:
            import pandas as pd  # type: ignore[import-untyped, unused-ignore]
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Table1.to_pandas() needs pandas (pip install pandas)") from e
        return pd.json_normalize(list(self), sep="_")

    def __repr__(self) -> str:
        cells = ", ".join(
            f"v{r['version']} {r['subject']}: {r['completed']}/{r['sims']}" for r in self
        )
        return f"Table1([{cells}])"


def table1(
    sims: int = 10,
    steps: int = 100,
    seed: int = 2016,
    versions: Sequence[int] = (1, 2, 3),
    subjects: Sequence[str] = ("slow", "average", "fast"),
    threads: Optional[int] = None,
    contact_checks: bool = True,
    preset: Literal["paper", "adult"] = "adult",
    double_support: bool = False,
    prosthesis: Union[Prosthesis, str, None] = None,
) -> Table1:
    """Run the Monte-Carlo study of Table I (what ``biped table1`` runs; no files written).

    ``sims`` walks of ``steps`` steps per version and subject, with study seed ``seed``, on
    ``threads`` worker threads (``None``: all cores; the results do not depend on it). The GIL
    is released while the walks run. Returns the rows of Table I as a :class:`Table1` (a list
    of dicts equal to the ``rows`` of ``table1.json``). ``preset`` (``"paper"`` or
    ``"adult"``, the default; docs/presets.md) chooses the gaits, variability models and walk
    settings; another name is a ValueError naming the allowed ones. ``double_support=True``
    walks the two-domain gaits with a finite double support (docs/double-support.md).
    With ``prosthesis`` every walk also runs with the device on its stream and
    :attr:`Table1.prosthesis` holds the paired study (docs/prosthesis.md).
    """
    spec, rows, walks, paired = _biped.table1(
        sims=sims,
        steps=steps,
        seed=seed,
        versions=list(versions),
        subjects=list(subjects),
        threads=threads,
        contact_checks=contact_checks,
        preset=preset,
        double_support=double_support,
        prosthesis=prosthesis,
    )
    return Table1(rows, spec, walks, paired)
