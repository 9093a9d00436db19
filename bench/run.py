"""torsion against openTorsion and against the bare numerical kernel.

Usage::

    python bench/run.py [--quick] [--json FILE] [--markdown FILE] [--jobs a,b]
                        [--peer-python PATH] [--max-size N] [--reps N] [--budget S]
    python bench/run.py --from-json FILE --markdown FILE   # re-render the tables only

For every job (bench/jobs.py) and size, the three implementations -- torsion, the peer
openTorsion 0.3.2, and the bare kernel on the same matrices -- each run in a fresh
process (bench/worker.py).  Each computes the answer once (the warm-up); the answers are
checked against one another to the stated tolerances (jobs.TOLERANCES) *before* any
timing, and a mismatch fails the run (exit code 1, nothing timed for that job and
size).  Then each process times its job: the median of several runs (--reps, fewer if
they would exceed --budget seconds; a run that alone exceeds the budget is timed once,
on the checked run).  Peak memory is each process's peak resident set size
(``ru_maxrss`` of that child from ``os.wait4``), i.e. interpreter + libraries + model +
job; the memory of a bare interpreter with the same imports is given as the baseline.

``--quick``: sizes 10 and 100, one repetition, single-threaded BLAS, no timing claims --
the CI smoke test.
It runs with or without openTorsion installed (the peer side is then skipped, with the
reason).  ``--markdown FILE`` rewrites the generated part of FILE (between the
``<!-- BEGIN GENERATED -->`` / ``<!-- END GENERATED -->`` markers; the prose around them
is kept).  The benchmark command of docs/benchmarks.md unsets OPENBLAS_CORETYPE and
OPENBLAS_L2_SIZE for that command alone (see there); this script changes neither.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import os
import platform
import shlex
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

import jobs  # noqa: E402

IMPLS = ("torsion", "kernel", "fast", "opentorsion")
#: Implementations compared for information only: their differences never fail a run.
INFO = ("fast",)
BEGIN, END = "<!-- BEGIN GENERATED -->", "<!-- END GENERATED -->"


# ------------------------------------------------------------------ processes
THREADS: int | None = None  # --threads: BLAS threads of every worker (None: as is)


def _env() -> dict:
    """The workers' environment: this tree's src/ first on the path; with --threads, the
    BLAS thread count; nothing else changed (OPENBLAS_CORETYPE is left as it is)."""
    env = os.environ.copy()
    if THREADS is not None:
        for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
            env[var] = str(THREADS)
    src = ROOT / "src"
    if (src / "torsion").is_dir():
        env["PYTHONPATH"] = os.pathsep.join([str(src)] + [p for p in
                                            [env.get("PYTHONPATH", "")] if p])
    return env


class Worker:
    """A bench/worker.py process, reaped with os.wait4 for its own peak memory."""

    def __init__(self, python: str, job: str, impl: str, n: int, reps: int, budget: float,
                 outdir: str, profile: bool):
        cmd = [python, str(HERE / "worker.py"), job, impl, str(n), str(reps), str(budget),
               outdir] + (["--profile"] if profile else [])
        self.impl = impl
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True, env=_env())

    def read(self) -> tuple[str, dict]:
        line = self.proc.stdout.readline()
        if not line:
            return "ERROR", {"reason": self._stderr_tail()}
        tag, _, payload = line.partition(" ")
        return tag, json.loads(payload)

    def send(self, word: str) -> None:
        try:
            self.proc.stdin.write(word + "\n")
            self.proc.stdin.flush()
        except BrokenPipeError:
            pass

    def finish(self) -> float:
        """Reap the process; return its peak resident memory in MB."""
        try:
            self.proc.stdin.close()
        except BrokenPipeError:
            pass
        _pid, status, ru = os.wait4(self.proc.pid, 0)
        self.proc.returncode = os.waitstatus_to_exitcode(status)
        return ru.ru_maxrss / 1024.0  # Linux: kB

    def _stderr_tail(self) -> str:
        self.proc.wait()
        err = self.proc.stderr.read().strip().splitlines()
        return " | ".join(err[-3:]) or f"worker exited with {self.proc.returncode}"


def _baseline_rss(python: str, modules: str) -> float | None:
    """Peak memory (MB) of a bare interpreter that imports ``modules``."""
    code = (f"import sys; sys.path.insert(0, {str(HERE)!r}); import {modules}; "
            "from worker import peak_rss_mb; print(peak_rss_mb())")
    out = subprocess.run([python, "-c", code], env=_env(), capture_output=True, text=True)
    try:
        return float(out.stdout.strip())
    except ValueError:
        return None


# ------------------------------------------------------------------ checks
def compare(a: dict, b: dict) -> dict[str, float]:
    """Largest difference of each common answer, in the measure of jobs.TOLERANCES.

    * ``omega``, ``poles``: relative difference per frequency or complex pole (over
      the modes both have);
    * ``shapes_low``: ``1 - MAC`` per mode (sign and scaling free);
    * matrix bands: difference over the largest entry;
    * ``angle`` / ``torque``: ``||a - b|| / ||b||`` per frequency (or speed and order).
    """
    out = {}
    for key in sorted(set(a) & set(b)):
        x, y = np.asarray(a[key]), np.asarray(b[key])
        if key in ("omega", "poles"):  # both rising; a subset solver gives the lowest
            m = min(len(x), len(y))
            x, y = x[:m], y[:m]
        if x.shape != y.shape:
            out[key] = float("inf")
            continue
        if key in ("omega", "poles"):
            d = np.max(np.abs(x - y) / np.abs(y)) if y.size else 0.0
        elif key == "shapes_low":
            num = np.abs(np.sum(x * y, axis=0)) ** 2
            den = np.sum(x * x, axis=0) * np.sum(y * y, axis=0)
            d = np.max(1.0 - num / den) if y.size else 0.0
        elif key in ("angle", "torque"):
            xs, ys = x.reshape(-1, x.shape[-1]), y.reshape(-1, y.shape[-1])
            d = np.max(np.linalg.norm(xs - ys, axis=1) / np.linalg.norm(ys, axis=1))
        else:
            d = np.max(np.abs(x - y)) / max(np.max(np.abs(y)), 1e-300)
        out[key] = float(d)
    return out


# ------------------------------------------------------------------ the run
def run_job(job: str, n: int, args, outdir: str, log) -> dict:
    spec = jobs.JOBS[job]
    row: dict = {"job": job, "n": n, "impl": {}, "checks": [], "ok": True}
    workers: dict[str, Worker] = {}
    answers: dict[str, dict] = {}
    for impl in IMPLS:
        if impl in INFO and impl not in spec["impl"]:
            continue
        if impl not in spec["impl"]:
            reason = (jobs.opentorsion_available(job) if impl == "opentorsion" else None)
            row["impl"][impl] = {"status": "skip", "reason": reason or "not defined"}
            continue
        if impl == "opentorsion" and n > jobs.PEER_MAX:
            row["impl"][impl] = {"status": "skip", "reason": (
                f"openTorsion assembles dense n x n matrices ({8 * n * n / 1e9:.0f} GB "
                f"each at {n:,} stations) and inverts one per frequency")}
            continue
        python = args.peer_python if impl == "opentorsion" else sys.executable
        w = Worker(python, job, impl, n, args.reps, args.budget, outdir,
                   profile=args.profile and impl == "torsion")
        tag, payload = w.read()
        if tag == "ANSWER":
            workers[impl] = w
            answers[impl] = dict(np.load(payload["path"]))
            row["impl"][impl] = {"status": "ok", "first_s": payload["first_s"]}
        else:
            w.finish()
            row["impl"][impl] = {"status": "skip" if tag == "SKIP" else "error",
                                 "reason": payload.get("reason", "")}
            if tag != "SKIP":
                row["ok"] = False
    # --- check before timing
    names = [i for i in IMPLS if i in answers]
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            info = a in INFO or b in INFO
            if info and "torsion" not in (a, b):
                continue
            diffs = compare(answers[a], answers[b])
            for key, d in diffs.items():
                tol = jobs.TOLERANCES[key]
                ok = d <= tol
                row["checks"].append({"pair": f"{a} vs {b}", "quantity": key, "max_diff": d,
                                      "tolerance": tol, "ok": ok, "informational": info})
                if not info:
                    row["ok"] &= ok
    answers.clear()
    # --- time, one process at a time
    for impl, w in workers.items():
        w.send("GO" if row["ok"] else "STOP")
        if row["ok"]:
            tag, payload = w.read()
            if tag == "RESULT":
                row["impl"][impl].update(payload)
            else:
                row["impl"][impl].update(status="error", reason=payload.get("reason", ""))
                row["ok"] = False
        rss = w.finish()
        if not row["impl"][impl].get("peak_rss_mb"):
            row["impl"][impl]["peak_rss_mb"] = rss
    log(_row_text(spec, row))
    return row


def _fmt_s(x) -> str:
    if x is None:
        return "-"
    if x >= 100:
        return f"{x:.0f}"
    if x >= 1:
        return f"{x:.2f}"
    if x >= 1e-3:
        return f"{x * 1e3:.3g} ms"
    return f"{x * 1e6:.3g} us"


def _median(row, impl):
    d = row["impl"].get(impl, {})
    return d.get("median_s") if d.get("status") == "ok" else None


def _row_text(spec, row) -> str:
    t, k, p = (_median(row, i) for i in ("torsion", "kernel", "opentorsion"))
    parts = [f"{row['job']:<17} n={row['n']:<7}", f"torsion {_fmt_s(t):>9}",
             f"kernel {_fmt_s(k):>9}", f"openTorsion {_fmt_s(p):>9}"]
    if t and p:
        r = p / t
        parts.append(f"speed-up {r:,.0f}x" if r >= 10 else f"speed-up {r:.2g}x")
    f = _median(row, "fast")
    if f:
        parts.append(f"(fast kernel {_fmt_s(f)})")
    for impl in IMPLS:
        d = row["impl"].get(impl, {})
        if d.get("status") in ("skip", "error"):
            parts.append(f"[{impl} {d['status']}: {d.get('reason', '')}]")
    bad = [c for c in row["checks"] if not c["ok"] and not c.get("informational")]
    for c in bad:
        parts.append(f"MISMATCH {c['pair']} {c['quantity']}: {c['max_diff']:.3g} > "
                     f"{c['tolerance']:.0e}")
    return "  ".join(parts)


def metadata(args) -> dict:
    import scipy

    def _version(python, mod):
        try:
            out = subprocess.run([python, "-c", f"import importlib.metadata as m; "
                                  f"print(m.version('{mod}'))"], capture_output=True,
                                 text=True, env=_env(), timeout=60)
            return out.stdout.strip() or None
        except (OSError, subprocess.SubprocessError):
            return None

    def _git(*a):
        try:
            return subprocess.run(["git", "-C", str(ROOT), *a], capture_output=True,
                                  text=True, timeout=10).stdout.strip() or None
        except (OSError, subprocess.SubprocessError):
            return None

    cpu = platform.processor()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        mem = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    except (ValueError, OSError):
        mem = None
    sys.path.insert(0, str(ROOT / "src"))
    import torsion

    return {
        "date_utc": _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        "command": "python bench/run.py " + " ".join(shlex.quote(a) for a in sys.argv[1:]),
        "cpu": cpu, "cores": os.cpu_count(), "memory_gb": round(mem, 1) if mem else None,
        "python": platform.python_version(), "numpy": np.__version__,
        "scipy": scipy.__version__, "torsion": torsion.__version__,
        "torsion_commit": _git("rev-parse", "--short", "HEAD"),
        "torsion_dirty": bool(_git("status", "--porcelain", "--untracked-files=no")),
        "opentorsion": _version(args.peer_python, "opentorsion"),
        "peer_python": args.peer_python,
        "OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE"),
        "OPENBLAS_L2_SIZE": os.environ.get("OPENBLAS_L2_SIZE"),
        "quick": args.quick, "reps": args.reps, "budget_s": args.budget,
        "blas_threads": args.threads,
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true",
                    help="small sizes, one repetition, no timing claims (CI smoke test)")
    ap.add_argument("--json", metavar="FILE", help="write every measurement to FILE")
    ap.add_argument("--markdown", metavar="FILE",
                    help="rewrite the generated tables of FILE (docs/benchmarks.md)")
    ap.add_argument("--jobs", default=",".join(jobs.JOBS), help="comma-separated jobs")
    ap.add_argument("--max-size", type=int, default=None, help="skip sizes above this")
    ap.add_argument("--reps", type=int, default=None,
                    help="timed runs after the warm-up (default 5; 1 with --quick)")
    ap.add_argument("--budget", type=float, default=None,
                    help="seconds of timed runs per job, size and implementation "
                         "(default 20; 5 with --quick)")
    ap.add_argument("--peer-python", default=sys.executable,
                    help="interpreter with opentorsion installed (e.g. a venv's python)")
    ap.add_argument("--threads", type=int, default=None,
                    help="BLAS threads in every worker (default: the libraries' default; "
                         "1 with --quick)")
    ap.add_argument("--from-json", metavar="FILE",
                    help="measure nothing: rewrite --markdown from a saved --json result")
    args = ap.parse_args(argv)
    if args.from_json:
        if not args.markdown:
            ap.error("--from-json needs --markdown FILE")
        import report

        report.write(Path(args.markdown), json.loads(Path(args.from_json).read_text()))
        return 0
    args.reps = args.reps if args.reps is not None else (1 if args.quick else 5)
    args.budget = args.budget if args.budget is not None else (5.0 if args.quick else 20.0)
    args.profile = not args.quick
    if args.quick and args.threads is None:
        args.threads = 1  # no timing claims; spinning BLAS threads only slow a busy CI box
    global THREADS
    THREADS = args.threads
    selected = [j.strip() for j in args.jobs.split(",") if j.strip()]
    unknown = [j for j in selected if j not in jobs.JOBS]
    if unknown:
        ap.error(f"unknown job(s) {', '.join(unknown)}; jobs: {', '.join(jobs.JOBS)}")

    meta = metadata(args)
    meta["load_average_start"] = list(os.getloadavg())
    print(f"# torsion {meta['torsion']} ({meta['torsion_commit']}) vs openTorsion "
          f"{meta['opentorsion'] or 'not installed'}; {meta['cpu']}, {meta['cores']} cores"
          + ("; --quick: no timing claims" if args.quick else ""), flush=True)
    meta["baseline_rss_mb"] = {
        "torsion": _baseline_rss(sys.executable, "numpy, scipy.linalg, scipy.sparse, torsion"),
        "kernel": _baseline_rss(sys.executable, "numpy, scipy.linalg, scipy.sparse"),
        "opentorsion": _baseline_rss(args.peer_python, "numpy, scipy.linalg, opentorsion"),
    }
    rows = []
    with tempfile.TemporaryDirectory(prefix="torsion-bench-") as outdir:
        for job in selected:
            spec = jobs.JOBS[job]
            sizes = spec["quick"] if args.quick else spec["sizes"]
            if args.max_size:
                sizes = tuple(s for s in sizes if s <= args.max_size)
            if not sizes:
                rows.append({"job": job, "n": None, "impl": {
                    "torsion": {"status": "skip", "reason": jobs.torsion_available(job)
                                or "no sizes selected"}}, "checks": [], "ok": True})
                print(f"{job:<17} skipped: {rows[-1]['impl']['torsion']['reason']}",
                      flush=True)
                continue
            for n in sizes:
                rows.append(run_job(job, n, args, outdir,
                                    lambda s: print(s, flush=True)))
    blas = next((d["blas"] for r in rows for d in r["impl"].values() if d.get("blas")), None)
    meta["blas"] = blas
    meta["load_average_end"] = list(os.getloadavg())
    result = {"meta": meta, "rows": rows}
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=1))
    if args.markdown:
        import report

        report.write(Path(args.markdown), result)
    failed = [r for r in rows if not r["ok"]]
    for r in failed:
        print(f"FAILED: {r['job']} at {r['n']} stations", file=sys.stderr)
    print(f"# {len(rows)} job sizes, {len(failed)} failed", flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
