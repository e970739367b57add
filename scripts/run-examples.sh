#!/usr/bin/env bash
# Plans the example missions and draws their figures. The first command to run
# after cloning:
#
#   bash scripts/run-examples.sh
#
# Steps: installs the Debian packages (scripts/setup.sh), builds auvplan (release
# preset), then for each example in examples/ (docs/examples.md):
#
#   paper-meandering-jet  the paper's mission: the meandering jet with a
#                         wind-driven surface layer (Eichhorn, Woithe & Kremer)
#   lofoten-roms          a glider across the Norwegian Coastal Current west of
#                         Bodø, MET Norway's Nordic-4km ROMS forecast (s-levels)
#   arctic-zlevels        a glider across the Lofoten Basin, MET Norway's
#                         Arctic-20km forecast on z-levels (polar stereographic)
#   robust-meandering-jet the paper's mission planned once for three jets
#                         (<scenarios>): the robust route beside each scenario's
#                         own optimum, and the regret table (tools/robust_regret.py)
#
# plans the route (auvplan plan), flies the straight line start-goal under the
# same current for comparison (auvplan evaluate --straight; it may be
# infeasible) and plots with tools/plot_mission.py (the auvplan_plots package
# over the auvplan Python module, which reads the results and samples the
# current the plots need). Writes, for each NAME:
#
#   out/NAME/result.xml      the route (auvplan plan -o)
#   out/NAME/summary.json    its JSON summary (auvplan plan --json)
#   out/NAME/straight.xml    the straight line (auvplan evaluate --straight -o)
#   out/NAME/straight.json   its JSON summary
#   out/NAME/guided.json     lon/lat missions: the route flown by the Slocum guidance
#                            model (auvplan evaluate --guidance slocum --json; docs/guidance.md)
#   out/NAME/exports/        lon/lat missions: route.kml, route.geojson, route.gpx,
#                            Slocum goto_lNN.ma and yoNN.ma files, dive_plan.txt/.csv
#   out/NAME/figures.txt     the figures written, one path a line
#   out/NAME/*.png           the figures (README.md lists them)
#
# Safe to run again, from any folder; each run replaces these files. Exits 0
# when every example was planned and plotted, else 1 (after trying them all).
#
# Environment:
#   AUVPLAN_BUILD_DIR   build folder (default build/release, the release preset's)
#   AUVPLAN_SKIP_SETUP  set to 1 to skip scripts/setup.sh (packages already there)
#   AUVPLAN_OUT_DIR     output folder (default out); each example goes to a folder in it
#   AUVPLAN_EXAMPLES    the examples to run (default: "paper-meandering-jet lofoten-roms arctic-zlevels
#                       robust-meandering-jet")
#
# A mission with <scenarios> writes out/NAME/robust.xml, own-N.xml (each
# scenario's own optimum), regret.csv, regret.md and robust_routes.png instead.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
started=$SECONDS

build_dir="${AUVPLAN_BUILD_DIR:-build/release}"
out_root="${AUVPLAN_OUT_DIR:-out}"
read -r -a examples <<< "${AUVPLAN_EXAMPLES:-paper-meandering-jet lofoten-roms arctic-zlevels robust-meandering-jet}"
python=/usr/bin/python3   # Debian's, which has matplotlib (python3-matplotlib)

if [ "${AUVPLAN_SKIP_SETUP:-0}" != "1" ]; then
  bash scripts/setup.sh
fi
if ! "$python" -c "import matplotlib, numpy, xarray" 2>/dev/null; then
  echo "run-examples: $python lacks matplotlib, numpy or xarray; run: bash scripts/setup.sh" >&2
  exit 1
fi
for name in "${examples[@]}"; do
  if [ ! -f "examples/$name.xml" ]; then
    echo "run-examples: no mission examples/$name.xml (AUVPLAN_EXAMPLES)" >&2
    exit 1
  fi
done

echo "== building auvplan and its Python module ($build_dir)"
if [ "$build_dir" = "build/release" ]; then
  cmake --preset release
  cmake --build --preset release --target auvplan auvplan_python
else
  cmake --preset release -B "$build_dir"
  cmake --build "$build_dir" --target auvplan auvplan_python
