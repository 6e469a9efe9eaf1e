# Sourced by scripts/bench_*: bench_binary <name> <override-variable> prints the path of a benchmark
# binary: the override if set, else the workspace build of scripts/setup (built first if needed).
bench_binary() {
  local name="$1" override="${!2:-}"
  if [[ -n "$override" ]]; then echo "$override"; return; fi
  local repo workspace
  repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
  workspace="${AGRI_FLY_WORKSPACE:-$repo/.workspace}"
  "$repo/scripts/setup" >/dev/null || return 1
  echo "$workspace/devel/lib/agri_fly/$name"
}
