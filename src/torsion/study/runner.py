"""Running a Monte Carlo or grid study: cases in parallel, rows written as they finish.

Each case is one model (the nominal one with the case's parameter values set by path,
:func:`torsion.study.paths.set_values`) and one :class:`torsion.Analysis`, from which
every output is computed (:mod:`torsion.study.outputs`).  The cases run

* in this process (``workers=1``),
* on the local cores (``workers=N``, default all of them:
  :class:`concurrent.futures.ProcessPoolExecutor`, the cases sent in chunks), or
* on a Dask distributed cluster (``scheduler="tcp://host:port"``; the optional
  ``distributed`` package, ``pip install torsion[cluster]``).  The workers need torsion
  installed and nothing else: the model and the study travel with the tasks, the rows
  come back to this process, which alone writes the output file.

The output CSV gets one row per case as its chunk finishes (flushed); at the end the
file is rewritten sorted by case.  Given an output file that already holds rows of the
same study, the run resumes: those cases are kept and not run again (a row cut short by
a kill is dropped and run again), and the finished table is the one a straight run
writes, since case ``i``'s values depend only on the seed and ``i``
(:mod:`torsion.study.sampling`) and every number is written with ``repr`` (read back
exactly).
"""

from __future__ import annotations

import math
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ModelFileError, TorsionError

#: Most cases in one chunk sent to a worker.
MAX_CHUNK = 25


@dataclass(frozen=True, eq=False)
class StudyResult:
    """The table of a Monte Carlo or grid study.

    Attributes
    ----------
    study : Study
        The study.
    columns : tuple of str
        ``case``, every parameter path, every output name.
    table : numpy.ndarray, shape (cases, len(columns))
        One row per case, sorted by case: the case number, the parameter values (SI),
        the outputs (in the units of :data:`torsion.study.outputs.UNITS`; NaN for a
        case whose model or analysis failed).
    failures : tuple of (int, str)
        Cases that failed in this run, with the error.
    resumed : int
        Cases read back from the output file, not run again.
    elapsed : float
        Wall time of the run, s.
    where : str
        Where the cases ran (``"local, N workers"`` or the scheduler address).
    notes : tuple of str
        Remarks on the nominal model's forced response (e.g. no damping: peak outputs
        then depend on the speed grid), from :func:`torsion.study.outputs.check_outputs`.
    """

    study: object
    columns: tuple
    table: np.ndarray
    failures: tuple = ()
    resumed: int = 0
    elapsed: float = 0.0
    where: str = "local"
    notes: tuple = ()

    def column(self, name: str) -> np.ndarray:
        """The values of one column.

        Parameters
        ----------
        name : str
            A column name (``case``, a parameter path or an output name).

        Returns
        -------
        numpy.ndarray
        """
        if name not in self.columns:
            from ..errors import did_you_mean

            raise KeyError(f"no column {name!r}{did_you_mean(name, self.columns)}")
        return self.table[:, self.columns.index(name)]

    def summary(self) -> dict:
        """Statistics of every parameter and output column (finite values only).

        Returns
        -------
        dict
            ``column -> {"mean", "std", "min", "p5", "p50", "p95", "max", "count"}``.
        """
        out = {}
        for j, c in enumerate(self.columns[1:], start=1):
            x = self.table[:, j]
            x = x[np.isfinite(x)]
            if not x.size:
                out[c] = {"count": 0}
                continue
            p5, p50, p95 = np.percentile(x, [5, 50, 95])
            out[c] = {"mean": float(x.mean()), "std": float(x.std(ddof=1)) if x.size > 1
                      else 0.0, "min": float(x.min()), "p5": float(p5), "p50": float(p50),
                      "p95": float(p95), "max": float(x.max()), "count": int(x.size)}
        return out

    def to_dict(self, rows: bool = True) -> dict:
        """JSON-ready dict: ``study``, ``kind``, ``cases``, ``columns``, ``rows`` (lists;
        non-finite values as null), ``summary``, ``failures``, ``notes``.

        Parameters
        ----------
        rows : bool, optional
            Include the rows (default True).

        Returns
        -------
        dict
        """
        d = {"study": self.study.name, "kind": self.study.kind, "cases": int(len(self.table)),
             "columns": list(self.columns), "summary": self.summary(),
             "failures": [{"case": int(i), "error": e} for i, e in self.failures],
             "resumed": int(self.resumed), "elapsed_s": float(self.elapsed),
             "where": self.where, "notes": list(self.notes)}
        if rows:
            d["rows"] = [[int(r[0])] + [float(v) if math.isfinite(v) else None for v in r[1:]]
                         for r in self.table]
        return d


