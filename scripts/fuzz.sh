#!/usr/bin/env bash
# Builds the libFuzzer targets (preset fuzz: clang, ASan + UBSan) and runs each for
# SECONDS seconds on a copy of its seed corpus (fuzz/corpus/TARGET); prints the
# executions of each run. Exits non-zero when a target crashes, hangs (an input
# running over 10 s), leaks or trips a sanitizer; the input is left in
# build/fuzz/findings/. Usage: bash scripts/fuzz.sh [SECONDS] (default 60)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz

targets=(fuzz_mission fuzz_route_csv fuzz_route_geojson fuzz_route_goto fuzz_route_result_xml
         fuzz_netcdf_header fuzz_options)
work=build/fuzz/work
findings=build/fuzz/findings
mkdir -p "$findings"
failed=0
for t in "${targets[@]}"; do
  corpus="$work/$t"
  rm -rf "$corpus"
  mkdir -p "$corpus"
  cp fuzz/corpus/"$t"/* "$corpus"/
  log="build/fuzz/$t.log"
  # One job: the machine is shared. The dictionary-free run keeps it simple.
  if UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
     build/fuzz/bin/"$t" "$corpus" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
       -max_len=65536 -print_final_stats=1 -artifact_prefix="$findings/$t-" >"$log" 2>&1; then
    status=ok
  else
    status=FAILED
    failed=1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  echo "fuzz: $t: $status, $runs executions in ${seconds} s"
  if [ "$status" = FAILED ]; then tail -n 40 "$log"; fi
done
exit "$failed"
