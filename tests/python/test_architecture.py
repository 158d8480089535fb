"""The shape issue 14 asks of src/ (and that a later change must keep): no file over 700 lines, and
no import circle between files (a file names an item of another file, by a `use` or by a
`crate::…` path anywhere in its code, tests included, and that file names one of the first,
directly or round a longer loop; a parent re-exporting a child's item counts)."""

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
EXTERNAL = {"std", "core", "alloc"}


def sources():
    out = subprocess.run(["git", "ls-files", "src"], cwd=ROOT, capture_output=True, text=True, check=True)
    return [f for f in out.stdout.split() if f.endswith(".rs")]


def module_of(path):
    """src/a/b.rs and src/a/b/mod.rs are the module a::b; src/lib.rs the crate; bin/ is none."""
    parts = path[len("src/"):-len(".rs")].split("/")
    if parts[-1] in ("mod", "lib"):
        parts = parts[:-1]
    return None if parts[:1] == ["bin"] else tuple(parts)


def code_of(text):
    """Rust source without its comments and string literals (whose paths are no dependency)."""
    text = re.sub(r"//.*", "", text)
    return re.sub(r'"(?:[^"\\\n]|\\.)*"', '""', text)


def crate_paths(text):
    """Every `crate::a::b` path written in the code, outside `use` lines too."""
    return [m.group(0) for m in re.finditer(r"\bcrate(?:::[A-Za-z_]\w*)+", code_of(text))]


def used_paths(text):
    """The paths of every `use` in Rust source (braces expanded one level deep)."""
    text = code_of(text)
    for m in re.finditer(r"\buse\s+([^;]+);", text):
        body = " ".join(m.group(1).split())
        if "::{" in body:
            prefix, rest = body.split("::{", 1)
            for item in re.split(r",(?![^{]*\})", rest.rsplit("}", 1)[0]):
                if item.strip():
                    yield f"{prefix}::{item.strip()}"
        else:
            yield body


def resolve(module, path, files):
    """The file of the longest module prefix of `path`, from the file of `module`."""
    segments = [s for s in path.split(" as ")[0].split("::{")[0].split("::") if s and s not in ("*", "self")]
    if not segments or segments[0] in EXTERNAL:
        return None
    if segments[0] == "crate":
        base, segments = [], segments[1:]
    elif segments[0] == "super":
        base = list(module)
        while segments and segments[0] == "super":
            base, segments = base[:-1], segments[1:]
    elif (*module, segments[0]) in files:
        base = list(module)
    else:
        return None  # another crate
    for k in range(len(segments), -1, -1):
        if (*base, *segments[:k]) in files:
            return files[(*base, *segments[:k])]
    return None


def import_graph():
    files = {module_of(f): f for f in sources() if module_of(f) is not None}
    graph = {}
    for module, path in files.items():
        text = (ROOT / path).read_text()
        paths = [*used_paths(text), *crate_paths(text)]
        graph[path] = {r for p in paths if (r := resolve(module, p, files)) and r != path}
    return graph


def circles(graph):
    state, stack, found = {}, [], []

    def visit(node):
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == "open":
                found.append(stack[stack.index(nxt):] + [nxt])
            elif nxt not in state:
                visit(nxt)
        stack.pop()
        state[node] = "done"

    for node in sorted(graph):
        if node not in state:
            visit(node)
    return found


def test_no_import_circle_between_files():
    graph = import_graph()
    assert len(graph) > 50 and sum(map(len, graph.values())) > 100, "the graph was read"
    found = circles(graph)
    assert not found, "\n".join(" -> ".join(c) for c in found)


def test_a_circle_is_found():
    """The checker itself: a parent re-exporting its child's item while the child uses the parent."""
    assert circles({"a.rs": {"b.rs"}, "b.rs": {"a.rs"}, "c.rs": {"a.rs"}}) == [["a.rs", "b.rs", "a.rs"]]
    files = {("m",): "src/m/mod.rs", ("m", "child"): "src/m/child.rs"}
    assert resolve(("m",), "child::Item", files) == "src/m/child.rs"
    assert resolve(("m", "child"), "super::{Parent, Other}", files) == "src/m/mod.rs"
    assert list(used_paths("use super::{a, b::{c, d}};\nuse crate::x::Y;")) == ["super::a", "super::b::{c, d}", "crate::x::Y"]
    code = 'let v = crate::fmi::fmi2::abi::VOCABULARY; // crate::not::this\nlet s = "crate::nor::this";'
    assert crate_paths(code) == ["crate::fmi::fmi2::abi::VOCABULARY"]


def test_no_source_file_is_over_700_lines():
    long = {f: n for f in sources() if (n := len((ROOT / f).read_text().splitlines())) > 700}
    assert not long, long
