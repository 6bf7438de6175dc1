"""Fault detection and classification of vibrating structures.

``fdi`` identifies a state-space realization of every healthy and every current vibration test
(ERA/OKID), brings them into one set of coordinates, scores each against the healthy
population with Mahalanobis discordances, and lets an expert system say whether a sensor (and
which one), an actuator or the structure itself has failed.

>>> import fdi
>>> baseline = fdi.Baseline.from_tests("fixtures/examples/healthy")
>>> result = baseline.diagnose("fixtures/examples/sensor-2-damaged")
>>> print(result.diagnosis)
sensor (sensor 2): damaged (gain 0.20)

The same computation as the ``fdi`` command line, with the same JSON and HTML reports and the
same baseline files; see docs/python.md.
"""

from ._fdi import (
    AnalysisError,
    Baseline,
    BaselineError,
    ConfigError,
    DataError,
    Diagnosis,
    DiagnosisResult,
    FdiError,
    Mode,
    ModelError,
    Realization,
    Record,
    __version__,
    identify,
    read,
    simulate,
)

__all__ = [
    "AnalysisError",
    "Baseline",
    "BaselineError",
    "ConfigError",
    "DataError",
    "Diagnosis",
    "DiagnosisResult",
    "FdiError",
    "Mode",
    "ModelError",
    "Realization",
    "Record",
    "__version__",
    "identify",
    "read",
    "simulate",
]
