"""Type stubs of the compiled module `biped._biped` (crates/biped-py/src; docs/python.md).

Arrays are float64 NumPy arrays. Functions taking states accept one state, shape ``(N,)``, or
many, shape ``(n, N)`` (one per row), and return unbatched or batched results accordingly.
Bad input raises ``ValueError`` with the field named and the allowed range.
"""

from typing import Any, Literal, Optional, Sequence, TypedDict, Union, final, overload

import numpy as np
import numpy.typing as npt

__version__: str
__all__ = [
    "Model",
    "gait",
    "walk",
    "table1",
    "human_likeness",
    "summary",
    "lag1_autocorrelation",
    "dfa",
    "dfa_box_sizes",
    "dfa_min_len",
    "strides",
    "gait_measures",
    "resample",
    "cycle_variability",
    "rms_difference",
    "stance_reaction",
    "stance_of_cycle",
    "__version__",
]

_FloatArray = npt.NDArray[np.float64]
_ArrayLike = npt.ArrayLike
_ModelName = Literal["human6", "compass", "roundfoot", "threelink"]
_SubjectName = Literal["slow", "average", "fast"]
# A preset of gaits, variability models and walk settings (docs/presets.md); another name is a
# ValueError naming the allowed ones.
_PresetName = Literal["paper", "adult"]
_Version = Union[Literal["periodic", 0, 1, 2, 3], int, str]

@final
class Model:
    """A planar biped model, ``D(q) q̈ + C(q, q̇) q̇ + G(q) = Γ`` (docs/model.md).

    ``name``: ``human6`` (6 coordinates), ``compass``, ``roundfoot`` (2), ``threelink`` (3).
    ``subject``: the human model's subject (default ``average``; human6 only). ``params``: a
    dict of parameters replacing the defaults (the subject's for human6), each range-checked.
    """

    def __new__(
        cls,
        name: _ModelName,
        subject: Optional[_SubjectName] = None,
        params: Optional[dict[str, float]] = None,
    ) -> "Model": ...
    @property
    def name(self) -> str: ...
    @property
    def dof(self) -> int:
        """Number of coordinates N."""
    @property
    def coordinates(self) -> list[str]: ...
    @property
    def params(self) -> dict[str, float]:
        """Every field of the model's parameter struct."""
    @property
    def total_mass(self) -> float: ...
    def dynamics(self, q: _ArrayLike, dq: _ArrayLike) -> tuple[_FloatArray, _FloatArray]:
        """``(D, bias)``: D(q) ``(N, N)`` and C(q, q̇) q̇ + G(q) ``(N,)``; for ``(n, N)``
        states ``(n, N, N)`` and ``(n, N)``."""
    def mass_matrix(self, q: _ArrayLike) -> _FloatArray:
        """D(q): ``(N, N)`` or ``(n, N, N)``."""
    def coriolis(self, q: _ArrayLike, dq: _ArrayLike) -> _FloatArray:
        """C(q, q̇) (Christoffel form): ``(N, N)`` or ``(n, N, N)``."""
    def gravity(self, q: _ArrayLike) -> _FloatArray:
        """G(q) = ∂V/∂q: ``(N,)`` or ``(n, N)``."""
    def forward_dynamics(
        self, q: _ArrayLike, dq: _ArrayLike, u: Optional[_ArrayLike] = None
    ) -> _FloatArray:
        """q̈ = D⁻¹(Γ − C q̇ − G) for generalised forces ``u`` = Γ (N per state, default 0;
        for human6 Γ = (0, u₁…u₅)). ``ValueError`` where D is not positive definite."""
    def energy(self, q: _ArrayLike, dq: _ArrayLike) -> Union[float, _FloatArray]:
        """½ q̇ᵀ D q̇ + V(q) [J]: a float for one state, ``(n,)`` for many."""
    def kinetic_energy(self, q: _ArrayLike, dq: _ArrayLike) -> Union[float, _FloatArray]: ...
    def potential_energy(self, q: _ArrayLike) -> Union[float, _FloatArray]: ...
    def hip(self, q: _ArrayLike) -> _FloatArray:
        """Hip position (x, y) [m]: ``(2,)`` or ``(n, 2)``."""

class _Gait(TypedDict):
    subject: str
    step_period: float
    t_star: float
    stride_period: float
    speed: float
    step_length: float
    q_plus: _FloatArray
    dq_plus: _FloatArray
    theta_plus: float
    theta_minus: float
    alpha: _FloatArray
    restricted_eigenvalue: float
    eigenvalues: npt.NDArray[np.complex128]
    fit_errors: dict[str, float]
    target_speed: float
    target_stride_period: float
    late_touchdown_normal: Optional[float]
    late_touchdown_shift: float

@overload
def gait(subject: _SubjectName, double_support: Literal[False] = False) -> _Gait:
    """The subject's designed periodic gait (``biped gait show``): T* (``t_star``), the
    post-impact fixed point, the Bézier coefficients ``alpha`` (5 outputs × M+1), the restricted
    and the full-order Poincaré eigenvalues."""

@overload
def gait(subject: _SubjectName, double_support: Literal[True]) -> dict[str, Any]:
    """The subject's two-domain gait with a finite double support (``biped gait show
    --double-support --json``, docs/double-support.md): its file as a dict, with
    ``double_support_fraction``, ``toe_off_percent``, ``grf_peak_per_leg_bw``,
    ``grf_valley_per_leg_bw``, ``grf_peak_total_bw``, ``fit_rms_deg``, ``ankle_fit_rms_deg``,
    ``restricted_eigenvalue`` and each domain's motion."""

