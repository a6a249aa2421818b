"""caking: DEM of powder caking by capillary liquid bridges, from Python.

The work is done by the Rust library (the extension ``caking._caking``); this module
broadcasts arguments, names bad ones, and wraps results in small objects whose fields are
numpy arrays (``to_pandas()`` where pandas is installed).

- ``bridge(model, radius, gap, volume=... | volume_star=..., contact_angle=0, surface_tension=...)``
- ``pack(n, porosity, radius=..., seed=1, psd=None, periodic=(True, True, True))``
- ``Scene.from_toml(text)``, ``Scene.from_file(path)``, ``Scene.from_dict(d)``, ``Scene.run(...)``
- ``Campaign(path)``, ``Campaign.runs()``, ``Campaign.run(out, client=...)`` (a dask.distributed
  client, optional), ``campaign_run(path, out, client=...)``
"""

from __future__ import annotations

import os

from dataclasses import dataclass, field
from typing import Any, Callable, Optional

import numpy as np

from . import _caking
from ._caking import REV_TENSILE, Scene as _Scene, SceneError, VERSION
from .campaign import Campaign, CampaignError, CampaignResult, CampaignRun, campaign_run

__all__ = [
    "bridge",
    "laws",
    "pack",
    "Scene",
    "SceneError",
    "Campaign",
    "CampaignError",
    "CampaignResult",
    "CampaignRun",
    "campaign_run",
    "BridgeResult",
    "Packing",
    "RunResult",
    "Tensile",
    "REV_TENSILE",
    "WATER_SURFACE_TENSION",
    "__version__",
]

__version__ = VERSION

#: Surface tension of water at 25 C [N/m], the default of ``caking bridge --gamma``.
WATER_SURFACE_TENSION = 0.07197


def _pandas():
    try:
        import pandas
    except ImportError as e:
        raise ImportError(
            "to_pandas() needs pandas, which is not installed: pip install pandas "
            "(or pip install 'caking[pandas]')"
        ) from e
    return pandas


def _floats(name: str, value) -> np.ndarray:
    """``value`` as a float64 array; a value that is not numbers is refused by name."""
    try:
        a = np.asarray(value, dtype=np.float64, order="C")
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name} must be a number or an array of numbers, got {value!r}") from e
    return a


def laws() -> list[str]:
    """The bridge law names ``bridge`` takes (those of ``caking bridge --model``)."""
    return list(_caking.laws())


@dataclass
class BridgeResult:
    """Bridges evaluated over broadcast arguments; every array has the broadcast shape.

    ``exists`` says where there is a bridge; where there is none ``force`` is 0 and
    ``reason`` names why (``no-liquid``, ``beyond-rupture``, ``outside-condensation-window``,
    ``outside-law-domain``; ``None`` where a bridge exists). ``filling_angle_deg``,
    ``suction`` and ``rupture_gap`` are NaN where the law does not define them (``caking
    bridge`` prints null there).
    """

    model: str
    radius: np.ndarray
    gap: np.ndarray
    volume: np.ndarray
    volume_star: np.ndarray
    contact_angle: np.ndarray
    surface_tension: np.ndarray
    force: np.ndarray
    force_star: np.ndarray
    force_willett: np.ndarray
    exists: np.ndarray
    reason: np.ndarray
    filling_angle_deg: np.ndarray
    suction: np.ndarray
    rupture_gap: np.ndarray

    def to_pandas(self):
        """One row per bridge (the arrays flattened)."""
        pd = _pandas()
        cols = {k: np.ravel(getattr(self, k)) for k in self.__dataclass_fields__ if k != "model"}
        frame = pd.DataFrame(cols)
        frame.insert(0, "model", self.model)
        return frame


