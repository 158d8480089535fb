"""The Rust batch evaluator (src/bin/evaluate.rs) as a Python callable: rows of design values in,
the steady cycle's outputs and notice flags out, in batches over a pipe to one long-lived process
(about 30 µs a point on one core, against about 180 µs through fmpy's instantiate-and-step), or
spread over the workers of a Dask cluster, each of which runs its own process.

    spec = Spec("omega", [], ["displacer.gap", "phase_shift"], ["cycle.COP"])
    with Evaluator(spec) as f:
        y, flags = f(np.array([[150e-6, 1.5], [160e-6, 1.6]]))
"""

from __future__ import annotations

import os
import stat
import struct
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import UserError
from .paths import TARGET

# Row flags (src/calibration/batch.rs)
REFUSED, OUTSIDE_CORRELATION, OTHER_REGIME = 1, 2, 4
EXPLAIN = 2**64 - 1


def binary_path() -> Path:
    """The evaluator the verb built (cargo build --release --features calibration --bin evaluate)."""
    return Path(os.environ.get("STIRLING_EVALUATOR") or TARGET / "release" / "evaluate")


@dataclass(frozen=True)
class Spec:
    """What the evaluator evaluates: a preset (built-in name or .ssv path), `NAME=VALUE` settings
    in SI (items by name), the varied columns (`NAME`, or `NAME=A|B` for a choice of items whose
    row value is the index) and the outputs (cycle.* names)."""
    preset: str
    set: tuple[str, ...]
    vary: tuple[str, ...]
    outputs: tuple[str, ...]
    preset_text: str | None = field(default=None, compare=False)  # an .ssv's text, for remote workers

    def arguments(self, preset: str | None = None) -> list[str]:
        args = ["--preset", preset or self.preset]
        for s in self.set:
            args += ["--set", s]
        return args + ["--vary", ",".join(self.vary), "--outputs", ",".join(self.outputs)]


