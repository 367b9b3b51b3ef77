#!/bin/bash
# Times several count_instructions cases one after another on prepared states, so that the
# slow preparations (packing and warm-up shear, minutes at N 64000) run side by side and only
# the timed steps need the machine to themselves (bench/README.md).
#   bench/engine/time_sizes.sh [BUILD=build] -- "ARGS" ["ARGS" ...]
# Each ARGS is count_instructions' argument list, optionally prefixed by environment settings,
# e.g. "4000 0 1000 2 0.56" or "DENSUS_GENERIC_PAIR_LOOP=1 4000 0 1000 1 0.56"; EXE=PATH picks
# another count_instructions (a build of another commit: before/after). Cases with the
# same N share nothing: each process prepares its own state. Output: each case's report, in
# the order given.
set -euo pipefail
case "${1:-}" in -h | --help)
  sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
  ;;
esac
build=build
if [ "${1:-}" != "--" ]; then build=$1; shift; fi
[ "${1:-}" = "--" ] || { echo "usage: $0 [BUILD] -- \"ARGS\" [\"ARGS\" ...]" >&2; exit 2; }
shift
exe=$build/bench/engine/count_instructions
[ -x "$exe" ] || { echo "$exe not found: build first (cmake --build $build)" >&2; exit 2; }
dir=$(mktemp -d /tmp/densus_time_sizes.XXXXXX)
pids=()
# On any exit (a case that fails, Ctrl-C): stop the waiting cases, remove the folder.
trap 'kill "${pids[@]}" 2> /dev/null || true; rm -rf "$dir"' EXIT
k=0
for spec in "$@"; do
  envs=()
  args=()
  run=$exe
  for word in $spec; do
    if [[ $word == EXE=* ]]; then
      run=${word#EXE=}
    elif [[ $word == *=* ]]; then
      envs+=("$word")
    else
      args+=("$word")
    fi
  done
  env "${envs[@]}" DENSUS_BENCH_WAIT="$dir/go.$k" nice -n 5 "$run" "${args[@]}" \
    > "$dir/out.$k" 2>&1 &
  pids+=($!)
  k=$((k + 1))
done
echo "preparing $k cases in $dir" >&2
for ((q = 0; q < k; q++)); do
  while [ ! -e "$dir/go.$q.ready" ]; do
    kill -0 "${pids[$q]}" 2> /dev/null || { cat "$dir/out.$q" >&2; exit 1; }
    sleep 1
  done
done
echo "prepared; timing one after another at $(date -u +%T) UTC, load $(cut -d' ' -f1 /proc/loadavg)" >&2
for ((q = 0; q < k; q++)); do
  renice -n 0 -p "${pids[$q]}" > /dev/null 2>&1 || true
  touch "$dir/go.$q"
  wait "${pids[$q]}"
  echo "# case $q: $(sed -n "$((q + 1))p" <(printf "%s\n" "$@"))"
  cat "$dir/out.$q"
done