def bridge(
    model: str,
    radius,
    gap,
    volume=None,
    volume_star=None,
    contact_angle=0.0,
    surface_tension=WATER_SURFACE_TENSION,
) -> BridgeResult:
    """Evaluates bridge law ``model`` between two equal spheres, broadcast over the arguments.

    radius [m], gap s (surface to surface) [m], the liquid volume as ``volume`` [m^3] or
    ``volume_star`` (V / (4/3 pi R^3)), contact_angle [deg], surface_tension [N/m]; the
    laws, checks and reasons of ``caking bridge``. Bad input raises ``ValueError`` naming
    the argument, the element and the value.
    """
    if not isinstance(model, str):
        raise ValueError(f"model must be a law name (one of {', '.join(laws())}), got {model!r}")
    if (volume is None) == (volume_star is None):
        raise ValueError("give the bridge volume: volume=<m^3> or volume_star=<V/V_particle>, one of them")
    args = {
        "radius": _floats("radius", radius),
        "gap": _floats("gap", gap),
        "contact_angle": _floats("contact_angle", contact_angle),
        "surface_tension": _floats("surface_tension", surface_tension),
    }
    vname = "volume" if volume is not None else "volume_star"
    args[vname] = _floats(vname, volume if volume is not None else volume_star)
    try:
        shape = np.broadcast_shapes(*(a.shape for a in args.values()))
    except ValueError:
        shapes = ", ".join(f"{k} {a.shape}" for k, a in args.items())
        raise ValueError(f"the arguments' shapes do not broadcast together: {shapes}") from None
    out = _caking.bridge(
        model,
        list(shape),
        args["radius"],
        args["gap"],
        args.get("volume"),
        args.get("volume_star"),
        args["contact_angle"],
        args["surface_tension"],
    )
    spread = {k: np.broadcast_to(a, shape).copy() for k, a in args.items() if k not in ("volume", "volume_star")}
    reason = np.array(out["reason"], dtype=object).reshape(shape)
    return BridgeResult(
        model=out["model"],
        volume=out["volume"],
        volume_star=out["volume_star"],
        force=out["force"],
        force_star=out["force_star"],
        force_willett=out["force_willett"],
        exists=out["exists"],
        reason=reason,
        filling_angle_deg=out["filling_angle_deg"],
        suction=out["suction"],
        rupture_gap=out["rupture_gap"],
        **spread,
    )


@dataclass
class Packing:
    """A packing: ``positions`` (n, 3) [m], ``radii`` (n,) [m], the box, and the statistics
    ``caking pack --format json`` prints (``statistics``) with the generator's work
    (``generation``)."""

    positions: np.ndarray
    radii: np.ndarray
    box_min: list
    box_max: list
    periodic: list
    seed: int
    statistics: dict
    generation: dict

    def to_pandas(self):
        """One row per sphere: x, y, z, radius."""
        pd = _pandas()
        return pd.DataFrame(
            {"x": self.positions[:, 0], "y": self.positions[:, 1], "z": self.positions[:, 2], "radius": self.radii}
        )


def pack(n, porosity, radius=None, seed=1, psd=None, periodic=(True, True, True)) -> Packing:
    """A seeded random packing of ``n`` spheres at ``porosity`` (``caking pack``): radius
    [m] or ``psd`` (``mono:R``, ``uniform:MIN,MAX``, ``lognormal:MEDIAN,SIGMA``); the same
    seed gives the same bits. Bad input raises ``ValueError`` naming the argument."""
    try:
        porosity = float(porosity)
    except (TypeError, ValueError):
        raise ValueError(f"porosity must be a number, got {porosity!r}") from None
    if radius is not None:
        try:
            radius = float(radius)
        except (TypeError, ValueError):
            raise ValueError(f"radius must be a number, got {radius!r}") from None
    if isinstance(periodic, (str, bytes)) or len(periodic) != 3:
        raise ValueError(f"periodic must be three bools (x, y, z), got {periodic!r}")
    out = _caking.pack(n, porosity, radius, seed, psd, tuple(bool(p) for p in periodic))
    return Packing(**out)


@dataclass
class Tensile:
    """A tensile test's result: the curve (``curve``: a dict of arrays, one entry per sample:
    time, displacement, displacement_ratio, cross_section [Pa], ...), the index of the peak
    and of the failure point, and the strength summary (what ``tensile.json`` holds)."""

    curve: dict
    peak: int
    failure: Optional[int]
    summary: dict

    @property
    def strength(self) -> float:
        """The peak cross-section stress [Pa]."""
        return self.summary["strength_pa"]

    def to_pandas(self):
        """The curve, one row per sample."""
        return _pandas().DataFrame(self.curve)


