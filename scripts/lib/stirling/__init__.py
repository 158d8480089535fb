"""Python side of stirling-fmu: read the model description and the presets, drive
StirlingCryocooler.fmu with fmpy, run studies and write reports.

    import fmpy, stirling
    fmpy.simulate_fmu(stirling.fmu_path(), stop_time=1.0, output_interval=1e-3,
                      start_values=stirling.start_values("ppg102"))

Installed from the wheel that scripts/build-fmu writes, the package carries both FMUs:
`stirling.fmu_path()` is the FMI 2.0 one, `stirling.fmu_path(3)` the FMI 3.0 one.
"""

from .errors import UserError
from .paths import fmu_path

__all__ = ["fmu_path", "start_values", "UserError"]


def start_values(preset="omega", overrides=None, fmu=None) -> dict:
    """fmpy start values of a preset name or .ssv path (see stirling.values.start_values)."""
    # imported here, so that `python -m stirling.MODULE` runs each module once
    from .values import start_values as _start_values

    return _start_values(preset, overrides, fmu)
