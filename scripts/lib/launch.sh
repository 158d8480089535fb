# Sourced by the verbs in scripts/: `launch MODULE NEEDS_FMU "$@"` sets up the venv, builds the
# FMU when the verb needs it (not for --help), then runs `python -m stirling.MODULE`.
launch() {
  local module=$1 needs_fmu=$2
  shift 2
  local root
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
  "$root/scripts/setup" >&2
  local arg
  for arg in "$@"; do
    case "$arg" in -h|--help) needs_fmu=no ;; esac
  done
  # The verbs need the host's binary only: they build linux64 alone, into its own folder, so that
  # the full package of scripts/build-fmu (every platform) is neither needed nor overwritten.
  # STIRLING_FMU, when set (the tests), names the package to use instead, and nothing is built.
  if [ "$needs_fmu" = yes ] && [ -z "${STIRLING_FMU:-}" ]; then
    local target=${CARGO_TARGET_DIR:-$root/target}
    mkdir -p "$target"
    if [ ! -f "$target/fmu/linux64/StirlingCryocooler.fmu" ]; then
      echo "building the FMU for linux64 only, the host (scripts/build-fmu builds every platform; the first build takes a few minutes)" >&2
    fi
    if ! "$root/scripts/build-fmu" --platforms linux64 --out "$target/fmu/linux64" >/dev/null 2>"$target/build-fmu.log"; then
      cat "$target/build-fmu.log" >&2
      echo "${module//_/-}: the FMU did not build (log above, also in target/build-fmu.log)" >&2
      exit 1
    fi
    export STIRLING_FMU="$target/fmu/linux64/StirlingCryocooler.fmu"
  fi
  exec "$root/.venv/bin/python" -m "stirling.$module" "$@"
}
