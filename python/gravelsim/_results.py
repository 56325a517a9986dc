"""Result objects: thin views over the arrays the compiled core hands over
(no copies: a column is a view into the run's table)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, List, Optional

import numpy as np


class _Table:
    """A numeric table: the first column is the independent variable."""

    def __init__(self, raw: dict):
        self.columns: List[str] = list(raw["columns"])
        self._values: np.ndarray = raw["values"]
        self._index = {name: j for j, name in enumerate(self.columns)}

    def __getitem__(self, column: str) -> np.ndarray:
        try:
            return self._values[:, self._index[column]]
        except KeyError:
            raise KeyError(f"no column {column!r}; the columns are {', '.join(self.columns)}") from None

    def __contains__(self, column: str) -> bool:
        return column in self._index

    def __len__(self) -> int:
        return self._values.shape[0]

    @property
    def values(self) -> np.ndarray:
        """The whole table, one row per time (or frequency), as in the CSV."""
        return self._values

    def to_pandas(self):
        import pandas as pd

        first = self.columns[0]
        frame = pd.DataFrame(self._values[:, 1:], columns=self.columns[1:], index=self._values[:, 0], copy=False)
        frame.index.name = first
        return frame


class AcResult(_Table):
    """The .ac table: .frequency and the printed columns (vm(), vp(), vdb(), ...)."""

    @property
    def frequency(self) -> np.ndarray:
        return self._values[:, 0]

    def complex(self, node: str) -> np.ndarray:
        """The complex phasor of a node from its printed vr()/vi() or vm()/vp() columns."""
        if f"vr({node})" in self and f"vi({node})" in self:
            return self[f"vr({node})"] + 1j * self[f"vi({node})"]
        if f"vm({node})" in self and f"vp({node})" in self:
            return self[f"vm({node})"] * np.exp(1j * np.radians(self[f"vp({node})"]))
        raise KeyError(f"print vr({node}) and vi({node}), or vm({node}) and vp({node}), to get the phasor of {node}")


class PsdResult(_Table):
    """The .psd table: .frequency and the one-sided PSD of each printed probe (units^2/Hz)."""

    @property
    def frequency(self) -> np.ndarray:
        return self._values[:, 0]


class DcResult(_Table):
    """The .dc table: the swept sources' values first (headed by their names), then the .print dc columns."""

    @property
    def sweep(self) -> np.ndarray:
        """The first (inner) source's value at each point."""
        return self._values[:, 0]


class OperatingPoint(dict):
    """The .op values by name: {"v(1)": ..., "i(r1)": ...}."""


class Result(_Table):
    """Everything one run computed.

    result.time and result["zc"] are the .print tran columns (numpy views),
    result.meas the .meas results by name (NaN where one failed; .meas psd
    among them), and .op, .dc, .ac, .psd and .modes the other analyses the
    netlist runs (None otherwise).
    """

    def __init__(self, raw: dict):
        self._has_tran = raw["tran"] is not None
        super().__init__(raw["tran"] if self._has_tran else {"columns": ["time"], "values": np.zeros((0, 1))})
        self.meas: Dict[str, float] = {name: value for name, value in raw["meas"]}
        self.warnings: List[str] = list(raw["warnings"])
        self.op: Optional[OperatingPoint] = None
        if raw["op"] is not None:
            values = raw["op"]["values"][:, 0]
            self.op = OperatingPoint(zip(raw["op"]["labels"], values.tolist()))
        self.ac: Optional[AcResult] = AcResult(raw["ac"]) if raw["ac"] is not None else None
        self.psd: Optional[PsdResult] = PsdResult(raw["psd"]) if raw.get("psd") is not None else None
        self.modes: Optional[_Table] = _Table(raw["modes"]) if raw["modes"] is not None else None
        self.dc: Optional[DcResult] = DcResult(raw["dc"]) if raw.get("dc") is not None else None

    @property
    def time(self) -> np.ndarray:
        return self._values[:, 0]

    def __repr__(self) -> str:
        parts = []
        if self._has_tran:
            parts.append(f"tran: {len(self)} rows x {len(self.columns) - 1} columns")
        for name in ("op", "dc", "ac", "psd", "modes"):
            if getattr(self, name) is not None:
                parts.append(name)
        if self.meas:
            parts.append(f"{len(self.meas)} measurements")
        return f"<gravelsim.Result {', '.join(parts) or 'empty'}>"


