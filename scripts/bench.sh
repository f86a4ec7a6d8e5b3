#!/usr/bin/env bash
# The microbenchmarks as a run that a later run can be compared with (docs/benchmarks.md).
#
#   scripts/bench.sh OUT [REGEX]        run build/benchmarks/*_bench (those whose name matches
#                                       REGEX), each writing OUT/<name>.json
#   scripts/bench.sh --compare OLD NEW  compare two such runs: Google Benchmark's compare.py
#                                       (Debian libbenchmark-tools) on each pair of files,
#                                       then every counter named *_ratio* (the
#                                       floor ratios, which are what to compare across machines)
#
# BUILD_DIR overrides build/; BENCH_ARGS adds arguments to every benchmark (e.g.
# BENCH_ARGS=--benchmark_min_time=0.1 for a quick run). A run on a loaded machine is noise:
# absolute times drift with the machine, the ratios against a floor measured in the same run
# much less.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${BUILD_DIR:-"$root/build"}
compare_py=/usr/share/benchmark/compare.py

ratios() {  # the ratio counters of one JSON file, "name counter value" per line
  /usr/bin/python3 - "$1" <<'PY'
import json, sys
for b in json.load(open(sys.argv[1])).get("benchmarks", []):
    for key, value in b.items():
        if ("_ratio" in key or key.startswith("ratio")) and isinstance(value, (int, float)):
            print(f"{b['name']} {key} {value:.3f}")
PY
}

if [[ ${1:-} == --compare ]]; then
  [[ $# -eq 3 ]] || { echo "usage: $0 --compare OLD_DIR NEW_DIR" >&2; exit 2; }
  old=$2 new=$3
  [[ -f $compare_py ]] || { echo "$compare_py missing: apt-get install libbenchmark-tools" >&2; exit 1; }
  shopt -s nullglob
  for f in "$new"/*.json; do
    name=$(basename "$f")
    if [[ ! -f $old/$name ]]; then echo "== $name: not in $old"; continue; fi
    echo "== $name"
    /usr/bin/python3 "$compare_py" --no-color benchmarks "$old/$name" "$f" | tail -n +2
    join -j1 <(ratios "$old/$name" | awk '{print $1"/"$2, $3}' | sort) \
             <(ratios "$f" | awk '{print $1"/"$2, $3}' | sort) |
      awk 'BEGIN {h = 0} {if (!h) {printf "%-60s %8s %8s\n", "ratio counter", "old", "new"; h = 1}
           printf "%-60s %8s %8s\n", $1, $2, $3}'
  done
  exit 0
fi

[[ $# -ge 1 && $# -le 2 ]] || { echo "usage: $0 OUT_DIR [REGEX] | $0 --compare OLD NEW" >&2; exit 2; }
out=$1 regex=${2:-.}
mkdir -p "$out"
ran=0
for bin in "$build_dir"/benchmarks/*_bench; do
  name=$(basename "$bin")
  [[ $name =~ $regex ]] || continue
  echo "== $name" >&2
  # shellcheck disable=SC2086
  "$bin" --benchmark_out="$out/$name.json" --benchmark_out_format=json ${BENCH_ARGS:-} >&2
  ran=$((ran + 1))
done
[[ $ran -gt 0 ]] || { echo "no benchmark in $build_dir/benchmarks matches '$regex' (build first)" >&2; exit 1; }
echo "$ran benchmark(s) written to $out" >&2
