"""Type stubs of qmep._qmep, the compiled half of the qmep package (see qmep/__init__.py)."""

from typing import Any, Callable, Literal, Optional, Sequence, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str
FIGURES: list[str]
CHOICES: dict[str, list[tuple[str, str]]]
"""The words of each worded keyword (preset, prep, strength, discretization, bulk, rule), with
what each means: the library's own lists, as ``qmep train --help`` prints them."""

Preset = Literal["paper", "physical"]
Rule = Literal["sequential", "synchronous", "hybrid"]
Discretization = Literal["cont", "sin"]
# "physical", "full-release", or a kernel strength a as a number (or its text).
StrengthValue = Union[Literal["physical", "full-release"], float, str]
# "incompressible", or a finite bulk modulus K/μ > 0; float("inf") is refused as `--bulk inf`
# is: "expected incompressible or a positive K/μ such as 3".
BulkValue = Union[Literal["incompressible"], float, str]

class Events:
    """What one step of a Glass did (``slip``, ``avalanche``, ``drive_to``, ``cycle``)."""

    @property
    def slips(self) -> int:
        """Slips made by the step."""
    @property
    def avalanches(self) -> npt.NDArray[np.int64]:
        """Sizes (slips) of the avalanches the step settled, in order."""
    @property
    def cells(self) -> npt.NDArray[np.int64]:
        """The cell (y·N + x) of every slip, in order (``numpy.unique`` gives the cells
        involved)."""
    @property
    def directions(self) -> npt.NDArray[np.int8]:
        """The direction of every slip, +1 forward or -1 backward, in order."""
    @property
    def trigger(self) -> Optional[int]:
        """The cell that started the avalanche (``slip``, ``avalanche``), or None."""
    @property
    def strain(self) -> float:
        """The applied strain after the step."""
    @property
    def settled(self) -> bool:
        """Whether the glass is stable after the step."""

class Glass:
    """One prepared realization of the QMEP lattice, prepared as ``qmep state`` prepares it.

    Keywords are the command line's model flags without dashes, with its defaults, and take its
    words (``CHOICES``): ``rule="synchronous"``, ``strength="full-release"``,
    ``bulk="incompressible"``. The model is resolved by the same library code as the command
    line's (the preset, then the keywords on top). A bad value raises ValueError with the command
    line's message (``bulk=float("inf")``: "invalid --bulk inf: expected incompressible or a
    positive K/μ such as 3"), an unknown keyword TypeError.
    """

    def __init__(
        self,
        size: int = 16,
        seed: int = 1,
        *,
        preset: Optional[Preset] = None,
        prep: Optional[str] = None,
        kappa: float = 2.0,
        lambda_: float = 0.1,
        eta: float = 1.0,
        strength: Optional[StrengthValue] = None,
        discretization: Optional[Discretization] = None,
        bulk: Optional[BulkValue] = None,
        rule: Optional[Rule] = None,
        avalanche_cap: int = 0,
        branch_cap: int = 0,
    ) -> None: ...
    @property
    def size(self) -> int:
        """Lattice side N."""
    @property
    def seed(self) -> int:
        """Landscape seed."""
    @property
    def ell(self) -> npt.NDArray[np.int32]:
        """Branch index of every cell, (N, N), read-only."""
    @property
    def stress(self) -> npt.NDArray[np.float64]:
        """Local stress σ at the current strain, (N, N), read-only."""
    @property
    def sigma_plus(self) -> npt.NDArray[np.float64]:
        """Forward threshold σ⁺ of each cell's current branch, (N, N), read-only."""
    @property
    def sigma_minus(self) -> npt.NDArray[np.float64]:
        """Backward threshold σ⁻ (a magnitude) of each cell's current branch, (N, N)."""
    @property
    def x_plus(self) -> npt.NDArray[np.float64]:
        """Forward plastic strength x⁺ = σ⁺ − σ, (N, N), read-only."""
    @property
    def x_minus(self) -> npt.NDArray[np.float64]:
        """Backward plastic strength x⁻ = σ⁻ + σ, (N, N), read-only."""
    @property
    def strain(self) -> float:
        """Applied strain ε."""
    @property
    def macro_stress(self) -> float:
        """Macroscopic stress Σ (the mean local stress)."""
    @property
    def slips(self) -> int:
        """Slips since preparation."""
    @property
    def state_hash(self) -> int:
        """Configuration hash (``f"{h:016x}"`` is qmep train's ``hash``)."""
    @property
    def is_stable(self) -> bool:
        """Whether every cell is within its thresholds."""
    @property
    def stability_interval(self) -> tuple[float, float]:
        """The strains (ε⁻, ε⁺) between which the configuration is stable."""
    @property
    def params(self) -> dict[str, Any]:
        """The model parameters in force (the ``params`` of the state document)."""
    def slip(self, direction: Literal[1, -1] = 1) -> Events:
        """One slip: the next relaxation step of an open avalanche, else the strain moves in
        ``direction`` to the next instability and its cell slips."""
    def avalanche(self, direction: Literal[1, -1] = 1, limit: Optional[float] = None) -> Events:
        """One avalanche in ``direction``, the strain not beyond ``limit`` (then no slip)."""
    def drive_to(self, eps: float) -> Events:
        """Drives the strain monotonically to ``eps``, relaxing every avalanche."""
    def cycle(self, amp: float, phase: Literal["in", "out"] = "in") -> Events:
        """One cycle 0 → ±amp → 0 → ∓amp → 0, as ``qmep state --amp AMP --cycles 1``."""
    def train(self, amp: float, cycles: int = 10000) -> dict[str, Any]:
        """Trains in place until the T-state repeats or ``cycles`` are spent; the limit cycle
        (the keys of ``qmep.train`` from ``amp`` to ``hash``)."""
    def copy(self) -> "Glass":
        """An independent copy."""
    def __copy__(self) -> "Glass": ...
    def __deepcopy__(self, memo: Any) -> "Glass": ...
    @overload
    def export_state(self, format: None = None, pretty: bool = False) -> dict[str, Any]: ...
    @overload
    def export_state(self, format: Literal["json", "ron"], pretty: bool = False) -> str: ...
    def export_state(
        self, format: Optional[str] = None, pretty: bool = False
    ) -> Union[dict[str, Any], str]:
        """The ``qmep state`` document: a dict, or with ``format`` the text it prints."""