# --------------------------------------------------------------------- a case
def evaluate_case(model, study, resolved, i: int):
    """Run one case.

    Parameters
    ----------
    model : Model
        The nominal model.
    study : Study
        The study.
    resolved : tuple of Resolved
        Its parameters (:func:`torsion.study.sampling.resolve`).
    i : int
        Case number.

    Returns
    -------
    (int, numpy.ndarray, list of float, str or None)
        The case, its parameter values (SI), its outputs and the error (None when it
        ran).
    """
    from ..analysis.pipeline import Analysis
    from .outputs import compute
    from .paths import set_values
    from .sampling import assignments, case_values

    values = case_values(study, resolved, i)
    try:
        m = set_values(model, assignments(resolved, values))
        a = Analysis(m)
        outs = [compute(a, o) for o in study.outputs]
        return i, values, outs, None
    except (TorsionError, np.linalg.LinAlgError) as exc:
        return i, values, [math.nan] * len(study.outputs), " ".join(str(exc).split())


def run_chunk(model, study, resolved, cases):
    """Run a list of cases (the unit of work sent to a worker).

    Parameters
    ----------
    model : Model
        The nominal model.
    study : Study
        The study.
    resolved : tuple of Resolved
        Its parameters.
    cases : sequence of int
        Case numbers.

    Returns
    -------
    list
        :func:`evaluate_case` of each.
    """
    import warnings

    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore", RuntimeWarning)
        return [evaluate_case(model, study, resolved, int(i)) for i in cases]


_WORKER: dict = {}


def _init_worker(model, study, resolved):
    _WORKER["args"] = (model, study, resolved)


def _worker_chunk(cases):
    return run_chunk(*_WORKER["args"], cases)


# ------------------------------------------------------------------ the table
def _fmt(v) -> str:
    return repr(float(v))


def _row_text(row) -> str:
    i, values, outs, _ = row
    return ",".join([str(int(i))] + [_fmt(v) for v in values] + [_fmt(v) for v in outs])


def _read_existing(path: Path, columns, study, resolved) -> dict:
    """Rows of a previous run of the same study in ``path``: ``case -> line``; the file
    is cut back to its last complete row."""
    from .sampling import case_values

    raw = path.read_bytes()
    if not raw:
        return {}
    text = raw.decode("utf-8")
    lines = text.split("\n")
    complete = lines[:-1]  # the text after the last newline is a row cut short
    header = ",".join(columns)
    if not complete and header.startswith(lines[0]):
        return {}  # killed while writing the header
    if not complete or complete[0] != header:
        got = (complete[0] if complete else lines[0])[:80]
        raise ModelFileError(f"{path}: holds another table (columns {got!r}), not this "
                             f"study's ({header[:80]!r}): give another -o, or delete it")
    done: dict = {}
    n = len(study.paths)
    for k, line in enumerate(complete[1:], start=2):
        if not line.strip():
            continue
        cells = line.split(",")
        try:
            i = int(cells[0])
            vals = [float(x) for x in cells[1:]]
        except ValueError:
            raise ModelFileError(f"{path}:{k}: not a row of this study: {line[:60]!r}; "
                                 "give another -o, or delete it") from None
        if len(cells) != len(columns) or not 0 <= i < study.cases:
            raise ModelFileError(f"{path}:{k}: not a row of this study (case {cells[0]!r}, "
                                 f"{len(cells)} columns): give another -o, or delete it")
        want = case_values(study, resolved, i)
        if [_fmt(v) for v in vals[:n]] != [_fmt(v) for v in want]:
            raise ModelFileError(f"{path}:{k}: case {i} was run with other parameter "
                                 "values (another seed, model or study): give another -o, "
                                 "or delete it")
        done.setdefault(i, line)
    return done


def _parse_rows(lines, ncol) -> np.ndarray:
    if not lines:
        return np.zeros((0, ncol))
    return np.array([[float(x) for x in ln.split(",")] for ln in lines], dtype=float)


def default_workers() -> int:
    """All local cores this process may use.

    Returns
    -------
    int
    """
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def _chunks(todo, workers: int):
    size = max(1, min(MAX_CHUNK, math.ceil(len(todo) / (4 * max(workers, 1)))))
    return [todo[k:k + size] for k in range(0, len(todo), size)]


