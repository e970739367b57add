#!/usr/bin/env bash
# Clones the repository into a new temporary folder, with nothing beside the
# clone, and runs the README's two commands there, as a new user would:
#
#   bash scripts/fresh-clone-check.sh [REF]     (REF: default HEAD, i.e. the committed state)
#
# Prints each command's last lines and exits non-zero when either fails. The
# temporary folder is removed afterwards unless AUVPLAN_KEEP_CLONE=1.
set -euo pipefail
cd "$(dirname "$0")/.."
source_repo="$(pwd)"
ref="${1:-HEAD}"
commit="$(git rev-parse --verify "$ref^{commit}")"

parent="$(mktemp -d "${TMPDIR:-/tmp}/auvplan-clone.XXXXXX")"
cleanup() { if [ "${AUVPLAN_KEEP_CLONE:-0}" != "1" ]; then rm -rf "$parent"; fi; }
trap cleanup EXIT
clone="$parent/auvplan"
git clone -q --no-hardlinks "$source_repo" "$clone"
git -C "$clone" checkout -q "$commit"
echo "fresh-clone-check: $commit in $clone (beside it: $(ls -A "$parent" | tr '\n' ' '))"

status=0
run() {  # LABEL COMMAND...
  local label="$1"; shift
  local log="$parent/$label.log"
  local t0=$SECONDS
  echo "== $label: $*"
  if (cd "$clone" && "$@") > "$log" 2>&1; then
    echo "   passed in $((SECONDS - t0)) s; last lines:"
  else
    echo "   FAILED (exit $?) after $((SECONDS - t0)) s; last lines:"
    status=1
  fi
  tail -n 15 "$log" | sed 's/^/   | /'
}
run examples bash scripts/run-examples.sh
run tests bash scripts/test.sh
exit $status
