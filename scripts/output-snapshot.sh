#!/usr/bin/env bash
# Writes every output a user sees from every bundled scenario into one folder, with the fields that
# vary from run to run (wall times, rates, memory) removed, so that two builds can be compared byte
# for byte:
#
#   scripts/output-snapshot.sh BIN_BEFORE /tmp/before
#   scripts/output-snapshot.sh BIN_AFTER  /tmp/after
#   diff -r /tmp/before /tmp/after && echo identical
#
# Per scenario: `run` on the CPU in f64 and on cpu-simd (runs.csv, cells.csv, summary.json), `check`
# (the resolved scenario), `fit` on the f64 sweep (every text and CSV it writes; SVG and HTML too,
# minus their timestamps) and, for the scenarios given in TRACES, a `trace`. The heavy-duty study
# (120 000 runs) is run as its first shard of 400 only. Set GPU=1 to add `run --backend gpu`.
# Needs jq. Run from the repository root.
set -euo pipefail
bin=$(realpath "$1")
out=$2
mkdir -p "$out"
out=$(realpath "$out")
cd "$(dirname "$0")/.."

strip_summary() { # the fields that measure this machine, not the model
  jq -S 'del(.timings_s, .vehicle_steps_per_s, .peak_rss_bytes, .device, .chunk_runs, .chunks)' "$1"
}

for scen in scenarios/*.toml; do
  name=$(basename "$scen" .toml)
  extra=()
  [[ $name == heavy_duty_study ]] && extra=(--shard 0/400)
  "$bin" check "$scen" >"$out/$name.check.toml"
  backends=(cpu cpu-simd)
  [[ ${GPU:-0} == 1 ]] && backends+=(gpu)
  for be in "${backends[@]}"; do
    d="$out/$name.$be"
    work=$(mktemp -d)
    "$bin" run "$scen" --backend "$be" --out "$work" --quiet "${extra[@]}"
    mkdir -p "$d"
    cp "$work/runs.csv" "$work/cells.csv" "$d/"
    strip_summary "$work/summary.json" >"$d/summary.json"
    if [[ $be == cpu ]]; then
      fitdir="$d/fit"
      if "$bin" fit "$work" --out "$work/fit" --bootstrap 20 >"$d/fit.stdout" 2>"$d/fit.stderr"; then
        echo "exit 0" >>"$d/fit.stdout"
      else
        echo "exit $?" >>"$d/fit.stdout"
      fi
      if [[ -d $work/fit ]]; then
        mkdir -p "$fitdir"
        for f in "$work"/fit/*; do
          # drop timestamps and the temporary folder's name wherever a file prints them
          sed -E -e "s#$work#WORK#g" -e "/integration time/d" -e 's/[0-9]{4}-[0-9]{2}-[0-9]{2}[T ][0-9:.]+Z?( UTC)?/TIME/g' "$f" >"$fitdir/$(basename "$f")"
        done
      fi
      sed -i -e "s#$work#WORK#g" "$d/fit.stdout" "$d/fit.stderr"
    fi
    rm -rf "$work"
  done
done

# one trace per maneuver kind, with its stderr (events)
trace() {
  local scen=$1 v=$2 swa=$3 name
  name=$(basename "$scen" .toml)
  "$bin" trace "$scen" --speed "$v" --swa "$swa" --every 10 --out "$out/$name.trace.csv" 2>"$out/$name.trace.stderr"
}
trace scenarios/suv_fishhook.toml 22.352 450
trace scenarios/heavy_duty_ramp.toml 10 630
trace scenarios/eger_curb_trip.toml 0 0
trace scenarios/jeep_launch.toml 0 0
echo "snapshot of $bin in $out"
