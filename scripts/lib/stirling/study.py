"""Parameter studies through the FMU with fmpy, serially or on Dask (dask.distributed).

A point is a dict of start-value overrides on a preset. Evaluating it is one fmpy simulation at
constant inputs over `revolutions` shaft revolutions with `steps_per_revolution` communication
steps each, reading the `cycle.*` outputs at the end: the averages over the last completed
revolution. The FMU integrates internally at `substeps` points a revolution on a fixed crank-angle
grid, so one communication step a revolution gives the same averages as 360 (to round-off), and at
constant inputs the second revolution equals the steady cycle.

    with Runner() as runner:                       # LocalCluster: 2 worker processes
        rows = runner.evaluate(points("omega", [{"T_cold": t} for t in (60, 70, 80)]),
                               ["cycle.net_cooling_power", "cycle.input_power"])

The FMU package travels to the workers as bytes (scattered once per worker), so an existing
cluster on other machines works too; each worker process extracts it once and keeps one FMU
instance per thread, reset (fmi2Reset) between points, with every start value set again.
"""

from __future__ import annotations

import atexit
import hashlib
import logging
import math
import re
import shutil
import tempfile
import threading
import time
import zipfile
from dataclasses import dataclass
from pathlib import Path

from . import cli, description, paths

fmpy = cli.lazy("fmpy")
np = cli.lazy("numpy")
fmu_module = cli.lazy("stirling.fmu")

DEFAULT_OUTPUTS = ["cycle.net_cooling_power", "cycle.input_power", "cycle.COP"]


# --- the FMU as shipped to the workers --------------------------------------------------------

@dataclass(frozen=True)
class Package:
    """The bytes of an .fmu and their SHA-256 (the workers' cache key)."""
    sha256: str
    data: bytes

    @classmethod
    def load(cls, path: Path = paths.FMU_PATH) -> "Package":
        data = Path(path).read_bytes()
        return cls(hashlib.sha256(data).hexdigest(), data)

    def __repr__(self) -> str:  # keeps dask's task reprs short
        return f"Package({self.sha256[:12]}, {len(self.data)} bytes)"


class _Extracted:
    """One extracted package in this process, with one FMU instance per thread."""

    def __init__(self, package: Package):
        self.dir = tempfile.mkdtemp(prefix=f"stirling-fmu-{package.sha256[:8]}-")
        atexit.register(shutil.rmtree, self.dir, True)
        archive = Path(self.dir) / "model.fmu"
        archive.write_bytes(package.data)
        self.unzipdir = fmpy.extract(str(archive), unzipdir=str(Path(self.dir) / "unzipped"))
        # fmpy's own object only for fmpy's instantiate_fmu and simulate_fmu, which require it;
        # the facts come from the project's reader
        self.md = fmpy.read_model_description(self.unzipdir, validate=False)
        self.speed_start = float(description.read(archive).variable("speed").start)
        self.local = threading.local()

    def instance(self):
        inst = getattr(self.local, "instance", None)
        if inst is None:
            inst = fmu_module.instantiate(self.unzipdir, self.md, _log_message, "study")
            self.local.instance = inst
        return inst

    def discard_instance(self):
        inst = getattr(self.local, "instance", None)
        self.local.instance = None
        if inst is not None:
            try:
                inst.freeInstance()
            except Exception:  # noqa: BLE001 - the instance is gone either way
                pass


_extracted: dict[str, _Extracted] = {}
_lock = threading.Lock()
_messages = threading.local()


def _log_message(env, name, status, category, message):
    """fmpy's logger proxy calls this on the thread of the FMI call: notices and errors."""
    if status >= 2 or cli.is_notice(status, category):
        text = message.decode(errors="replace") if isinstance(message, bytes) else str(message)
        getattr(_messages, "list", []).append(text)


def _get(package: Package) -> _Extracted:
    with _lock:
        if package.sha256 not in _extracted:
            _extracted[package.sha256] = _Extracted(package)
        return _extracted[package.sha256]


# --- one point ---------------------------------------------------------------------------------

