"""The documentation stands alone: the FMU's documentation/index.html is the project's model
reference (rendered from modelDescription/documentation/model.md, nothing fetched at view time),
every "model reference §N" in the repository names a section it has, and nothing refers to a
document or a command the repository does not contain."""

import re
import subprocess
import zipfile
from pathlib import Path

from support import FMU

ROOT = Path(__file__).resolve().parents[2]
MODEL = ROOT / "modelDescription" / "documentation" / "model.md"
# Built from parts, so that this file does not itself contain what it forbids.
FORBIDDEN = [w.replace("|", "") for w in
             ["spec| §", "Spec| §", "model|-spec", "li-grosu|-2017", "shared|/reference", "..|/shared"]]


def tracked_files():
    out = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, text=True)
    if out.returncode == 0:
        return [ROOT / f for f in out.stdout.split("\0") if f]
    return [p for p in ROOT.rglob("*") if p.is_file() and not {".git", "target", ".venv", "report"} & set(p.parts)]


def texts():
    for path in tracked_files():
        if path.name == Path(__file__).name or not path.is_file():
            continue
        try:
            yield path, path.read_text()
        except UnicodeDecodeError:
            continue


def test_the_fmu_documentation_is_the_model_reference_and_needs_no_network():
    with zipfile.ZipFile(FMU) as z:
        page = z.read("documentation/index.html").decode()
    for n in range(16):
        assert re.search(rf"<h2[^>]*>{n}\. ", page), f"section {n} of the model reference is missing"
    assert "<svg" in page, "the schematic is inlined"
    assert "<script" not in page
    assert not re.search(r'(src|href)="(https?:)?//', page), "nothing is fetched when the page is viewed"
    for ref in ("Urieli", "Tanaka", "Petrescu", "Kornhauser", "Hosseinzade", "Walker", "Atrey"):
        assert ref in page, ref
    # the variables and presets of the description, below the reference
    assert 'id="variables"' in page and 'id="presets"' in page and "cycle.net_cooling_power" in page


def test_nothing_refers_to_a_document_the_repository_does_not_contain():
    forbidden = FORBIDDEN + ([] if (ROOT / "scripts" / "calibrate").exists() else ["scripts/calibrate"])
    found = [f"{path.relative_to(ROOT)}: {word!r}" for path, text in texts() for word in forbidden if word in text]
    assert not found, "\n".join(found)


def test_every_cited_section_of_the_model_reference_exists():
    headings = set(re.findall(r"^#{2,3} (\d+(?:\.\d+)?[a-z]?)\.? ", MODEL.read_text(), re.M))
    cited = {}
    for path, text in texts():
        for m in re.finditer(r"[Mm]odel reference[^§\n]{0,60}§(\d+(?:\.\d+)?[a-z]?)", text):
            cited.setdefault(m.group(1), str(path.relative_to(ROOT)))
        for m in re.finditer(r"[Mm]odel reference[^§\n]{0,60}§\d+(?:\.\d+)?[a-z]?((?:,? (?:and )?§\d+(?:\.\d+)?[a-z]?)+)", text):
            for extra in re.findall(r"§(\d+(?:\.\d+)?[a-z]?)", m.group(1)):
                cited.setdefault(extra, str(path.relative_to(ROOT)))
    missing = {s: where for s, where in cited.items() if s not in headings and s.split("–")[0] not in headings}
    assert cited, "the code cites the model reference"
    assert not missing, missing
