"""Shared helpers for the urdfkit benchmarks: timing, peer imports, tables, environment.

Every benchmark runs the tools it can import and reports the others as
"not installed", so a script never fails because a peer is missing.
"""

from __future__ import annotations

import contextlib
import gc
import importlib
import importlib.metadata
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from types import ModuleType

NOT_INSTALLED = "not installed"


def peer(module: str) -> ModuleType | None:
    """Import ``module`` and return it, or None when it is missing or fails to import."""
    try:
        with silenced():
            return importlib.import_module(module)
    except Exception:
        return None


def version(dist: str) -> str:
    """Installed version of the distribution ``dist``, or "not installed"."""
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return NOT_INSTALLED


@contextlib.contextmanager
def silenced() -> Iterator[None]:
    """Silence stdout and stderr at the file-descriptor level (peers that print from C
    or on every parse), restoring both afterwards."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        with open(os.devnull, "w") as sink, contextlib.redirect_stdout(sink), \
                contextlib.redirect_stderr(sink):
            yield
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        os.close(saved[0])
        os.close(saved[1])
        os.close(devnull)


def measure(fn: Callable[[], object], *, repeats: int = 7, min_sample: float = 0.05,
            budget: float = 10.0) -> float:
    """Median wall time of one call of ``fn``, in seconds (see :func:`measure_many`)."""
    t = measure_many({"fn": fn}, repeats=repeats, min_sample=min_sample, budget=budget)["fn"]
    if isinstance(t, str):
        raise RuntimeError(t)
    return t


def _calibrate(fn: Callable[[], object], min_sample: float) -> tuple[int, float]:
    """(calls per sample, seconds per call) after one warm-up call."""
    t0 = time.perf_counter()
    fn()
    per = time.perf_counter() - t0
    number = max(1, int(min_sample / max(per, 1e-9)))
    if number > 1:  # calibrate again on warm runs
        k = min(number, 1000)
        t0 = time.perf_counter()
        for _ in range(k):
            fn()
        per = (time.perf_counter() - t0) / k
        number = max(1, int(min_sample / max(per, 1e-9)))
    return number, per


def measure_many(fns: dict[str, Callable[[], object]], *, repeats: int = 7,
                 min_sample: float = 0.05, budget: float = 10.0,
                 warm_each: bool = False) -> dict[str, float | str]:
    """Median wall time of one call of each function, in seconds, or its error text.

    After a warm-up call, calls are grouped into samples of at least
    ``min_sample`` seconds (like :mod:`timeit`, with the garbage collector off
    inside a sample).  The samples of the different functions are interleaved,
    one of each per round, so a change in the machine's load hits all of them
    alike; the result is the median over the rounds of the time per call.
    There are ``repeats`` rounds, fewer (at least 3) when the slowest sample
    would make a function's share exceed ``budget`` seconds.

    With ``warm_each``, every sample is preceded by one untimed call of the same
    function, so that a sample measures the steady state even when the other
    functions ran in between (large outputs: the allocator's memory is mapped
    again, which on a virtual machine can cost more than the call itself).
    """
    out: dict[str, float | str] = {}
    plan: dict[str, tuple[Callable[[], object], int]] = {}
    longest = 0.0
    for key, fn in fns.items():
        try:
            number, per = _calibrate(fn, min_sample)
        except Exception as err:
            out[key] = short_error(err)
            continue
        plan[key] = (fn, number)
        longest = max(longest, number * per)
    rounds = max(3, min(repeats, int(budget / max(longest, 1e-9))))
    samples: dict[str, list[float]] = {k: [] for k in plan}
    enabled = gc.isenabled()
    try:
        for _ in range(rounds):
            for key, (fn, number) in plan.items():
                if key in out:
                    continue
                try:
                    if warm_each:
                        fn()
                    gc.collect()
                    gc.disable()
                    t0 = time.perf_counter()
                    for _ in range(number):
                        fn()
                    samples[key].append((time.perf_counter() - t0) / number)
                except Exception as err:
                    out[key] = short_error(err)
                finally:
                    if enabled:
                        gc.enable()
    finally:
        if enabled:
            gc.enable()
    for key, vals in samples.items():
        if key not in out:
            out[key] = statistics.median(vals)
    return {k: out[k] for k in fns if k in out}


def table(headers: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A Markdown pipe table, padded so it also reads well in a terminal."""
    cols = [list(map(str, col)) for col in zip(headers, *rows, strict=True)]
    widths = [max(len(c) for c in col) for col in cols]

    def line(cells: Sequence[str]) -> str:
        return "| " + " | ".join(str(c).ljust(w) for c, w in zip(cells, widths, strict=True)) + " |"

    out = [line(headers), "|" + "|".join("-" * (w + 2) for w in widths) + "|"]
    out += [line(r) for r in rows]
    return "\n".join(out)