def evaluate_point(package: Package, values: dict, outputs: list[str], revolutions: int = 2,
                   steps_per_revolution: int = 1) -> dict:
    """One fmpy simulation of the FMU at the start values `values` (fmpy form, enumerations as
    integers): the outputs at the end, as floats, and "notices" (the FMU's notices) or
    "error" (why the FMU refused the point; the outputs are then NaN)."""
    ex = _get(package)
    speed = float(values.get("speed", ex.speed_start))
    # at rest the cycle outputs are the parasitic rates: one step of 1 s
    period = 2.0 * math.pi / speed if speed > 0 else 1.0
    revs = revolutions if speed > 0 else 1
    step = period / steps_per_revolution
    _messages.list = []
    inst = ex.instance()
    row: dict = {}
    try:
        result = fmpy.simulate_fmu(
            ex.unzipdir, validate=False, start_time=0.0, stop_time=revs * period,
            step_size=step, output_interval=step, start_values=values, output=outputs,
            model_description=ex.md, fmu_instance=inst,
        )
        last = result[-1]
        row = {name: float(last[name]) for name in outputs}
        inst.reset()
    except Exception as e:  # noqa: BLE001 - a refused point is a result, not a crash
        row = {name: math.nan for name in outputs}
        messages = [m for m in _messages.list if m]
        row["error"] = "; ".join(messages) or f"{type(e).__name__}: {e}"
        ex.discard_instance()
    if _messages.list and "error" not in row:
        row["notices"] = tuple(dict.fromkeys(_messages.list))
    _messages.list = []
    return row


def evaluate_batch(package: Package, batch: list[tuple[int, dict]], outputs: list[str],
                   revolutions: int = 2, steps_per_revolution: int = 1) -> list[tuple[int, dict]]:
    """evaluate_point over (index, values) pairs: the unit of work a Dask task runs."""
    return [(i, evaluate_point(package, values, outputs, revolutions, steps_per_revolution))
            for i, values in batch]


# --- points ------------------------------------------------------------------------------------

def points(preset: str, overrides: list[dict], fixed: dict | None = None,
           fmu_path: Path = paths.FMU_PATH) -> list[dict]:
    """The full start values (fmpy form) of each point: the preset, then `fixed`, then the
    point's overrides (enumerations may be given by item name)."""
    return [fmu_module.start_values(preset, {**(fixed or {}), **o}, fmu_path) for o in overrides]


def grid(**axes) -> list[dict]:
    """Every combination of the axes' values (the first axis varies slowest)."""
    out = [{}]
    for name, values in axes.items():
        out = [{**o, name: v} for o in out for v in values]
    return out


def refined_grid(lo: float, hi: float, n: int, fine_lo: float, fine_hi: float, n_fine: int) -> np.ndarray:
    """n points evenly over [lo, hi] merged with n_fine evenly over [fine_lo, fine_hi]."""
    return np.unique(np.round(np.concatenate([np.linspace(lo, hi, n), np.linspace(fine_lo, fine_hi, n_fine)]), 12))


# --- running them ------------------------------------------------------------------------------

# A LocalCluster of 2 worker processes takes this long to start, receive the FMU and run its first
# point and close again (measured on the project's 2-core machine under load: 1.4-2.4 s, against 0.05-0.1 s
# for the same 119 points serially, 0.4-0.9 ms a point). The serial
# engine pays no start-up, so the cluster only pays when it saves more than this.
LOCAL_CLUSTER_STARTUP_S = 2.0
ENGINES = ("auto", "serial", "local")


def engine_arguments(parser) -> None:
    """--engine, --serial, --workers and --scheduler of the study verbs."""
    parser.add_argument("--engine", choices=ENGINES, default="auto",
                        help="auto (default): serial in this process unless a local Dask cluster saves more "
                             "than its start-up; serial; local (a LocalCluster)")
    parser.add_argument("--serial", action="store_true", help="the same as --engine serial")
    parser.add_argument("--workers", type=int, default=2, help="local cluster worker processes (default 2)")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="an existing Dask cluster (e.g. tcp://host:8786): always used when given")


