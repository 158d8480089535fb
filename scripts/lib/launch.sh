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
  if [ "$needs_fmu" = yes ]; then
    mkdir -p "$root/target"
    if [ ! -f "$root/target/fmu/StirlingCryocooler.fmu" ]; then
      echo "building the FMU (scripts/build-fmu; the first build takes a few minutes)" >&2
    fi
    if ! "$root/scripts/build-fmu" >/dev/null 2>"$root/target/build-fmu.log"; then
      cat "$root/target/build-fmu.log" >&2
      echo "${module//_/-}: the FMU did not build (log above, also in target/build-fmu.log)" >&2
      exit 1
    fi
  fi
  exec "$root/.venv/bin/python" -m "stirling.$module" "$@"
}
