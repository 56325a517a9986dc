"""gravelsim from Python: netlists loaded once and run in memory, results as
numpy arrays and pandas DataFrames, sweeps on threads, ISO 2631 comfort.

    >>> import gravelsim
    >>> car = gravelsim.load("netlists/halfcar_passive.net")
    >>> result = car.run({"speed": 10})
    >>> result.time, result["zc"], result.meas["zc_pp"]

The engine is the compiled library the command line uses (gravelsim._core):
the same rows, bit for bit, as `gravelsim run` writes to CSV.
"""

from __future__ import annotations

from ._core import Diagnostic, NetlistError, SimulationError, __version__
from ._results import (AcResult, AxisValue, Comfort, DcResult, OperatingPoint, PsdResult, Result, Seat,
                       Sensitivities, TotalValue)
from ._netlist import (GravelsimWarning, Netlist, comfort, load, loads, overall_total_value, run, seat, sweep,
                       total_value)

__all__ = [
    "AcResult",
    "AxisValue",
    "Comfort",
    "DcResult",
    "Diagnostic",
    "GravelsimWarning",
    "Netlist",
    "NetlistError",
    "OperatingPoint",
    "PsdResult",
    "Result",
    "Seat",
    "Sensitivities",
    "SimulationError",
    "TotalValue",
    "__version__",
    "comfort",
    "load",
    "loads",
    "overall_total_value",
    "run",
    "seat",
    "sweep",
    "total_value",
]