def engine_of(args) -> str:
    if args.workers < 1:
        from .errors import UserError

        raise UserError("--workers must be at least 1")
    return "serial" if args.serial else args.engine


def upload_code(client) -> None:
    """Remote workers import this package (stirling) from a zip sent by the client."""
    src = Path(__file__).resolve().parent
    tmp = Path(tempfile.mkdtemp(prefix="stirling-code-"))
    archive = tmp / "stirling_code.zip"
    with zipfile.ZipFile(archive, "w") as z:
        for f in sorted(src.glob("*.py")):
            z.write(f, f"stirling/{f.name}")
    try:
        client.upload_file(str(archive))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


class Runner:
    """Evaluates points serially in this process, on a new LocalCluster of `workers` processes with
    one thread each, or on an existing cluster (`scheduler` address, e.g. tcp://10.0.0.5:8786; its
    workers need fmpy and numpy; always used when given).

    engine "auto" (default) starts serially and times the points; it moves the rest to a local
    cluster only when (points left) x (cost of a point) x (1 - 1/workers), the time the cluster
    would save, exceeds LOCAL_CLUSTER_STARTUP_S."""

    def __init__(self, scheduler: str | None = None, workers: int = 2, engine: str = "auto",
                 fmu_path: Path = paths.FMU_PATH, dashboard: bool = False,
                 revolutions: int = 2, steps_per_revolution: int = 1, points: int | None = None):
        if engine not in ENGINES:
            raise ValueError(f"engine {engine!r} is not one of {ENGINES}")
        self.scheduler, self.workers, self.engine = scheduler, workers, engine
        self.fmu_path, self.dashboard = Path(fmu_path), dashboard
        self.revolutions, self.steps_per_revolution = revolutions, steps_per_revolution
        self.package = Package.load(self.fmu_path)
        self.client = self.cluster = self._package_future = None
        self.decision = ""
        self.timings: dict[str, float] = {}

    @property
    def serial(self) -> bool:
        return self.client is None

    def __enter__(self) -> "Runner":
        if self.scheduler:
            self._connect()
        elif self.engine == "local":
            self._start_local()
        return self

    def _connect(self) -> None:
        from dask.distributed import Client

        t0 = time.perf_counter()
        self.client = Client(self.scheduler)
        self._upload_code()
        self._package_future = self.client.scatter(self.package, broadcast=True)
        self.timings["cluster_start_s"] = time.perf_counter() - t0

    def _start_local(self) -> None:
        from dask.distributed import Client, LocalCluster

        t0 = time.perf_counter()
        self.cluster = LocalCluster(
            n_workers=self.workers, threads_per_worker=1, processes=True,
            dashboard_address=":8787" if self.dashboard else None,
            silence_logs=logging.ERROR,
        )
        self.client = Client(self.cluster)
        self._package_future = self.client.scatter(self.package, broadcast=True)
        self.timings["cluster_start_s"] = time.perf_counter() - t0

    def __exit__(self, *exc) -> None:
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()

    @property
    def description(self) -> str:
        if self.scheduler:
            n = len(self.client.scheduler_info().get("workers", {}))
            return f"on the Dask cluster at {self.scheduler} ({n} workers)"
        if self.cluster is not None:
            return f"on a local Dask cluster of {self.workers} worker processes" + (
                f" ({self.decision})" if self.decision else "")
        return "serially in this process" + (f" ({self.decision})" if self.decision else "")

    @property
    def dashboard_link(self) -> str | None:
        return None if self.client is None or not (self.dashboard or self.scheduler) else self.client.dashboard_link

    def _upload_code(self) -> None:
        upload_code(self.client)

    def evaluate(self, values: list[dict], outputs: list[str] | None = None, progress: bool | None = None,
                 desc: str = "points") -> list[dict]:
        """The rows of `values` (full start values, see points()), in order. progress: a tqdm bar
        (None: only on a terminal and for more than 50 points)."""
        from tqdm import tqdm

        outputs = list(outputs or DEFAULT_OUTPUTS)
        n = len(values)
        # True: always; None: on a terminal for more than 50 points; False: never
        disable = {True: False, False: True}.get(progress, None if n > 50 else True)
        rows: list[dict | None] = [None] * n
        indexed = list(enumerate(values))
        t0 = time.perf_counter()
        with tqdm(total=n, desc=desc, unit="pt", disable=disable, leave=False) as bar:
            done = 0
            if self.client is None:
                # serially; "auto" times the points and may hand the rest to a local cluster
                probe = n if self.engine != "auto" else min(n, 8)
                costs = []
                for i, v in indexed[:probe]:
                    started = time.perf_counter()
                    rows[i] = evaluate_point(self.package, v, outputs, self.revolutions, self.steps_per_revolution)
                    costs.append(time.perf_counter() - started)
                    bar.update(1)
                done = probe
                # the first point extracts the FMU; the least of the others is robust to a busy machine
                cost = min(costs[1:] or costs)
                if done < n:
                    saved = (n - done) * cost * (1 - 1 / self.workers)
                    if saved > LOCAL_CLUSTER_STARTUP_S:
                        self.decision = (f"{n - done} points x {cost * 1e3:.1f} ms would save {saved:.1f} s > "
                                         f"{LOCAL_CLUSTER_STARTUP_S:.1f} s of start-up")
                        self._start_local()
                    else:
                        self.decision = (f"{n} points x {cost * 1e3:.1f} ms: a local cluster would save "
                                         f"{saved:.1f} s, less than its {LOCAL_CLUSTER_STARTUP_S:.1f} s start-up")
                        for i, v in indexed[done:]:
                            rows[i] = evaluate_point(self.package, v, outputs, self.revolutions,
                                                     self.steps_per_revolution)
                            bar.update(1)
                        done = n
            if done < n:
                from dask.distributed import as_completed

                rest = indexed[done:]
                slots = max(1, sum(self.client.nthreads().values()))
                size = max(1, min(25, math.ceil(len(rest) / (8 * slots))))
                futures = [
                    self.client.submit(evaluate_batch, self._package_future, rest[k:k + size], outputs,
                                       self.revolutions, self.steps_per_revolution, pure=False)
                    for k in range(0, len(rest), size)
                ]
                for future in as_completed(futures):
                    batch = future.result()
                    for i, row in batch:
                        rows[i] = row
                    bar.update(len(batch))
        self.timings["evaluate_s"] = self.timings.get("evaluate_s", 0.0) + time.perf_counter() - t0
        return rows


