# Sourced by the verbs in scripts/: `launch MODULE NEEDS_FMU "$@"` runs `python -m stirling.MODULE`
# in the project's venv. scripts/setup runs first unless its last full run is still current (a
# stamp of requirements.txt, the package's pyproject.toml and scripts/setup): then --help and a
# usage error answer at once, without numpy, fmpy or a build. A verb that needs the FMU has it
# built by the Python side after its arguments parse (stirling.cli), for the host only
# (target/fmu/linux64/), so that the full package of scripts/build-fmu is neither needed nor
# overwritten. STIRLING_FMU, when set (the tests), names the package to use, and nothing is built.
launch() {
  local module=$1 needs_fmu=$2
  shift 2
  local root
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
  if [ "$(cat "$root/.venv/.setup-ok" 2>/dev/null)" != "$(setup_stamp "$root")" ]; then
    "$root/scripts/setup" >&2
  fi
  if [ "$needs_fmu" = yes ] && [ -z "${STIRLING_FMU:-}" ]; then
    local target=${CARGO_TARGET_DIR:-$root/target}
    export STIRLING_FMU="$target/fmu/linux64/StirlingCryocooler.fmu" STIRLING_BUILD_FMU=linux64
  fi
  exec "$root/.venv/bin/python" -m "stirling.$module" "$@"
}

# What scripts/setup's fast path compares: the files that decide what it installs.
setup_stamp() {
  cat "$1/requirements.txt" "$1/scripts/lib/pyproject.toml" "$1/scripts/setup" | sha256sum | cut -d' ' -f1
}
