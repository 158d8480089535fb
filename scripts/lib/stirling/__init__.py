"""Python side of stirling-fmu: read the model description and the presets, drive
StirlingCryocooler.fmu with fmpy, run studies and write reports.

    import fmpy, stirling
    fmpy.simulate_fmu("target/fmu/StirlingCryocooler.fmu", stop_time=1.0,
                      start_values=stirling.start_values("ppg102"))
"""

from .errors import UserError
from .values import start_values

__all__ = ["start_values", "UserError"]