def example_robot_data_file(name: str) -> Path | None:
    """Path of the example-robot-data URDF whose file name is ``name``, or None."""
    try:
        files = importlib.metadata.distribution("example-robot-data").files or []
    except importlib.metadata.PackageNotFoundError:
        return None
    for f in files:
        if str(f).endswith("/" + name):
            return Path(str(f.locate()))
    return None


def example_robot_data_root() -> Path | None:
    """The ``share/example-robot-data`` folder (the target of ``package://example-robot-data``)."""
    p = example_robot_data_file("panda.urdf")
    if p is None:
        return None
    for parent in p.parents:
        if parent.name == "example-robot-data":
            return parent
    return None


def environment(dists: Sequence[str]) -> str:
    """A few lines on the machine and the tool versions, with a warning when an
    OpenBLAS override that slows numpy is set."""
    lines = [
        f"python {platform.python_version()} on {platform.machine()}, "
        f"{os.cpu_count()} cores; " + ", ".join(f"{d} {version(d)}" for d in dists),
    ]
    if hasattr(os, "getloadavg"):
        load = os.getloadavg()
        lines.append(f"load average at start: {load[0]:.2f} (1 min), {load[1]:.2f} (5 min); "
                     "other work on the cores inflates the times")
    forced = {k: os.environ[k] for k in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE")
              if k in os.environ}
    if forced:
        lines.append(
            "WARNING: " + " ".join(f"{k}={v}" for k, v in forced.items())
            + " is set: it forces an older OpenBLAS kernel and can slow numpy; "
              "the numbers below include that effect.")
    tp = peer("threadpoolctl")
    if tp is not None:
        info = [f"{d.get('internal_api')} {d.get('version')} {d.get('architecture')} "
                f"threads={d.get('num_threads')}" for d in tp.threadpool_info()
                if d.get("user_api") == "blas"]
        if info:
            lines.append("BLAS: " + "; ".join(info))
    return "\n".join(lines)


def fmt_ms(seconds: float) -> str:
    """Seconds as milliseconds with 3 significant digits."""
    return f"{seconds * 1e3:.3g}"


def fmt_us(seconds: float) -> str:
    """Seconds as microseconds with 3 significant digits."""
    return f"{seconds * 1e6:.3g}"


def fmt_rate(per_second: float) -> str:
    """A throughput in configurations per second (k / M suffixes)."""
    if per_second >= 1e6:
        return f"{per_second / 1e6:.3g} M"
    if per_second >= 1e3:
        return f"{per_second / 1e3:.3g} k"
    return f"{per_second:.3g}"


def short_error(err: BaseException) -> str:
    """A one-line description of a peer failure for a table cell."""
    text = str(err).strip().splitlines()
    msg = text[0] if text else ""
    if len(msg) > 60:
        msg = msg[:57] + "..."
    return f"failed: {type(err).__name__}" + (f" ({msg})" if msg else "")


def exit_now(code: int = 0) -> None:
    """Flush and leave without running interpreter teardown (some peers print
    reference-leak reports from C extensions at exit)."""
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)