def run_study(model, study, *, output=None, workers: int | None = None,
              scheduler=None, progress: bool = False) -> StudyResult:
    """Run a Monte Carlo or grid study.

    Parameters
    ----------
    model : Model
        The nominal model.
    study : Study
        From :func:`torsion.study.file.load_study` (``kind`` ``"monte_carlo"`` or
        ``"grid"``).
    output : str or pathlib.Path, optional
        The CSV written as cases finish; if it holds rows of this study, they are kept
        and the rest run (resume).
    workers : int, optional
        Local processes (default: every core; 1 runs in this process).  Ignored with
        ``scheduler``.
    scheduler : str or distributed.Client, optional
        A Dask scheduler address (``"tcp://host:port"``) or client: run the cases on
        that cluster.
    progress : bool, optional
        Show a progress bar (tqdm) on stderr.

    Returns
    -------
    StudyResult

    Raises
    ------
    ModelError
        For a path, mode, station or element the model does not have (checked on the
        nominal model before any case runs), or an output file of another table.
    TorsionError
        Without the ``distributed`` package when ``scheduler`` is given.
    """
    from ..analysis.pipeline import Analysis
    from .outputs import check_outputs
    from .sampling import resolve

    if study.kind not in ("monte_carlo", "grid"):
        raise TorsionError(f"{study.source}: kind {study.kind!r}: run it with "
                           "torsion.study.optimise.optimise")
    t0 = time.perf_counter()
    resolved = resolve(study, model)
    notes = check_outputs(Analysis(model), study.outputs)
    columns = study.columns
    n = int(study.cases)
    done: dict = {}
    path = Path(output) if output is not None else None
    if path is not None and path.exists():
        done = _read_existing(path, columns, study, resolved)
    todo = [i for i in range(n) if i not in done]
    fh = None
    if path is not None:
        if path.parent and not path.parent.exists():
            path.parent.mkdir(parents=True, exist_ok=True)
        with path.open("w", encoding="utf-8", newline="") as f0:
            # keep the complete rows, drop a row cut short
            f0.write(",".join(columns) + "\n")
            f0.writelines(line + "\n" for line in done.values())
        fh = path.open("a", encoding="utf-8", newline="")
    lines = dict(done)
    failures = []

    def take(rows):
        for row in rows:
            text = _row_text(row)
            lines[int(row[0])] = text
            if row[3] is not None:
                failures.append((int(row[0]), row[3]))
            if fh is not None:
                fh.write(text + "\n")
        if fh is not None:
            fh.flush()
        bar.update(len(rows))

    from tqdm import tqdm

    bar = tqdm(total=n, initial=len(done), disable=not progress, unit="case",
               file=sys.stderr, desc=study.name[:30], dynamic_ncols=True)
    try:
        if scheduler is not None:
            where = _run_dask(model, study, resolved, todo, scheduler, take)
        else:
            w = default_workers() if workers is None else max(1, int(workers))
            w = min(w, max(1, len(todo)))
            where = f"local, {w} worker{'s' if w > 1 else ''}"
            if w == 1:
                for chunk in _chunks(todo, 1):
                    take(run_chunk(model, study, resolved, chunk))
            else:
                _run_local(model, study, resolved, todo, w, take)
    finally:
        bar.close()
        if fh is not None:
            fh.close()
    order = sorted(lines)
    if path is not None:  # the finished table, sorted by case
        tmp = path.with_name(path.name + ".tmp")
        with tmp.open("w", encoding="utf-8", newline="") as f1:
            f1.write(",".join(columns) + "\n")
            f1.writelines(lines[i] + "\n" for i in order)
        os.replace(tmp, path)
    table = _parse_rows([lines[i] for i in order], len(columns))
    return StudyResult(study, columns, table, tuple(sorted(failures)), len(done),
                       time.perf_counter() - t0, where, notes)


def _run_local(model, study, resolved, todo, workers, take) -> None:
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    chunks = _chunks(todo, workers)
    with ProcessPoolExecutor(max_workers=workers, initializer=_init_worker,
                             initargs=(model, study, resolved)) as pool:
        pending = set()
        it = iter(chunks)
        # a bounded number of chunks in flight: results come back as they finish
        for chunk in it:
            pending.add(pool.submit(_worker_chunk, chunk))
            if len(pending) >= 2 * workers:
                break
        while pending:
            finished, pending = wait(pending, return_when=FIRST_COMPLETED)
            for f in finished:
                take(f.result())
                nxt = next(it, None)
                if nxt is not None:
                    pending.add(pool.submit(_worker_chunk, nxt))


def dask_client(scheduler):
    """A Dask client for ``scheduler`` (an address or a client).

    Parameters
    ----------
    scheduler : str or distributed.Client
        ``"tcp://host:port"`` or a client.

    Returns
    -------
    (distributed.Client, bool)
        The client and whether it was made here (and is to be closed).

    Raises
    ------
    TorsionError
        If the ``distributed`` package is not installed, or the scheduler cannot be
        reached.
    """
    try:
        import distributed
    except ImportError:
        raise TorsionError("--scheduler needs the 'distributed' package (Dask): pip "
                           "install 'torsion[cluster]' or pip install distributed") from None
    if isinstance(scheduler, distributed.Client):
        return scheduler, False
    try:
        return distributed.Client(str(scheduler), timeout="20s"), True
    except (OSError, TimeoutError) as exc:
        raise TorsionError(f"--scheduler {scheduler}: cannot reach the Dask scheduler "
                           f"({type(exc).__name__}: {exc})") from None


def _run_dask(model, study, resolved, todo, scheduler, take) -> str:
    client, own = dask_client(scheduler)
    from distributed import as_completed

    try:
        nthreads = sum(client.nthreads().values()) or 1
        mf = client.scatter(model, broadcast=True)
        futures = [client.submit(run_chunk, mf, study, resolved, chunk, pure=False)
                   for chunk in _chunks(todo, nthreads)]
        for fut in as_completed(futures):
            take(fut.result())
        return f"dask {client.scheduler.address}, {nthreads} worker thread(s)"
    finally:
        if own:
            client.close()
