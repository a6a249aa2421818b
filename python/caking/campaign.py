"""Campaigns from Python: the runs of a campaign file, and their run on a dask.distributed
client (or here, one after another).

Everything but the handing out of runs is the Rust library the ``caking`` binary uses:
the expansion of the campaign file, each run folder's state read from its manifest, the
run itself (each task writes its content-addressed run folder as ``caking run`` does: the
same files, the same manifest), the folder's lock, and the gathering of ``results.csv``,
``points.csv`` and ``strength.svg``. So a campaign run here and one run by ``caking
campaign run`` (local or Slurm) give the same tables, byte for byte, and either resumes
the other's folder.

dask is optional: it is imported only when a client is given.
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

from . import _caking

__all__ = ["Campaign", "CampaignRun", "CampaignResult", "CampaignError", "campaign_run"]


class CampaignError(RuntimeError):
    """Runs of a campaign failed (or failed before and were not retried): the message
    names them; their folders hold ``log.txt`` and ``manifest.json``."""


@dataclass(frozen=True)
class CampaignRun:
    """One run of a campaign: its number (from 1), ``id`` (its folder's name, the first 16
    hex digits of ``hash``, the SHA-256 of ``scene``), the sweep values (keys as typed in
    the campaign file) and the resolved scene's TOML text."""

    number: int
    id: str
    hash: str
    values: dict
    describe: str
    scene: str


@dataclass
class CampaignResult:
    """What ``Campaign.run`` did: the campaign folder, the runs skipped (complete before),
    run now, and the gathered files (``results.csv``, ``points.csv``, ``strength.svg``)."""

    out: Path
    skipped: int
    ran: list = field(default_factory=list)
    files: list = field(default_factory=list)

    @property
    def results(self) -> Path:
        return self.out / "results.csv"

    @property
    def points(self) -> Path:
        return self.out / "points.csv"


def _distributed():
    try:
        import distributed
    except ImportError as e:
        raise ImportError(
            "Campaign.run(client=...) needs dask.distributed, which is not installed: "
            "pip install 'dask[distributed]'"
        ) from e
    return distributed


def _run_task(directory: str, action: str, threads: Optional[int]) -> Optional[str]:
    """One run, on a worker: its folder's scene into its folder. Returns None when the
    run completed, else the error (also in the folder's log.txt)."""
    return _caking.run_folder(directory, action, threads)


class Campaign:
    """A campaign file (``caking campaign check`` reads the same): ``runs()`` lists its runs,
    ``run(out, client=...)`` runs those not complete and gathers the tables."""

    def __init__(self, path: str | os.PathLike):
        self._inner = _caking.Campaign(os.fspath(path))
        self.path = Path(path)

    def __repr__(self) -> str:
        return repr(self._inner)

    def runs(self) -> list[CampaignRun]:
        """The runs the campaign expands to, in order."""
        return [CampaignRun(**r) for r in self._inner.runs()]

    def check(self) -> None:
        """Checks every run's scene as ``caking check`` does (raises ValueError naming the run)."""
        self._inner.check()

    def default_out(self) -> Path:
        """The folder ``caking campaign run`` uses without ``--out``: ``out/campaign-<file name>``."""
        return Path("out") / f"campaign-{self.path.stem}"

    def status(self, out: str | os.PathLike | None = None) -> list[dict]:
        """Each run's state from its folder's manifest (``caking campaign status``)."""
        return self._inner.status(os.fspath(out if out is not None else self.default_out()))

    def collect(self, out: str | os.PathLike | None = None) -> dict:
        """Gathers the folder into the tables at any time (``caking campaign collect``):
        a dict of ``complete``, ``incomplete`` and ``files``."""
        return self._inner.collect(os.fspath(out if out is not None else self.default_out()))

    def run(
        self,
        out: str | os.PathLike | None = None,
        client: Any = None,
        retry_failed: bool = False,
        threads: Optional[int] = None,
    ) -> CampaignResult:
        """Runs the runs not yet complete, then gathers ``results.csv``, ``points.csv`` and
        ``strength.svg`` into ``out`` (default ``out/campaign-<file name>``).

        With ``client`` (a ``dask.distributed.Client``) each run is one task on its
        workers; without, the runs run here, one after another. Complete runs are skipped,
        incomplete ones resume from their checkpoint; runs that failed before are reported,
        not run, unless ``retry_failed``. ``threads`` is each run's ``--threads``. The
        folder's lock is held throughout: a second campaign run on the same folder (here
        or ``caking campaign run``) is refused. Raises ``CampaignError`` when a run failed
        (nothing is gathered then: ``collect()`` marks what is missing).
        """
        out = Path(out if out is not None else self.default_out())
        if client is not None:
            _distributed()
        self.check()
        lock = _caking.CampaignLock(os.fspath(out))
        try:
            if lock.warning:
                warnings.warn(lock.warning, RuntimeWarning, stacklevel=2)
            plan = self._inner.plan(os.fspath(out), retry_failed)
            tasks = plan["tasks"]
            if client is None:
                errors = [_run_task(os.fspath(t["dir"]), t["action"], threads) for t in tasks]
            else:
                futures = [
                    client.submit(
                        _run_task,
                        os.fspath(t["dir"]),
                        t["action"],
                        threads,
                        key=f"caking-run-{t['id']}-{t['action']}",
                        pure=False,
                    )
                    for t in tasks
                ]
                errors = client.gather(futures)
            failed = [f"run {t['number']} ({t['describe']}): {e}" for t, e in zip(tasks, errors) if e is not None]
            before = [f"run {r['number']} ({r['describe']}): {r['why']}" for r in plan["reported"]]
            if failed or before:
                raise CampaignError(
                    f"ran {len(tasks) - len(failed)} of {len(tasks)} run(s) to completion in {plan['out']}; "
                    + "; ".join(
                        part
                        for part in (
                            "failed now: " + "; ".join(failed) if failed else "",
                            "not run: " + "; ".join(before) if before else "",
                        )
                        if part
                    )
                )
            gathered = self._inner.collect(os.fspath(plan["out"]))
        finally:
            lock.release()
        return CampaignResult(
            out=Path(plan["out"]),
            skipped=plan["skipped"],
            ran=[t["number"] for t in tasks],
            files=[Path(f) for f in gathered["files"]],
        )


def campaign_run(
    path: str | os.PathLike,
    out: str | os.PathLike | None = None,
    client: Any = None,
    retry_failed: bool = False,
    threads: Optional[int] = None,
) -> CampaignResult:
    """``Campaign(path).run(out, client=client, ...)``."""
    return Campaign(path).run(out, client=client, retry_failed=retry_failed, threads=threads)