class Evaluator:
    """One evaluator process. `f(rows)` -> (outputs (n, M), flags (n,) as int)."""

    def __init__(self, spec: Spec, binary: Path | None = None, threads: int | None = None,
                 preset: str | None = None):
        self.spec = spec
        self.binary = Path(binary or binary_path())
        if not self.binary.exists():
            raise UserError(f"{self.binary} does not exist: build it with cargo build --release "
                            f"--features calibration --bin evaluate (scripts/optimize does)")
        command = [str(self.binary), *spec.arguments(preset)]
        if threads:
            command += ["--threads", str(threads)]
        self.process = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                        stderr=subprocess.PIPE)
        line = self.process.stdout.readline().decode()
        if not line.startswith("ready "):
            error = self.process.stderr.read().decode().strip()
            self.process.wait()
            raise UserError(error.removeprefix("evaluate: ") or f"the evaluator exited ({self.process.returncode})")
        self.k, self.m = map(int, line.split()[1:])
        self.evaluations = 0

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self) -> None:
        if self.process.poll() is None:
            self.process.stdin.close()
            self.process.wait()

    def _read(self, n: int) -> bytes:
        data = self.process.stdout.read(n)
        if len(data) != n:
            raise RuntimeError(f"the evaluator stopped: {self.process.stderr.read().decode().strip()}")
        return data

    def __call__(self, rows) -> tuple[np.ndarray, np.ndarray]:
        rows = np.ascontiguousarray(np.atleast_2d(np.asarray(rows, dtype="<f8")))
        n = rows.shape[0]
        if n == 0:
            return np.empty((0, self.m)), np.empty(0, dtype=int)
        if rows.shape[1] != self.k:
            raise ValueError(f"rows of {rows.shape[1]} values for {self.k} varied")
        self.process.stdin.write(struct.pack("<Q", n) + rows.tobytes())
        self.process.stdin.flush()
        out = np.frombuffer(self._read(8 * n * (self.m + 1)), dtype="<f8").reshape(n, self.m + 1)
        self.evaluations += n
        return out[:, :self.m].copy(), out[:, self.m].astype(int)

    def cpu_seconds(self) -> float:
        """The evaluator process's CPU time so far, user + system (Linux's /proc; NaN elsewhere)."""
        try:
            fields = Path(f"/proc/{self.process.pid}/stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            return float("nan")
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")

    def explain(self, row) -> list[str]:
        """Why the model refuses `row`, or the notices it raises (one a line)."""
        row = np.asarray(row, dtype="<f8").reshape(self.k)
        self.process.stdin.write(struct.pack("<Q", EXPLAIN) + row.tobytes())
        self.process.stdin.flush()
        (length,) = struct.unpack("<Q", self._read(8))
        text = self._read(length).decode()
        return [line for line in text.splitlines() if line]

    def write_preset(self, row, path: Path, name: str, description: str) -> None:
        """The base preset with `row`'s values, as an .ssv (the Rust writer, src/calibration/ssv.rs)."""
        command = [str(self.binary), *self.spec.arguments(), "--write-preset", str(path),
                   "--at", ",".join(repr(float(x)) for x in row), "--name", name, "--description", description]
        r = subprocess.run(command, capture_output=True, text=True)
        if r.returncode != 0:
            raise UserError(r.stderr.strip().removeprefix("evaluate: "))


# --- on a Dask cluster -------------------------------------------------------------------------

_worker_evaluators: dict = {}


def _worker_evaluator(binary: bytes, spec: Spec) -> Evaluator:
    """The evaluator process of this Dask worker for `spec`, started once (the binary and a
    preset file written to a temporary folder: the worker may be another machine)."""
    key = (hash(binary), spec, spec.preset_text)
    if key not in _worker_evaluators:
        from dask.distributed import get_worker

        folder = Path(tempfile.mkdtemp(prefix="stirling-evaluate-"))
        path = folder / "evaluate"
        path.write_bytes(binary)
        path.chmod(path.stat().st_mode | stat.S_IEXEC)
        preset = None
        if spec.preset_text is not None:
            preset = str(folder / "preset.ssv")
            Path(preset).write_text(spec.preset_text)
        threads = get_worker().state.nthreads
        _worker_evaluators[key] = Evaluator(spec, path, threads=threads, preset=preset)
    return _worker_evaluators[key]


def _evaluate_on_worker(binary: bytes, spec: Spec, rows: np.ndarray):
    return _worker_evaluator(binary, spec)(rows)


class DaskEvaluator:
    """The same callable on a Dask cluster: each call splits the rows into one chunk per worker
    thread (at least `chunk` rows each) and gathers the results in order."""

    def __init__(self, client, spec: Spec, binary: Path | None = None, chunk: int = 64):
        self.client, self.spec, self.chunk = client, spec, chunk
        path = Path(binary or binary_path())
        if spec.preset_text is None and Path(spec.preset).is_file():
            spec = Spec(spec.preset, spec.set, spec.vary, spec.outputs, Path(spec.preset).read_text())
            self.spec = spec
        self._binary = client.scatter(path.read_bytes(), broadcast=True)
        self.slots = max(1, sum(client.nthreads().values()))
        self.evaluations = 0
        self.m = len(spec.outputs)

    def __call__(self, rows) -> tuple[np.ndarray, np.ndarray]:
        rows = np.atleast_2d(np.asarray(rows, dtype=float))
        n = rows.shape[0]
        parts = max(1, min(self.slots * 2, -(-n // self.chunk)))
        futures = [self.client.submit(_evaluate_on_worker, self._binary, self.spec, part, pure=False)
                   for part in np.array_split(rows, parts) if len(part)]
        results = self.client.gather(futures)
        self.evaluations += n
        return (np.concatenate([y for y, _ in results]) if results else np.empty((0, self.m)),
                np.concatenate([f for _, f in results]) if results else np.empty(0, dtype=int))

