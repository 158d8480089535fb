"""Python side of stirling-fmu: drive StirlingCryocooler.fmu with fmpy (scripts/*)."""
