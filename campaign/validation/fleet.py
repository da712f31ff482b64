"""A fleet of bench runs validated side by side, on this machine's cores or a Dask cluster.

:func:`map_jobs` is the engine: it runs one function over many items in worker processes
and yields each result as it comes. :func:`validate_runs` uses it to validate many run
folders (``campaign validate RUN_DIR RUN_DIR ...``), one process per run folder; the
diagnosis benchmark runs its own jobs through it.

Locally the workers are a process pool forked from this process (they inherit the compiled
simulator, as the diagnosis' workers do, :mod:`campaign.validation.diagnose`), each with its
BLAS on one thread. On a cluster (``scheduler="tcp://host:port"``) the jobs go to a Dask
scheduler through :mod:`distributed`, the optional extra ``campaign[fleet]``: every worker
must have ``campaign`` installed and see the run folders at the same paths (a shared file
system). Dask's nanny starts its worker processes with one BLAS thread already
(``distributed.nanny.pre-spawn-environ``), and they are daemonic: a job there must not start
processes of its own.
"""

from __future__ import annotations

import functools
import os
import signal
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import CampaignError
from ..progress import Progress, no_progress
from ..run_folder import remove_stale_partials
from .validate import validate_run  # loaded before the local workers fork: they inherit it

CONNECT_TIMEOUT_S = 10.0
"""How long a Dask scheduler is tried before it is said to be unreachable [s]."""


class FleetError(CampaignError):
    """Jobs cannot be sent: ``distributed`` not installed, the scheduler unreachable, a run
    folder named twice."""


@dataclass
class FleetResult:
    """What became of one run folder of a fleet."""

    run_dir: Path
    """The run folder, as the caller named it."""
    result: dict | None
    """:func:`~campaign.validation.validate.validate_run`'s result (what ``validation.json``
    holds), or None if the run could not be validated."""
    error: str | None
    """Why the run could not be validated (the one-line message of its
    :class:`~campaign.errors.CampaignError`), or None."""


# ------------------------------------------------------------------------ the engine


def map_jobs(
    fn: Callable[[Any], Any],
    items: Iterable,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    progress: Progress | None = None,
    stage: str = "Jobs",
) -> Iterator[tuple[int, Any]]:
    """Run ``fn(item)`` for every item in worker processes; yield the results as they come.

    A generator: nothing starts before its first ``next``. The pool or the cluster's client
    is shut down when the generator ends, is closed (the caller breaks out of its loop) or
    raises; jobs not finished then are cancelled, and the local workers still running one
    are terminated.

    Parameters
    ----------
    fn : callable(item) -> result
        The job. A module-level function (or a :func:`functools.partial` of one), so that
        it can be pickled for a cluster's workers; its result must pickle too.
    items : iterable
        The jobs' arguments, one job each.
    scheduler : str, optional
        A Dask scheduler's address, e.g. ``"tcp://10.0.0.5:8786"`` (any address
        :class:`distributed.Client` accepts): the jobs run on its workers. Needs the optional
        extra ``campaign[fleet]``. This machine's processes if absent.
    workers : int, optional
        Local worker processes (the machine's cores if absent; never more than the jobs).
        With 1 the jobs run in this process, one after the other in their order, without a
        pool. Not used with a ``scheduler``, whose cluster has its own workers.
    progress : callable(stage, done, total, item), optional
        Told ``stage`` with 0 jobs done before the first, then after each job with the
        finished item (its text when it is a path, a string or a number; "" otherwise), see
        :mod:`campaign.progress`.
    stage : str
        The progress stage's label.

    Yields
    ------
    index : int
        The job's position in ``items``.
    result
        What ``fn`` returned for it.

    Raises
    ------
    FleetError
        If ``workers`` is below 1, ``distributed`` is not installed, or the scheduler
        cannot be reached within :data:`CONNECT_TIMEOUT_S`.
    Exception
        Whatever a job raised (that ``fn`` did not catch), once the workers are stopped.
    """
    items = list(items)
    progress = progress or no_progress
    if workers is not None and workers < 1:
        raise FleetError(f"workers={workers}: expected at least 1 worker process")
    progress(stage, 0, len(items), "")
    if not items:
        return
    if scheduler is not None:
        jobs = _on_cluster(fn, items, scheduler)
    elif min(workers or os.cpu_count() or 1, len(items)) == 1:
        jobs = ((i, fn(item)) for i, item in enumerate(items))
    else:
        jobs = _on_pool(fn, items, min(workers or os.cpu_count() or 1, len(items)))
    try:
        for done, (i, result) in enumerate(jobs, start=1):
            progress(stage, done, len(items), _label(items[i]))
            yield i, result
    finally:
        jobs.close()


def _label(item) -> str:
    """A job's item as the progress line shows it: a path, string or number; "" else."""
    if isinstance(item, (str, os.PathLike, int, float)):
        return os.fspath(item) if isinstance(item, os.PathLike) else str(item)
    return ""