def walk(
    subject: _SubjectName,
    version: Optional[_Version] = None,
    seed: Optional[int] = None,
    steps: int = 100,
    walk: Optional[int] = None,
    record: bool = False,
    contact_checks: bool = True,
    preset: _PresetName = "adult",
    double_support: bool = False,
    prosthesis: Any = None,
) -> dict[str, Any]:
    """A walk (``biped walk --json``): per step ``duration``, ``length``, ``speed``,
    ``s_plus``, ``s_minus``, ``energy_margin`` (arrays), ``outcome``, ``completed``, ``steps_completed``; for
    versions 1–3 also ``max_magnitude`` and ``draws``; with ``record=True`` the trajectory
    ``t`` (from the walk's start), ``step``, ``q``, ``dq``, ``ground_reaction``,
    ``swing_height``. Defaults: version ``periodic``, seed 2016, walk 0; ``seed``, ``walk``
    (with the subject, the random stream: simulation ``walk`` of a study) and
    ``contact_checks`` apply to versions 1–3. ``preset`` (``"paper"`` or ``"adult"``, the
    default) chooses the gait, variability model and walk settings (docs/presets.md).
    With ``double_support=True`` the two-domain gait walks (``biped walk --double-support``):
    the periodic gait per step ``duration``, ``double_support_duration``,
    ``single_support_duration``, ``advance``, ``speed``, and with ``record=True`` the trajectory
    ``t``, ``step``, ``domain``, ``q``, ``dq`` and both feet's forces ``force_stance``,
    ``force_other`` ([tangential, normal] in N, shape ``(samples, 2)``); versions 1–3 as without
    it, plus ``double_support_draws`` (each double support's draw; not with ``record``).
    With ``prosthesis`` (a ``biped.Prosthesis`` or a controller's name) the walk has the device
    on one leg (``biped walk --prosthesis --json``): its report (per step ``steps`` with the
    device's record, ``symmetry``, ``rms_torque_nm``, ``grf_first_peak_bw``, ``outcome``) and
    ``duration``, ``length``, ``speed`` as arrays and ``prosthesis_role`` per step."""

def table1(
    sims: int = 10,
    steps: int = 100,
    seed: Optional[int] = None,
    versions: Optional[Sequence[int]] = None,
    subjects: Optional[Sequence[str]] = None,
    threads: Optional[int] = None,
    contact_checks: bool = True,
    preset: _PresetName = "adult",
    double_support: bool = False,
    prosthesis: Any = None,
) -> list[Any]:
    """``[spec, rows, walks, paired]`` of the Table I study; use ``biped.table1``. With
    ``double_support=True`` the two-domain gaits walk (``biped table1 --double-support``);
    ``paired`` is the paired study with ``prosthesis``, else None."""

def human_likeness(
    subject: _SubjectName = "average",
    version: Optional[_Version] = None,
    strides: int = 600,
    seed: Optional[int] = None,
    walk: Optional[int] = None,
    contact_checks: bool = True,
    preset: _PresetName = "adult",
    double_support: bool = False,
) -> dict[str, Any]:
    """One long walk measured against adult walking (``biped human-likeness --json``), in
    ``preset`` (``"paper"`` or ``"adult"``, the default; docs/presets.md); with
    ``double_support=True`` of the two-domain gait (``--double-support``)."""

class _Summary(TypedDict):
    n: int
    mean: float
    sd: float
    cv_percent: float

class _Dfa(TypedDict):
    n: int
    alpha: float
    box_sizes: npt.NDArray[np.int64]
    fluctuations: _FloatArray

def summary(x: _ArrayLike) -> _Summary:
    """Mean, sample SD and CV [%] (n ≥ 2, finite)."""

def lag1_autocorrelation(x: _ArrayLike) -> float: ...
def dfa(x: _ArrayLike, box_sizes: Optional[Sequence[int]] = None) -> _Dfa:
    """DFA-1 with boxes 16 … N/9 (18 log-spaced sizes), or the ``box_sizes`` given."""

def dfa_box_sizes(n: int) -> list[int]: ...
def dfa_min_len() -> int: ...
def strides(step_durations: _ArrayLike, warm_up: int = 10) -> _FloatArray:
    """Stride times: skip ``warm_up`` steps, then sum consecutive pairs."""

def gait_measures(
    durations: _ArrayLike, lengths: _ArrayLike, speeds: _ArrayLike, warm_up: int = 10
) -> dict[str, Any]:
    """Stride-time and step statistics, lag-1 autocorrelation and DFA of a walk."""

def resample(
    t: _ArrayLike, y: _ArrayLike, t0: float, t1: float, n: int = 101
) -> _FloatArray: ...
def cycle_variability(strides: _ArrayLike) -> dict[str, Any]:
    """Stride-to-stride mean and SD at each percent of ``(k, 101)`` normalised strides."""

def rms_difference(a: _ArrayLike, b: _ArrayLike) -> float: ...
def stance_reaction(
    stance: _ArrayLike, reference: Optional[_ArrayLike] = None
) -> dict[str, Optional[float]]: ...
def stance_of_cycle(
    cycle_percent: _ArrayLike, grf_bw: _ArrayLike, threshold_bw: float = 0.02
) -> _FloatArray: ...
