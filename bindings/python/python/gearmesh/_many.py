"""``run_many``: many designs on all cores, or across a Dask cluster.

Without a client the designs run on a thread pool (the engine releases the GIL while it
solves, so the threads use every core). With a ``dask.distributed.Client`` each design is one
Dask task (``client.map`` / ``client.gather``): Dask schedules, retries and moves the results;
gearmesh brings no scheduler of its own. Results come back in the order of ``configs`` and are
equal to ``gearmesh.run(config)`` of each (the engine is deterministic).

A design that fails never costs the others their results: each failure is kept, by index, as a
:class:`DesignFailure` in its place (or, with ``on_error="raise"``, the first failure by index
raises, naming the design).
"""

from __future__ import annotations

import os
import warnings
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Iterable, List, Optional, Tuple

from ._warnings import BatchWarning, collect


class DesignFailure:
    """A design of a :func:`run_many` batch that failed: its ``index`` in ``configs``, the
    exception ``error`` (``ValueError`` for invalid input, ``RuntimeError`` for a solver
    failure) and its ``message``. Falsy, so ``[r for r in batch if r]`` keeps the results."""

    __slots__ = ("index", "error")

    def __init__(self, index: int, error: BaseException) -> None:
        self.index = index
        self.error = error

    @property
    def message(self) -> str:
        return str(self.error)

    def __bool__(self) -> bool:
        return False

    def __repr__(self) -> str:
        return f"DesignFailure(index={self.index}, {type(self.error).__name__}: {self.error})"


class BatchResult(list):
    """The results of :func:`run_many` in the order of ``configs``: a list whose entries are
    results, or :class:`DesignFailure` for the designs that failed. ``failures`` lists those,
    ``results`` the successful ones, ``summary()`` says which failed and why."""

    @property
    def failures(self) -> List[DesignFailure]:
        return [r for r in self if isinstance(r, DesignFailure)]

    @property
    def results(self) -> List[Any]:
        return [r for r in self if not isinstance(r, DesignFailure)]

    @property
    def warnings(self) -> List[BatchWarning]:
        """Every distinct warning of the batch once, with its code and how many designs gave
        it (``count``, ``designs``)."""
        return collect(r if not isinstance(r, DesignFailure) else None for r in self)

    def summary(self, most: int = 10) -> str:
        fails = self.failures
        if not fails:
            return f"all {len(self)} designs succeeded"
        lines = [f"{len(fails)} of {len(self)} designs failed:"]
        lines += [f"  design {f.index}: {type(f.error).__name__}: {f.error}" for f in fails[:most]]
        if len(fails) > most:
            lines.append(f"  … and {len(fails) - most} more (BatchResult.failures has them all)")
        return "\n".join(lines)

    def raise_first(self) -> None:
        """Raises the first failure by index (its own exception type, the design named)."""
        for f in self.failures:
            raise type(f.error)(f"design {f.index} of {len(self)}: {f.error}") from f.error


def _run_one(config: Any) -> Tuple[bool, Any]:
    """(True, result) or (False, exception): a failure travels back as data, so a Dask batch
    or a thread pool keeps every other design's result."""
    from ._gearmesh import run as _run
    from ._study import wrap

    try:
        # The batch raises each distinct warning once (run_many), not once per design.
        return True, wrap(_run(config, False))
    except (ValueError, RuntimeError, OSError, TypeError) as e:
        return False, e


def run_many(
    configs: Iterable[Any],
    client: Optional[Any] = None,
    workers: Optional[int] = None,
    on_error: str = "collect",
) -> BatchResult:
    """Runs every design of ``configs`` (each a dict, TOML text, path or None, as for
    :func:`gearmesh.run`) and returns their results in input order (a :class:`BatchResult`).

    ``client``: a ``dask.distributed.Client``; the designs then run as Dask tasks on its
    cluster (give paths only when every worker sees the same files; dicts and TOML text travel
    with the task). ``workers``: threads without a client (default: the CPU count).

    Every distinct warning of the designs is raised once as a ``GearmeshWarning`` (its code,
    message and the number of designs that gave it; ``BatchResult.warnings`` lists them), on
    the caller's side also for a Dask batch.

    ``on_error``: ``"collect"`` (default) keeps each failing design as a :class:`DesignFailure`
    at its index and warns once with the summary of the failures (``RuntimeWarning``);
    ``"raise"`` raises the first failure by index, its message starting ``design K of N:``,
    after the batch has run.
    """
    if on_error not in ("collect", "raise"):
        raise ValueError(f'on_error: expected "collect" or "raise", got {on_error!r}')
    configs = list(configs)
    if client is not None:
        # pure=False: every design is its own task, even if two configs are equal.
        futures = client.map(_run_one, configs, pure=False)
        outcomes = list(client.gather(futures))
    else:
        n = workers or os.cpu_count() or 1
        with ThreadPoolExecutor(max_workers=max(1, min(n, len(configs) or 1))) as pool:
            outcomes = list(pool.map(_run_one, configs))
    batch = BatchResult(r if ok else DesignFailure(i, r) for i, (ok, r) in enumerate(outcomes))
    # The designs' warnings, raised here on the caller's side (for a Dask batch: on the client,
    # after the gather), once per distinct warning with the number of designs that gave it.
    from . import GearmeshWarning

    for w in batch.warnings:
        warnings.warn(f"{w} of {len(batch)}", GearmeshWarning, stacklevel=2)
    if batch.failures:
        if on_error == "raise":
            batch.raise_first()
        warnings.warn(batch.summary(), RuntimeWarning, stacklevel=2)
    return batch