def _init_worker() -> None:
    """A local worker: its BLAS (numpy's linear algebra) on one thread, the processes being
    the parallelism (see :func:`campaign.validation.diagnose._init_worker`), and the
    signals left to the parent. Ctrl-C reaches the parent, which stops the pool; SIGTERM
    ends a worker at once, whatever handler the command line had installed before the
    fork."""
    from threadpoolctl import threadpool_limits

    threadpool_limits(1)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _on_pool(fn, items: list, workers: int) -> Iterator[tuple[int, Any]]:
    """The jobs on a pool of ``workers`` local processes, forked where the system can."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor, as_completed

    # fork: the workers inherit the compiled simulator instead of loading it again
    fork = "fork" in mp.get_all_start_methods()
    ctx = mp.get_context("fork") if fork else mp.get_context()
    pool = ProcessPoolExecutor(workers, mp_context=ctx, initializer=_init_worker)
    finished = False
    try:
        futures = {pool.submit(fn, item): i for i, item in enumerate(items)}
        for future in as_completed(futures):
            yield futures[future], future.result()
        finished = True
    finally:
        if not finished:  # a job raised, Ctrl-C, or the caller stopped: no result is wanted
            _terminate(pool)
        pool.shutdown(wait=True, cancel_futures=True)


def _terminate(pool) -> None:
    """End a process pool's workers, the jobs they run with them."""
    if hasattr(pool, "terminate_workers"):  # Python 3.14
        pool.terminate_workers()
        return
    for process in list((getattr(pool, "_processes", None) or {}).values()):
        if process.is_alive():
            process.terminate()


def _on_cluster(fn, items: list, scheduler) -> Iterator[tuple[int, Any]]:
    """The jobs on the workers of the Dask scheduler at ``scheduler``."""
    try:
        import distributed
    except ImportError:
        raise FleetError(
            f"scheduler {scheduler}: a Dask cluster needs the 'distributed' package, which "
            "is not installed; install it with: pip install 'campaign[fleet]'") from None
    try:
        client = distributed.Client(scheduler, timeout=CONNECT_TIMEOUT_S,
                                    set_as_default=False)
    except (OSError, ValueError) as exc:
        reason = " ".join(str(exc).split()) or type(exc).__name__
        raise FleetError(f"scheduler {scheduler}: cannot reach the Dask scheduler "
                         f"({reason})") from None
    futures = []
    try:
        futures = client.map(fn, items, pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        for future in distributed.as_completed(futures, loop=client.loop):
            yield index[future.key], future.result()
    finally:
        try:
            pending = [f for f in futures if not f.done()]
            if pending:
                client.cancel(pending)
        finally:
            client.close()


# ------------------------------------------------------------------------ validation


def validate_runs(
    run_dirs: Iterable[str | Path],
    tests=None,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    progress: Progress | None = None,
) -> list[FleetResult]:
    """Validate many bench run folders side by side; write each one's ``validation.json``.

    Each run folder is one job, :func:`~campaign.validation.validate.validate_run` with one
    process (its diagnosis does not start a pool of its own: a pool inside a pool would
    oversubscribe the cores, and a Dask worker cannot have child processes). A run folder
    that cannot be validated (a :class:`~campaign.errors.CampaignError`: missing, not a
    bench run, a test it does not have) is a :class:`FleetResult` with its ``error``; the
    others go on.

    Parameters
    ----------
    run_dirs : iterable of path
        Run folders made with ``campaign run --source bench``, each named once. On a
        cluster they are sent as absolute paths, which the workers must see.
    tests : list of int, optional
        The tests to use in every run (all each run's if absent).
    scheduler : str, optional
        A Dask scheduler's address (see :func:`map_jobs`); this machine's processes if
        absent.
    workers : int, optional
        Local processes, one run folder each at a time (see :func:`map_jobs`).
    progress : callable(stage, done, total, item), optional
        Told ``"Validating runs"`` with the run folders validated (see
        :mod:`campaign.progress`).

    Returns
    -------
    list of FleetResult
        One per run folder, in the order of ``run_dirs``.

    Raises
    ------
    FleetError
        If a run folder is named twice (two validations would write it at once), or the
        cluster cannot be used (see :func:`map_jobs`).
    """
    run_dirs = [Path(r) for r in run_dirs]
    seen: dict[Path, Path] = {}
    for run_dir in run_dirs:
        key = run_dir.resolve()
        if key in seen:
            same = "" if seen[key] == run_dir else f" (the folder of {seen[key]})"
            raise FleetError(f"{run_dir}: named twice{same}; each run folder is validated "
                             "once, two validations would write it at the same time")
        seen[key] = run_dir
    sent = [r.absolute() for r in run_dirs] if scheduler is not None else run_dirs
    results: list[FleetResult | None] = [None] * len(run_dirs)
    try:
        for i, result in map_jobs(functools.partial(_validate_one, tests=tests), sent,
                                  scheduler=scheduler, workers=workers, progress=progress,
                                  stage="Validating runs"):
            results[i] = FleetResult(run_dirs[i], result.result, result.error)
    except BaseException:
        if scheduler is None:  # the half-written files of the workers stopped
            for run_dir in run_dirs:
                remove_stale_partials(run_dir)
        raise
    return results


def _validate_one(run_dir: Path, tests=None) -> FleetResult:
    """One job of :func:`validate_runs`: one run folder validated in this process."""
    try:
        return FleetResult(run_dir, validate_run(run_dir, tests=tests, workers=1), None)
    except CampaignError as exc:
        return FleetResult(run_dir, None, "; ".join(
            line.strip() for line in str(exc).splitlines() if line.strip()))