class Sensitivities:
    """Derivatives of one run's results with respect to .param values.

    .parameters: the values differentiated at, by name; .meas: the .meas
    results; .gradient[meas][param]: d(meas)/d(param); .waveforms: the
    .print tran columns and their derivatives d(col)/d(param) (when asked
    for); .op and .ac: the operating point's and the AC sweep's tables with
    their derivative columns (when the netlist has those analyses).
    """

    def __init__(self, raw: dict):
        self.parameters: Dict[str, float] = dict(zip(raw["parameters"], raw["values"]))
        self.meas: Dict[str, float] = {name: value for name, value, _ in raw["meas"]}
        self.gradient: Dict[str, Dict[str, float]] = {
            name: dict(zip(raw["parameters"], grads)) for name, _, grads in raw["meas"]}
        self.warnings: List[str] = list(raw["warnings"])
        self.waveforms: Optional[_Table] = _Table(raw["waveforms"]) if raw["waveforms"] is not None else None
        self.ac: Optional[AcResult] = AcResult(raw["ac"]) if raw["ac"] is not None else None
        self.op: Optional[Dict[str, Dict[str, float]]] = None
        if raw["op"] is not None:
            columns = raw["op"]["columns"][1:]
            self.op = {label: dict(zip(columns, row.tolist()))
                       for label, row in zip(raw["op"]["labels"], raw["op"]["values"])}

    def to_pandas(self):
        """One row per measurement: its value, then d/d(param) for each parameter."""
        import pandas as pd

        rows = {name: {"value": value, **{f"d/d({p})": d for p, d in self.gradient[name].items()}}
                for name, value in self.meas.items()}
        frame = pd.DataFrame.from_dict(rows, orient="index")
        frame.index.name = "measurement"
        return frame

    def __repr__(self) -> str:
        return (f"<gravelsim.Sensitivities of {len(self.meas)} measurements with respect to "
                f"{', '.join(self.parameters)}>")


@dataclass(frozen=True)
class Comfort:
    """ISO 2631-1 evaluation of one acceleration signal, as `gravelsim comfort` gives it."""

    aw: float      # frequency-weighted RMS, m/s^2
    vdv: float     # vibration dose value, m/s^1.75
    mtvv: float    # maximum transient vibration value (1 s running RMS); NaN if shorter than 1 s
    crest: float   # crest factor
    band: Optional[str]  # Annex C comfort reaction (Wk, Wd, Wc only)
    sample_rate: float
    samples: int


@dataclass(frozen=True)
class AxisValue:
    """One axis's part of an ISO 2631-1 vibration total value."""

    axis: str       # x, y, z, rx, ry, rz
    weighting: str  # the standard's weighting for this axis at the point
    k: float        # its multiplying factor (m/rad for rotation)
    aw: float       # the axis's weighted RMS (m/s^2, rad/s^2 for rotation)


@dataclass(frozen=True)
class TotalValue:
    """ISO 2631-1 vibration total value a_v = sqrt(sum (k a_w)^2) of one measuring point."""

    total: float
    point: str    # seat, back, feet
    purpose: str  # comfort, health
    axes: tuple   # of AxisValue, in the order given
    band: Optional[str]  # Annex C comfort reaction of the total (comfort only)


@dataclass(frozen=True)
class Seat:
    """SEAT = 100 % a_w(seat surface) / a_w(seat base), both with one weighting."""

    seat: float  # %, NaN if the base does not move
    surface_aw: float
    base_aw: float