fi
auvplan="$root/$build_dir/bin/auvplan"
case "$build_dir" in /*) auvplan="$build_dir/bin/auvplan" ;; esac
# The plots read results and sample the current through the module (docs/python.md).
export PYTHONPATH="$(dirname "$auvplan")/../python${PYTHONPATH:+:$PYTHONPATH}"

# A one-line description of a summary JSON's travel time: hours for lon/lat
# missions (they have start_utc), mission units otherwise.
describe() {  # SUMMARY.json
  "$python" - "$1" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
geo = "start_utc" in j
legs = len(j["legs"])
if j.get("travel_time") is None:
    bad = j.get("infeasible_legs", [None])[0]
    print(f"infeasible (leg {bad + 1} of {legs} cannot be flown)" if bad is not None else "no route")
elif geo:
    print(f"{j['travel_time'] / 3600:.2f} h ({j['travel_time']:.0f} s), {j['distance'] / 1000:.2f} km, {legs} legs, "
          f"arrives {j['arrival_utc']}")
else:
    print(f"{j['travel_time']:.4f} (dimensionless), distance {j['distance']:.4f}, {legs} legs")
EOF
}

failed=()
summary=()
# Plans, evaluates, samples and plots one example. Every step checks its exit
# status itself: set -e does not act inside a function called from `if`.
run_example() {  # NAME
  local name="$1"
  local mission="examples/$name.xml"
  local out_dir="$out_root/$name"
  local t0=$SECONDS
  echo
  echo "== $name: planning $mission"
  if grep -q '<scenarios' "$mission"; then
    run_scenarios_example "$name" "$mission" "$out_dir" || return 1
    summary+=("$name ($((SECONDS - t0)) s):")
    summary+=("  regret table:  $(absolute "$out_dir/regret.md")")
    summary+=("  $(absolute "$out_dir/robust_routes.png")")
    return 0
  fi
  mkdir -p "$out_dir" || return 1
  rm -f "$out_dir"/*.png "$out_dir"/summary.json "$out_dir"/straight.json "$out_dir"/figures.txt
  rm -rf "$out_dir/fields"  # the samples of earlier versions, which sampled with the CLI
  rm -rf "$out_dir/exports"
  local geodetic=0
  if grep -q 'lon_min=' "$mission"; then geodetic=1; fi
  local exports=()
  if [ "$geodetic" = 1 ]; then
    mkdir -p "$out_dir/exports"
    exports=(--export "kml:$out_dir/exports/route.kml" --export "geojson:$out_dir/exports/route.geojson"
             --export "gpx:$out_dir/exports/route.gpx" --export "goto:$out_dir/exports/"
             --export "yo:$out_dir/exports/")
  fi
  local status=0
  "$auvplan" plan "$mission" -q -o "$out_dir/result.xml" --json "${exports[@]}" \
      > "$out_dir/summary.json.tmp" || status=$?
  if [ "$status" -ne 0 ]; then
    rm -f "$out_dir/summary.json.tmp"
    if [ "$status" -eq 3 ]; then echo "run-examples: $name: no route found" >&2; fi
    echo "run-examples: $name: auvplan plan exited $status" >&2
    return 1
  fi
  mv -f "$out_dir/summary.json.tmp" "$out_dir/summary.json"
  echo "   route: $(describe "$out_dir/summary.json")"

  echo "== $name: flying the straight line start-goal"
  # Exit 3: a leg of the straight line cannot be flown (the JSON says which).
  # Exit 2: auvplan refused the line as a route (a waypoint on land or outside
  # the data); the plots then show it with auvplan's reason.
  status=0
  rm -f "$out_dir/straight.xml"
  "$auvplan" evaluate "$mission" --straight -o "$out_dir/straight.xml" --json \
      > "$out_dir/straight.json.tmp" 2> "$out_dir/straight.err" || status=$?
  local plot=(tools/plot_mission.py --result "$out_dir/result.xml" --mission "$mission")
  local straight_text
  if [ "$status" -eq 0 ] || [ "$status" -eq 3 ]; then
    mv -f "$out_dir/straight.json.tmp" "$out_dir/straight.json"
    plot+=(--straight "$out_dir/straight.xml")
    straight_text="$(describe "$out_dir/straight.json")"
  elif [ "$status" -eq 2 ]; then
    rm -f "$out_dir/straight.json.tmp"
    local reason
    reason="$(sed -n '1s/^auvplan: error: \(--straight: \)\{0,1\}\(route: \)\{0,1\}//p' "$out_dir/straight.err")"
    plot+=(--straight-unflyable "$reason")
    straight_text="cannot be flown ($reason)"
  else
    rm -f "$out_dir/straight.json.tmp"
    cat "$out_dir/straight.err" >&2
    echo "run-examples: $name: auvplan evaluate --straight exited $status" >&2
    return 1
  fi
  rm -f "$out_dir/straight.err"
  echo "   straight line: $straight_text"

  echo "== $name: sampling the current field and plotting"
  MPLBACKEND=Agg "$python" "${plot[@]}" --out-dir "$out_dir" > "$out_dir/figures.txt" || return 1
  local pngs
  mapfile -t pngs < "$out_dir/figures.txt"
  if [ "$geodetic" = 1 ]; then
    # The route as a Slocum flies it (docs/guidance.md); exit 3: the goal not reached, still drawn.
    echo "== $name: the route flown by the Slocum guidance model"
    local guided_status=0
    "$auvplan" evaluate "$mission" "$out_dir/result.xml" --guidance slocum --json \
        > "$out_dir/guided.json" || guided_status=$?
    if [ "$guided_status" != 0 ] && [ "$guided_status" != 3 ]; then return 1; fi
    MPLBACKEND=Agg "$python" tools/plot_guided.py "$out_dir/guided.json" "$out_dir/guided.png" > /dev/null || return 1
    pngs+=("$out_dir/guided.png")
  fi
  summary+=("$name ($((SECONDS - t0)) s):")
  summary+=("  route:         $(describe "$out_dir/summary.json")")
  summary+=("  straight line: $straight_text")
  local png
  for png in "${pngs[@]}"; do
    summary+=("  $(absolute "$png")")
  done
  if [ "$geodetic" = 1 ]; then
    summary+=("  exports:       $(absolute "$out_dir/exports")/ ($(find "$out_dir/exports" -type f | wc -l) files)")
  fi
}

# A mission with <scenarios>: the robust route, each scenario's own optimum,
# each flown in every scenario (the regret table) and the plot.
run_scenarios_example() {  # NAME MISSION OUT_DIR
  mkdir -p "$3" || return 1
  rm -f "$3"/*.png "$3"/*.json "$3"/regret.*
  MPLBACKEND=Agg "$python" tools/robust_regret.py --auvplan "$auvplan" --mission "$2" --out-dir "$3" || return 1
}

absolute() { case "$1" in /*) echo "$1" ;; *) echo "$root/$1" ;; esac; }

for name in "${examples[@]}"; do
  if ! run_example "$name"; then
    failed+=("$name")
  fi
done

echo
echo "== summary"
for line in "${summary[@]}"; do
  echo "$line"
done
echo "took $((SECONDS - started)) s in all"
if [ "${#failed[@]}" -ne 0 ]; then
  echo "run-examples: failed: ${failed[*]}" >&2
  exit 1
fi