def train(
    *,
    amp: float,
    size: int = 16,
    seed: int = 1,
    cycles: int = 10000,
    preset: Optional[Preset] = None,
    prep: Optional[str] = None,
    kappa: float = 2.0,
    lambda_: float = 0.1,
    eta: float = 1.0,
    strength: Optional[StrengthValue] = None,
    discretization: Optional[Discretization] = None,
    bulk: Optional[BulkValue] = None,
    rule: Optional[Rule] = None,
    avalanche_cap: int = 0,
    branch_cap: int = 0,
) -> dict[str, Any]:
    """The summary of ``qmep train --json`` (every key but ``seconds``)."""

def readout(
    glass: Glass,
    amps: Sequence[float],
    kind: Literal["sequential", "parallel"] = "sequential",
    phase: Literal["in", "out"] = "in",
) -> dict[str, npt.NDArray[Any]]:
    """A read-out of ``glass``: arrays ``amps``, ``d_st``, ``d_m`` and ``slips``."""

def readout_minimum(
    amps: Sequence[float],
    curves: Union[Sequence[float], Sequence[Sequence[float]]],
    sigmas: float = 3.0,
) -> Optional[tuple[float, float]]:
    """(eps_R_min, d_min) of the mean of read-out curves (one per glass) by the figures' rule
    (a dip at least ``sigmas`` standard errors deep), or None."""

def _figure(
    name: str,
    *,
    out: str,
    realizations: Optional[int] = None,
    shard: Optional[str] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
    quick: bool = False,
    cycles: Optional[int] = None,
    amps: Optional[Sequence[float]] = None,
    readout_amps: Optional[Sequence[float]] = None,
    alternate: Optional[float] = None,
    seed: int = 2024,
    fresh: bool = False,
    t_state: Optional[Literal["entry", "budget"]] = None,
    size: int = 16,
    preset: Optional[Preset] = None,
    prep: Optional[str] = None,
    **model: Any,
) -> dict[str, Any]: ...
