"""Type stubs of the compiled module ``fdi._fdi`` (re-exported by ``fdi``)."""

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__version__: str
__all__ = [
    "FdiError",
    "DataError",
    "ConfigError",
    "ModelError",
    "BaselineError",
    "AnalysisError",
    "Realization",
    "Mode",
    "Baseline",
    "DiagnosisResult",
    "Diagnosis",
    "Record",
    "identify",
    "simulate",
    "read",
    "__version__",
]

_PathLike = Union[str, "os.PathLike[str]"]
_ArrayLike = npt.ArrayLike
#: One test: a ``(u, y)`` pair of arrays, a ``Record``, or the path of a test file.
_Test = Union[Tuple[_ArrayLike, _ArrayLike], "Record", _PathLike]
#: _Tests: a directory of test files, one file, or a list of tests.
_Tests = Union[_PathLike, Sequence[_Test]]
#: A settings file's path, or its TOML text (a ``str`` with a line break or an ``=``).
_TomlOrPath = Union[str, "os.PathLike[str]"]

class FdiError(Exception):
    """Base class of every error fdi raises."""

class DataError(FdiError):
    """Unusable test data: an unreadable file, a wrong shape, NaN, mismatched tests."""

class ConfigError(FdiError):
    """Settings out of their range, or a settings or thresholds file that does not parse."""

class ModelError(FdiError):
    """A structural model or simulation settings (excitation, faults) that do not build."""

class BaselineError(FdiError):
    """A baseline file that cannot be read, is not a baseline, or contradicts itself."""

class AnalysisError(FdiError):
    """An identification, alignment or statistic that failed on data that read well."""

@final
class Record:
    """One test: commands ``u`` (samples x inputs), outputs ``y`` (samples x outputs), ``dt``."""

    u: npt.NDArray[np.float64]
    y: npt.NDArray[np.float64]
    dt: float
    def __new__(cls, u: _ArrayLike, y: _ArrayLike, dt: float) -> "Record": ...
    @property
    def samples(self) -> int: ...
    @property
    def t(self) -> npt.NDArray[np.float64]:
        """The time of every sample, ``k * dt`` (s)."""
    def to_csv(self, precision: Optional[int] = None) -> str:
        """The CSV text ``fdi simulate`` writes for this record."""

@final
class Mode:
    """One mode of a realization (frequencies in Hz, damping as a ratio)."""

    @property
    def frequency_hz(self) -> float: ...
    @property
    def natural_frequency_hz(self) -> float: ...
    @property
    def damping_ratio(self) -> float: ...
    @property
    def mpc(self) -> float: ...
    @property
    def emac(self) -> Optional[float]: ...
    @property
    def emac_output(self) -> Optional[float]: ...
    @property
    def emac_input(self) -> Optional[float]: ...
    @property
    def contribution(self) -> float: ...
    @property
    def oscillatory(self) -> bool: ...
    @property
    def stable(self) -> bool: ...
    @property
    def shape(self) -> npt.NDArray[np.complex128]:
        """Mode shape at the sensors, largest component 1."""
    @property
    def participation(self) -> npt.NDArray[np.complex128]: ...
    def mac(self, other: "Mode") -> float:
        """Modal assurance criterion of the two shapes, in [0, 1]."""

@final
class Realization:
    """``x[k+1] = A x[k] + B u[k]``, ``y[k] = C x[k] + D u[k]`` at the interval ``dt``."""

    A: npt.NDArray[np.float64]
    B: npt.NDArray[np.float64]
    C: npt.NDArray[np.float64]
    D: npt.NDArray[np.float64]
    dt: float
    hankel_singular_values: npt.NDArray[np.float64]
    modes: List[Mode]
    order_rule: str
    observer_order: Optional[int]
    hankel: Tuple[int, int]
    warnings: List[str]
    @property
    def order(self) -> int: ...
    def to_json(self) -> str:
        """The JSON of ``fdi identify --json``."""
    def to_dict(self) -> Dict[str, Any]: ...

