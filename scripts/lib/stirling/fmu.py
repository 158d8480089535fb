"""Simulating StirlingCryocooler.fmu with fmpy; the losses as the model description lists them."""

from __future__ import annotations

import math
from pathlib import Path

import fmpy
import numpy as np

from . import description as desc
from .cli import FmuLog
from .errors import UserError
from .paths import FMU_PATH, PRESETS, ROOT  # noqa: F401 - re-exported for the verbs
from .values import resolved, start_values  # noqa: F401 - re-exported

_fmpy_cache: dict[str, object] = {}


def model_description(fmu: Path = FMU_PATH) -> desc.Description:
    """The FMU's model description, read by the project's one reader (stirling.description)."""
    return desc.read(fmu)


def fmpy_description(fmu: Path = FMU_PATH):
    """fmpy's own object for the FMU's description (cached), only to hand to fmpy's functions
    that require it (fmpy.instantiate_fmu); every fact is read from model_description."""
    key = str(fmu)
    if key not in _fmpy_cache:
        if not Path(fmu).exists():
            raise UserError(f"{fmu} does not exist: build it with scripts/build-fmu")
        _fmpy_cache[key] = fmpy.read_model_description(str(fmu))
    return _fmpy_cache[key]


def instantiate(unzipdir: str, md, logger, name: str = "instance"):
    """An fmpy co-simulation instance whose log messages reach `logger(env, name, status,
    category, message)` through its own callback, for instances that outlive other fmpy runs.
    fmpy's instantiate_fmu routes an FMI 2 logger through one C proxy per process that the
    latest instance takes over (see `_repoint_fmpy_log_proxy`). The FMU writes its messages as
    printf formats with every `%` doubled, so they are undoubled here."""
    if not str(md.fmiVersion).startswith("2"):
        return fmpy.instantiate_fmu(unzipdir, md, "CoSimulation", logger=logger)
    from fmpy import calloc, free
    from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                           fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

    def log(env, instance, status, category, message):
        logger(env, instance, status, category, message.replace(b"%%", b"%") if message else message)

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(log)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName=name)
    slave.instantiate(callbacks=callbacks)  # the slave keeps `callbacks` (and so `log`) alive
    return slave


_PERMANENT_LOGGER = None


def _repoint_fmpy_log_proxy() -> None:
    """fmpy's C logger proxy calls ONE Python logger per process, the last one an FMI 2
    instance registered, and fmpy's default callbacks (a simulate_fmu without a logger) go
    through it too. A logger handed to simulate_fmu or instantiate_fmu dies with its run, so
    afterwards the proxy would call freed memory (SIGILL or SIGSEGV at the next message). This
    points it back to a logger that lives as long as the process: fmpy's own printer."""
    global _PERMANENT_LOGGER
    try:
        from fmpy.fmi1 import printLogMessage
        from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
        from fmpy.logging import addLoggerProxy
    except Exception:  # noqa: BLE001 - no proxy on this platform: nothing to repoint
        return
    import ctypes

    if _PERMANENT_LOGGER is None:
        _PERMANENT_LOGGER = fmi2CallbackLoggerTYPE(printLogMessage)
    callbacks = fmi2CallbackFunctions()  # addLoggerProxy swaps its logger: a new one each time
    callbacks.logger = _PERMANENT_LOGGER
    addLoggerProxy(ctypes.byref(callbacks))


def fmpy_simulate(fmu: Path, logger, **kwargs):
    """fmpy.simulate_fmu with `logger`, and fmpy's logger proxy repointed after it, so that the
    logger's death with the run cannot crash a later fmpy instance."""
    try:
        return fmpy.simulate_fmu(str(fmu), logger=logger, **kwargs)
    finally:
        _repoint_fmpy_log_proxy()


def period(values: dict) -> float:
    """One revolution (s), in either direction of rotation; at rest (speed 0) there is none:
    math.inf."""
    speed = abs(float(values["speed"]))
    return 2.0 * math.pi / speed if speed > 0 else math.inf


def simulate(values: dict, stop_time: float, step: float, outputs: list[str] | None = None,
             fmu: Path = FMU_PATH, log: FmuLog | None = None, interval: float | None = None,
             **kwargs) -> np.ndarray:
    """fmpy's structured result of a simulation at the start values `values` (fmpy form) with a
    communication step `step` (s), recorded every `interval` (default: every step). A refusal of
    the FMU is a UserError with the FMU's reason; its notices are kept in `log`."""
    log = log if log is not None else FmuLog()
    try:
        return fmpy_simulate(
            fmu, log, start_time=0.0, stop_time=stop_time, step_size=step, output_interval=interval or step,
            start_values=values, output=outputs, **kwargs,
        )
    except Exception as e:  # noqa: BLE001 - fmpy raises FMICallException (and others) on a refusal
        if type(e).__name__ == "FMICallException" or log.errors:
            raise log.refusal(e) from None
        raise


def losses(d: desc.Description | None = None) -> list[str]:
    """The loss names, as the model description lists them."""
    return (d or desc.read()).losses


def split_losses(d: desc.Description | None = None) -> tuple[list[str], list[str]]:
    """(work losses, heat losses), by the registry's kinds (the switches' declared types)."""
    kinds = (d or desc.read()).loss_kinds
    return [n for n, k in kinds if k == "work"], [n for n, k in kinds if k == "heat"]


def cycle_names(d: desc.Description | None = None) -> list[str]:
    """Every cycle-average output name, from the description."""
    d = d or desc.read()
    return [v.name for v in d.variables if v.causality == "output" and v.name.startswith("cycle.")]
