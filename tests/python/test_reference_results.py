"""Reference results as the FMI community exchanges them: both FMUs carry the OMEGA and PPG-102
experiments (options, inputs, outputs) under extra/org.fmi-standard.fmi-ls-ref/, byte for byte the
checked-in modelDescription/reference/; scripts/build-fmu's FMI 2 cross-check vendor layout
passes fmpy's validator with 0 problems; and simulating each experiment again, through the FMI 2
and the FMI 3 FMU, gives the reference outputs within the .opt's relative tolerance (of each
signal's range; stirling.reference says why 1e-6)."""

import subprocess
import sys
import zipfile

import pytest

from stirling import reference as ref

from support import FMU, ROOT

FMU3 = FMU.parent / "fmi3" / FMU.name
CROSS_CHECK = FMU.parent.parent / "cross-check"


@pytest.mark.parametrize("fmu", [FMU, FMU3], ids=["fmi2", "fmi3"])
def test_both_fmus_carry_the_references(fmu):
    with zipfile.ZipFile(fmu) as z:
        names = z.namelist()
        for name in ref.EXPERIMENTS:
            for f, text in ref.files(name).items():
                assert z.read(f"{ref.LS_REF}/{name}/{f}").decode() == text, f
            assert f"resources/{name}.ssv" in names
        manifest = z.read(f"{ref.LS_REF}/fmi-ls-manifest.xml").decode()
    assert 'fmi-ls-name="org.fmi-standard.fmi-ls-ref"' in manifest
    assert {f"{n}/{ref.MODEL}{s}" for n in ref.EXPERIMENTS for s in ("_ref.csv", "_in.csv", "_ref.opt")} <= \
        {n[len(ref.LS_REF) + 1:] for n in names}


def test_the_cross_check_layout_has_no_problem():
    if FMU.parent.parent / "fmu" != FMU.parent:
        pytest.fail(f"{FMU} is not in a target/fmu/ of scripts/build-fmu, beside target/cross-check/")
    for platform in ("linux64", "win64"):
        folder = CROSS_CHECK / "fmus" / "2.0" / "cs" / platform / "stirling-fmu"
        models = list(folder.glob(f"*/{ref.MODEL}"))
        assert len(models) == 1, folder
        present = {p.name for p in models[0].iterdir()}
        assert {f"{ref.MODEL}.fmu", f"{ref.MODEL}_ref.csv", f"{ref.MODEL}_in.csv", f"{ref.MODEL}_ref.opt",
                "ReadMe.md"} <= present, present
        assert (models[0] / f"{ref.MODEL}.fmu").read_bytes() == FMU.read_bytes()
    r = subprocess.run([sys.executable, "-m", "fmpy.cross_check.validate_vendor_repo", str(CROSS_CHECK)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and "0 problems found" in r.stdout and "Validated 2 FMUs" in r.stdout, r.stdout


@pytest.mark.parametrize("fmu", [FMU, FMU3], ids=["fmi2", "fmi3"])
@pytest.mark.parametrize("name", list(ref.EXPERIMENTS))
def test_simulating_again_gives_the_reference(fmu, name):
    opts = dict(line.split(", ") for line in ref.files(name)[f"{ref.MODEL}_ref.opt"].splitlines())
    reference = ref.read_csv(ref.files(name)[f"{ref.MODEL}_ref.csv"])
    result = ref.simulate(name, fmu)
    assert ref.differences(result, reference, float(opts["RelTol"])) == []
    # and the check can fail: the same result with one output 1e-5 of its range off
    worse = dict(result, **{"energy.input": result["energy.input"] + 1e-5 * abs(reference["energy.input"]).max()})
    assert ref.differences(worse, reference, float(opts["RelTol"]))[0].startswith("energy.input")


def test_the_references_are_regenerated_by_a_command_that_exists():
    assert "python -m stirling.reference --write" in (ROOT / "scripts" / "lib" / "stirling" / "reference.py").read_text()
    r = subprocess.run([sys.executable, "-m", "stirling.reference", "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "--write" in r.stdout