def notices_summary(rows: list[dict]) -> list[tuple[str, int, str]]:
    """The FMU's notices over the rows, grouped with their numbers masked: (pattern, count, first
    message)."""
    groups: dict[str, list] = {}
    for r in rows:
        for m in r.get("notices", ()):
            key = re.sub(r"[-+]?\d+(\.\d+)?(e[-+]?\d+)?", "#", m)
            groups.setdefault(key, [0, m])[0] += 1
    return [(k, v[0], v[1]) for k, v in groups.items()]


# --- optima ------------------------------------------------------------------------------------

def extremum(x, y, kind: str = "max") -> dict:
    """The extremum of sampled y(x), refined by the parabola through the best sample and its two
    neighbours: {"x", "y", "best_sample_x", "at_edge"}. At an edge of the range the best sample."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(y)
    x, y = x[ok], y[ok]
    order = np.argsort(x)
    x, y = x[order], y[order]
    i = int(np.argmax(y) if kind == "max" else np.argmin(y))
    out = {"best_sample_x": float(x[i]), "at_edge": i in (0, len(x) - 1)}
    if out["at_edge"]:
        out.update(x=float(x[i]), y=float(y[i]))
        return out
    a, b, c = np.polyfit(x[i - 1:i + 2], y[i - 1:i + 2], 2)
    if a == 0 or (kind == "max") != (a < 0):
        out.update(x=float(x[i]), y=float(y[i]))
        return out
    xv = -b / (2 * a)
    out.update(x=float(xv), y=float(np.polyval([a, b, c], xv)))
    return out
