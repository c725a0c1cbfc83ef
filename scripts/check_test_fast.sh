#!/usr/bin/env bash
# checks that make test-fast is hermetic: every test binary's tests not tagged [slow] run
# under strace and start no child process (no exec, no fork). a test that does is named, to
# be tagged [slow] (tests/README.md). usage: scripts/check_test_fast.sh [build dir]
set -euo pipefail
build=${1:-build}
command -v strace > /dev/null || { echo "check_test_fast: strace is missing (make deps)" >&2; exit 2; }
trace=$(mktemp)
trap 'rm -f "$trace"' EXIT

# the number of children one run of `binary spec` starts: execs after its own, and forks
# or clones that are not threads.
children() {
  strace -f -qq -e trace=execve,fork,vfork,clone,clone3 -o "$trace" "$1" "$2" > /dev/null 2>&1 ||
    { echo "check_test_fast: $1 \"$2\" failed" >&2; exit 1; }
  local execs forks
  execs=$(grep -c 'execve(' "$trace" || true)
  forks=$(grep -E 'fork\(|clone3?\(' "$trace" | grep -vc CLONE_THREAD || true)
  echo $((execs - 1 + forks))
}

failed=0
binaries=0
for binary in "$build"/tests/test_*; do
  [[ -f $binary && -x $binary ]] || continue
  binaries=$((binaries + 1))
  [[ $(children "$binary" "~[slow]") -eq 0 ]] && continue
  # name the tests that start a child, one run each.
  while IFS= read -r name; do
    [[ -n $name ]] || continue
    spec=$(printf '%s' "$name" | sed 's/\([],[\\*]\)/\\\1/g')
    if [[ $(children "$binary" "$spec") -ne 0 ]]; then
      echo "check_test_fast: $(basename "$binary") \"$name\" starts a child process: tag it [slow]" >&2
      failed=1
    fi
  done < <("$binary" "~[slow]" --list-test-names-only)
done
[[ $binaries -gt 0 ]] || { echo "check_test_fast: no test binary in $build/tests" >&2; exit 2; }
[[ $failed -eq 0 ]] || exit 1
echo "check_test_fast: the tests of $binaries binaries that make test-fast runs start no child process"
