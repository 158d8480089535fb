"""The .fmu package itself (fmi2-cs-checklist.md section 1 and 2): layout, binary, symbols,
resources and documentation."""

import re
import subprocess
import zipfile
from pathlib import Path

import pytest

from support import FMU, MD, ROOT, VARS, preset

IDENTIFIER = MD.identifier
SO = f"binaries/linux64/{IDENTIFIER}.so"

COMMON = """GetTypesPlatform GetVersion SetDebugLogging Instantiate FreeInstance SetupExperiment
EnterInitializationMode ExitInitializationMode Terminate Reset GetReal GetInteger GetBoolean GetString
SetReal SetInteger SetBoolean SetString GetFMUstate SetFMUstate FreeFMUstate SerializedFMUstateSize
SerializeFMUstate DeSerializeFMUstate GetDirectionalDerivative""".split()
COSIMULATION = """SetRealInputDerivatives GetRealOutputDerivatives DoStep CancelStep GetStatus GetRealStatus
GetIntegerStatus GetBooleanStatus GetStringStatus""".split()
MODEL_EXCHANGE = """EnterEventMode NewDiscreteStates EnterContinuousTimeMode CompletedIntegratorStep SetTime
SetContinuousStates GetDerivatives GetEventIndicators GetContinuousStates GetNominalsOfContinuousStates""".split()


@pytest.fixture(scope="module")
def archive():
    with zipfile.ZipFile(FMU) as z:
        yield z


def test_layout(archive):
    names = archive.namelist()
    assert "modelDescription.xml" in names, "at the archive root"
    assert SO in names
    assert "documentation/index.html" in names
    presets = sorted(p.name for p in (ROOT / "modelDescription" / "presets").glob("*.ssv"))
    assert sorted(n[len("resources/"):] for n in names if n.startswith("resources/")) == presets
    for info in archive.infolist():
        assert info.compress_type in (zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED), info.filename
        assert info.extract_version <= 20, info.filename
        assert "\\" not in info.filename and not info.filename.startswith("/")
        assert info.flag_bits & 0x1 == 0, "not encrypted"
    assert re.fullmatch(r"[A-Za-z_]\w*", IDENTIFIER)


def test_resources_are_the_presets(archive):
    for p in (ROOT / "modelDescription" / "presets").glob("*.ssv"):
        assert archive.read(f"resources/{p.name}") == p.read_bytes()


def test_start_values_are_the_omega_preset():
    for name, value in preset("omega").items():
        start = VARS[name].start_text
        if VARS[name].type == "Real":
            assert float(start) == value, name
        elif VARS[name].type == "Boolean":
            assert (start in ("true", "1", True)) == value, name
        else:
            assert int(start) == value, name


def test_binary_carries_the_description_guid(archive, tmp_path):
    so = archive.read(SO)
    assert MD.guid.encode() in so
    assert re.fullmatch(r"\{[0-9a-f-]{36}\}", MD.guid)


def test_every_fmi2_function_is_exported_and_nothing_else(archive, tmp_path):
    so = tmp_path / "lib.so"
    so.write_bytes(archive.read(SO))
    out = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True).stdout
    exported = {line.split()[-1] for line in out.splitlines() if line.strip()}
    expected = {f"fmi2{n}" for n in COMMON + COSIMULATION + MODEL_EXCHANGE}
    assert len(expected) == 44
    # The same library serves the FMI 3 FMU: its fmi3 functions (every function of the FMI 3.0
    # headers, each checked against them in src/fmi/fmi3/tests.rs) and nothing else.
    assert {n for n in exported if n.startswith("fmi2")} == expected
    fmi3 = exported - expected
    assert all(n.startswith("fmi3") for n in fmi3) and len(fmi3) == 75, sorted(fmi3)


def test_the_library_needs_only_the_c_runtime(archive, tmp_path):
    so = tmp_path / "lib.so"
    so.write_bytes(archive.read(SO))
    out = subprocess.run(["readelf", "-d", str(so)], capture_output=True, text=True, check=True).stdout
    needed = set(re.findall(r"Shared library: \[([^\]]+)\]", out))
    allowed = {"libc.so.6", "libm.so.6", "libgcc_s.so.1", "ld-linux-x86-64.so.2", "libpthread.so.0", "libdl.so.2"}
    assert needed <= allowed, needed - allowed


def test_documentation_covers_the_model_variables_presets_and_calibration(archive):
    # variable names may wrap after their dots and underscores (<wbr>)
    doc = archive.read("documentation/index.html").decode("utf-8").replace("<wbr>", "")
    for v in MD.variables:
        assert f"<code>{v.name}</code>" in doc, v.name
    for heading in ("Model reference", "Assumptions", "Variables", "Presets", "Calibration"):
        assert heading in doc, heading
    assert "CALIBRATED" in doc and "calibrated" in doc
    for p in ("omega", "omega-uncalibrated", "ppg102"):
        assert f"resources/{p}.ssv" in doc
    # the calibrated parameters are named as such
    calibration = doc[doc.index('<h3 id="calibrated-parameters">'):doc.index('<h3 id="preset-values">')]
    for name in ("regenerator.wire_diameter", "friction.multiplier", "options.regenerator_flow_mode"):
        assert name in calibration, name
    assert MD.guid in doc


def test_packaging_is_reproducible(tmp_path):
    """build-fmu writes the same bytes for the same build (fixed entry times): both FMUs and the
    wheel, built again beside the tested ones (not over them, which other tests read)."""
    subprocess.run([str(ROOT / "scripts" / "build-fmu"), "--out", str(tmp_path)], check=True, capture_output=True)
    wheels = sorted(p.name for p in FMU.parent.glob("*.whl"))
    assert wheels and wheels == sorted(p.name for p in tmp_path.glob("*.whl"))
    for name in [FMU.name, f"fmi3/{FMU.name}", *wheels]:
        assert (tmp_path / name).read_bytes() == (FMU.parent / name).read_bytes(), name