@dataclass
class RunResult:
    """What ``Scene.run`` produced.

    ``series``: a dict of arrays named as the columns of ``series.csv`` (``step``, ``phase``,
    ``time_s``, ...; NaN where the run does not track a quantity, an empty cell in the CSV);
    ``tensile``: a ``Tensile`` or None; ``bridges``: the bridge network at the end (``pairs``
    (m, 2), ``forces`` [N], ``volumes`` [m^3], ``gaps`` [m], ``rupture_gaps`` [m]);
    ``particles``: final ``positions`` and ``radii``; ``state``: the run state (liquid,
    equilibrium reports); ``steps``: steps run.
    """

    steps: int
    step: int
    time: float
    series: dict
    tensile: Optional[Tensile]
    bridges: dict
    particles: dict
    state: dict = field(default_factory=dict)

    def series_pandas(self):
        """The series as a DataFrame, one row per series row."""
        return _pandas().DataFrame(self.series)

    def bridges_pandas(self):
        """The bridge network as a DataFrame, one row per bridge."""
        b = self.bridges
        return _pandas().DataFrame(
            {
                "i": b["pairs"][:, 0],
                "j": b["pairs"][:, 1],
                "force": b["forces"],
                "volume": b["volumes"],
                "gap": b["gaps"],
                "rupture_gap": b["rupture_gaps"],
            }
        )

    def to_pandas(self):
        """The series as a DataFrame (``series_pandas``)."""
        return self.series_pandas()


_INTEGER_COLUMNS = ("contacts", "bridges")


def _series(raw: dict) -> dict:
    names = raw["columns"]
    values = raw["values"]
    out = {"step": raw["step"], "phase": np.array(raw["phase"], dtype=object)}
    for k, name in enumerate(names[2:]):
        col = values[:, k] if values.size else np.zeros(0)
        out[name] = col.astype(np.int64) if name in _INTEGER_COLUMNS else col
    return out


class Scene:
    """A validated scene (the checks and messages of ``caking check``; errors raise
    ``SceneError``, a ``ValueError``). Make one with ``Scene.from_toml(text)``,
    ``Scene.from_file(path)`` or ``Scene.from_dict(d)`` (written as TOML, then read by the
    same parser: ``scene.text``), or ``Scene(x)`` with any of the three."""

    def __init__(self, source, name=None, directory=None):
        if isinstance(source, _Scene):
            self._inner = source
        elif isinstance(source, dict):
            self._inner = _Scene.from_dict(source, name, directory)
        elif isinstance(source, str) and ("\n" in source or "=" in source):
            # TOML text: a scene has at least one `key = value`; a file name has neither.
            self._inner = _Scene.from_toml(source, name, directory)
        elif isinstance(source, (str, os.PathLike)):
            self._inner = _Scene.from_file(os.fspath(source))
        else:
            raise ValueError(f"a scene is TOML text, a file name or a dict, got {type(source).__name__}")

    @classmethod
    def from_toml(cls, text: str, name=None, directory=None) -> "Scene":
        return cls(_Scene.from_toml(text, name, directory))

    @classmethod
    def from_file(cls, path) -> "Scene":
        return cls(_Scene.from_file(str(path)))

    @classmethod
    def from_dict(cls, value: dict, name=None, directory=None) -> "Scene":
        if not isinstance(value, dict):
            raise ValueError(f"a scene dict must be a dict, got {type(value).__name__}")
        return cls(_Scene.from_dict(value, name, directory))

    @property
    def text(self) -> str:
        """The scene's TOML text."""
        return self._inner.text

    @property
    def path(self) -> str:
        return str(self._inner.path)

    @property
    def phases(self) -> list[str]:
        """The phases as ``caking check`` lists them."""
        return list(self._inner.phases)

    @property
    def particles(self) -> int:
        return self._inner.particles

    def __repr__(self) -> str:
        return repr(self._inner)

    def run(
        self,
        threads: Optional[int] = None,
        on_sample: Optional[Callable[[dict], Any]] = None,
        on_series: Optional[Callable[[dict], Any]] = None,
    ) -> RunResult:
        """Runs the scene through the library's experiment runner (as ``caking run`` does,
        without writing files). ``on_sample(sample)`` gets each tensile sample as a dict,
        ``on_series(row)`` each series row; an exception raised in one stops the run and is
        raised here, and so does Ctrl-C (KeyboardInterrupt)."""
        raw = self._inner.run(threads, on_sample, on_series)
        t = raw["tensile"]
        tensile = Tensile(curve=t["curve"], peak=t["peak"], failure=t["failure"], summary=t["summary"]) if t else None
        return RunResult(
            steps=raw["steps"],
            step=raw["step"],
            time=raw["time"],
            series=_series(raw["series"]),
            tensile=tensile,
            bridges=raw["bridges"],
            particles=raw["particles"],
            state=raw["state"],
        )
