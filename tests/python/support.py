"""Shared helpers of the FMU tests: the built FMU, its variables, and a thin driver over fmpy's
low-level FMU2Slave that records every logger message."""

import ctypes
import itertools
import os
import shutil
import tempfile
from pathlib import Path

import fmpy
import stirling
from stirling import description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2Component,
)

ROOT = Path(__file__).resolve().parents[2]
FMU = Path(os.environ.get("STIRLING_FMU", ROOT / "target" / "fmu" / "StirlingCryocooler.fmu"))

OK, WARNING, DISCARD, ERROR, FATAL, PENDING = range(6)

if not FMU.exists():
    raise RuntimeError(f"{FMU} is missing: run scripts/build-fmu (scripts/test does) first")

DECLARED_CATEGORIES = {name for name, _ in description.read(FMU).categories}

# The FMU's description through the project's one reader (stirling.description).
MD = description.read(FMU)
VARS = MD.by_name
REALS = [v for v in MD.variables if v.type == "Real"]
OUTPUTS = [v.name for v in MD.variables if v.causality == "output"]
CYCLE = [n for n in OUTPUTS if n.startswith("cycle.")]
ENUMS = {name: {i.name: i.value for i in items} for name, items in MD.types.items()}

_unzipped = None


def unzip_dir():
    """The FMU extracted once per test process."""
    global _unzipped
    if _unzipped is None:
        _unzipped = fmpy.extract(str(FMU), unzipdir=tempfile.mkdtemp(prefix="stirling-fmu-"))
    return _unzipped


def preset(name):
    """A preset of the FMU's resources/ as start values for fmpy (enumerations as integers), read
    by the project's one .ssv reader against the FMU's own description (units converted)."""
    return stirling.start_values(Path(unzip_dir()) / "resources" / f"{name}.ssv", fmu=FMU)


def status_of(call, *args):
    """The status of an fmpy call: fmpy raises for statuses above Warning."""
    try:
        result = call(*args)
    except FMICallException as e:
        return e.status
    return result if isinstance(result, int) else OK


class Slave:
    """One instance, with its logger messages in `log` as (status, category, message)."""

    def __init__(self, name="instance", logging_on=False, guid=None, instantiate=True):
        self.log = []
        self.environments = set()
        self.names = []
        self.key = next(_KEYS)
        _SLAVES[self.key] = self
        self.fmu = FMU2Slave(
            guid=guid or MD.guid,
            unzipDirectory=unzip_dir(),
            modelIdentifier=MD.identifier,
            instanceName=name,
        )
        self.callbacks = make_callbacks(self.key)
        if instantiate:
            self.fmu.instantiate(callbacks=self.callbacks, loggingOn=logging_on)

    def _record(self, env, name, status, category, message):
        self.environments.add(env)
        self.names.append(name.decode() if name else None)
        self.log.append((status, category.decode() if category else None, message.decode() if message else None))

    def messages(self, status=None, category=None):
        return [m for s, c, m in self.log if (status is None or s == status) and (category is None or c == category)]

    # values by name
    def vr(self, name):
        return VARS[name].value_reference

    def get(self, *names):
        out = []
        for n in names:
            v = VARS[n]
            if v.type == "Real":
                out.append(self.fmu.getReal([v.value_reference])[0])
            elif v.type == "Boolean":
                out.append(bool(self.fmu.getBoolean([v.value_reference])[0]))
            else:
                out.append(self.fmu.getInteger([v.value_reference])[0])
        return out[0] if len(out) == 1 else out

    def set(self, **values):
        """Sets variables by name (dots written as __); returns the worst status."""
        worst = OK
        for key, value in values.items():
            v = VARS[key.replace("__", ".")]
            if v.type == "Real":
                s = status_of(self.fmu.setReal, [v.value_reference], [value])
            elif v.type == "Boolean":
                s = status_of(self.fmu.setBoolean, [v.value_reference], [value])
            else:
                s = status_of(self.fmu.setInteger, [v.value_reference], [value])
            worst = max(worst, s)
        return worst

    def set_values(self, values):
        return self.set(**{k.replace(".", "__"): v for k, v in values.items()})

    def outputs(self):
        """Every output by name."""
        return dict(zip(OUTPUTS, self.get(*OUTPUTS)))

    def reals(self):
        """Every Real variable, in one batched call."""
        return self.fmu.getReal([v.value_reference for v in REALS])

    def start(self, start_time=0.0, stop_time=None, values=None):
        assert status_of(self.fmu.setupExperiment, None, start_time, stop_time) == OK
        assert status_of(self.fmu.enterInitializationMode) == OK
        if values:
            assert self.set_values(values) == OK
        return status_of(self.fmu.exitInitializationMode)

    def step(self, t, h):
        return status_of(self.fmu.doStep, t, h)

    def run(self, t0, h, n, record=None):
        """n steps of h from t0; the outputs after each (all Reals unless named)."""
        rows = []
        for k in range(n):
            s = self.step(t0 + k * h, h)
            assert s in (OK, WARNING), (s, self.log[-3:])
            rows.append(self.reals() if record is None else [self.get(r) for r in record])
        return rows

    def free(self):
        self.fmu.freeInstance()
        _SLAVES.pop(self.key, None)


# fmpy's C logger proxy (it runs vsnprintf on the message, as C importers do) keeps ONE static
# Python logger for the whole process: every addLoggerProxy call replaces it. So there is one
# recorder for the process, never freed, and it hands each message to the Slave whose key the
# FMU passed back as componentEnvironment (which also shows that the FMU passes it through).
_SLAVES = {}
_KEYS = itertools.count(0x5EED)


def _dispatch(env, name, status, category, message):
    slave = _SLAVES.get(env)
    if slave is not None:
        slave._record(env, name, status, category, message)
    else:
        text = message.decode(errors="replace") if message else ""
        print(f"[{status}] {name.decode(errors='replace') if name else ''}: {text}")


_RECORDER = fmi2CallbackLoggerTYPE(_dispatch)


def make_callbacks(key):
    """Callbacks whose logger goes through fmpy's C proxy to the recorder, with `key` as the
    componentEnvironment."""
    from fmpy.logging import addLoggerProxy

    cb = fmi2CallbackFunctions()
    cb.logger = _RECORDER
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(fmpy.free)
    cb.componentEnvironment = key
    addLoggerProxy(ctypes.byref(cb))
    return cb


def library():
    """The shared library itself (for the functions fmpy's slave class does not bind)."""
    path = Path(unzip_dir()) / "binaries" / "linux64" / f"{MD.identifier}.so"
    return ctypes.CDLL(str(path))


def cleanup():
    if _unzipped is not None:
        shutil.rmtree(_unzipped, ignore_errors=True)


__all__ = [
    "FMU", "MD", "VARS", "REALS", "OUTPUTS", "CYCLE", "ENUMS", "Slave", "status_of", "preset",
    "library", "make_callbacks", "fmi2Component", "FMICallException",
    "OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING", "DECLARED_CATEGORIES",
]
