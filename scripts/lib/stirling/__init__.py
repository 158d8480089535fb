"""Python side of stirling-fmu: read the model description and the presets, drive
StirlingCryocooler.fmu with fmpy, run studies and write reports.

    import fmpy, stirling
    fmpy.simulate_fmu("target/fmu/StirlingCryocooler.fmu", stop_time=1.0,
                      start_values=stirling.start_values("ppg102"))
"""

from .errors import UserError

__all__ = ["start_values", "UserError"]


def start_values(preset="omega", overrides=None, fmu=None) -> dict:
    """fmpy start values of a preset name or .ssv path (see stirling.values.start_values)."""
    # imported here, so that `python -m stirling.MODULE` runs each module once
    from .values import start_values as _start_values

    return _start_values(preset, overrides, fmu)