@final
class Diagnosis:
    """The verdict; ``sensor`` and ``actuator`` are 1-based."""

    @property
    def cls(self) -> str:
        """``"healthy"``, ``"sensor"``, ``"actuator"`` or ``"structural"``."""
    @property
    def sensor(self) -> Optional[int]: ...
    @property
    def actuator(self) -> Optional[int]: ...
    @property
    def detail(self) -> Optional[str]: ...
    @property
    def trace(self) -> List[str]: ...
    @property
    def faulty(self) -> bool: ...

@final
class DiagnosisResult:
    """A diagnosis with everything behind it, and the reports of ``fdi diagnose``."""

    diagnosis: Diagnosis
    @property
    def coefficients(self) -> Dict[str, float]: ...
    @property
    def frequencies(self) -> Dict[str, npt.NDArray[np.float64]]:
        """``{"healthy": ..., "current": ...}`` mean frequency per mode (Hz), NaN if lost."""
    @property
    def current_frequencies(self) -> List[npt.NDArray[np.float64]]: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def false_alarm(self) -> Dict[str, Any]: ...
    def to_json(self) -> str:
        """The JSON ``fdi diagnose --json`` writes."""
    def to_dict(self) -> Dict[str, Any]: ...
    def report_html(self, path: Optional[_PathLike] = None) -> Optional[str]:
        """The HTML of ``fdi diagnose --report``: written to ``path``, or returned."""

@final
class Baseline:
    """The healthy side of a diagnosis, in the file format of ``fdi baseline --json``."""

    @staticmethod
    def from_tests(
        tests: _Tests,
        dt: Optional[float] = None,
        *,
        order: Optional[int] = None,
        observer_order: Optional[int] = None,
        hankel: Optional[Tuple[int, int]] = None,
        segments: Optional[int] = None,
        stats: Optional[str] = None,
        false_alarm_rate: Optional[float] = None,
        augment: Optional[Tuple[int, float]] = None,
        seed: int = 0,
        config: Optional[_TomlOrPath] = None,
        inputs: Optional[Sequence[str]] = None,
        outputs: Optional[Sequence[str]] = None,
        delimiter: Optional[str] = None,
        skip_rows: int = 0,
    ) -> "Baseline": ...
    @staticmethod
    def load(path: _PathLike) -> "Baseline": ...
    @staticmethod
    def from_json(text: str, path: Optional[str] = None) -> "Baseline": ...
    def save(self, path: _PathLike) -> None: ...
    def to_json(self) -> str: ...
    def diagnose(
        self,
        current: _Tests,
        dt: Optional[float] = None,
        *,
        thresholds: Optional[_TomlOrPath] = None,
        rules: Optional[str] = None,
    ) -> DiagnosisResult: ...
    @property
    def order(self) -> int: ...
    @property
    def inputs(self) -> int: ...
    @property
    def outputs(self) -> int: ...
    @property
    def dt(self) -> float: ...
    @property
    def realizations(self) -> int: ...
    @property
    def frequencies(self) -> npt.NDArray[np.float64]: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def healthy_files(self) -> List[str]: ...
    @property
    def settings(self) -> str: ...

def identify(
    u: _ArrayLike,
    y: _ArrayLike,
    dt: float,
    order: Optional[int] = None,
    observer_order: Optional[int] = None,
    *,
    hankel: Optional[Tuple[int, int]] = None,
) -> Realization:
    """The realization and modes of one test, as ``fdi identify`` finds them."""

def simulate(
    model: _TomlOrPath,
    *,
    duration: float,
    dt: float,
    excitation: str = "white",
    noise: float = 0.0,
    input_noise: float = 0.0,
    tests: int = 1,
    seed: int = 0,
    faults: Optional[Sequence[str]] = None,
) -> List[Record]:
    """The tests ``fdi simulate`` writes, as records."""

def read(
    path: _PathLike,
    *,
    inputs: Optional[Sequence[str]] = None,
    outputs: Optional[Sequence[str]] = None,
    dt: Optional[float] = None,
    delimiter: Optional[str] = None,
    skip_rows: int = 0,
) -> Record:
    """One test file of any supported format."""
