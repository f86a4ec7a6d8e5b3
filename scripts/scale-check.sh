#!/usr/bin/env bash
# The hand-scale estimate (issue 19 §5) on benchmark sequences: tracks each sequence of each
# SET with --hand-scale auto (no scale given), prints the estimated and the true scale, the
# frame it froze at, and the combined error against tracking with the true scale.
#   bash scripts/scale-check.sh OUT SET... [-- TRACK_FLAGS]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
hotrack=${HOTRACK:-"${BUILD_DIR:-$root/build}/bin/hotrack"}
out=$1; shift
sets=(); flags=()
while [ $# -gt 0 ]; do
  if [ "$1" = "--" ]; then shift; flags=("$@"); break; fi
  sets+=("$1"); shift
done
mkdir -p "$out"
for set in "${sets[@]}"; do
  name=$(basename "$set")
  for seq in "$set"/*/; do
    s=$(basename "$seq")
    [ -f "$seq/sequence.yaml" ] || continue
    "$hotrack" track "$seq" --out "$out/$name/auto/$s" --quiet --overlay-every 0 \
      --hand-scale auto "${flags[@]}" > /dev/null
    if [ "${WITH_TRUE:-1}" = 1 ]; then
      "$hotrack" track "$seq" --out "$out/$name/true/$s" --quiet --overlay-every 0 \
        "${flags[@]}" > /dev/null
    fi
  done
  for mode in auto true; do
    [ -d "$out/$name/$mode" ] && "$hotrack" eval "$set" "$out/$name/$mode" \
      --json "$out/$name/$mode.json" > /dev/null
  done
done
/usr/bin/python3 - "$out" "${sets[@]}" <<'PY'
import json, os, re, sys
out = sys.argv[1]
rows, within = [], 0
for set_dir in sys.argv[2:]:
    name = os.path.basename(set_dir.rstrip("/"))
    for s in sorted(os.listdir(set_dir)):
        y = os.path.join(set_dir, s, "sequence.yaml")
        if not os.path.exists(y):
            continue
        truth = float(re.search(r"scale:\s*([0-9.eE+-]+)", open(y).read()).group(1))
        d = json.load(open(os.path.join(out, name, "auto", s, "summary.json")))
        est = d["hand_scale"]
        rel = est / truth - 1
        within += abs(rel) <= 0.05
        rows.append((name, s, truth, est, rel, d["hand_scale_frozen_frame"]))
for r in rows:
    print(f"{r[0]:<14} {r[1]:<10} true {r[2]:.3f}  estimated {r[3]:.3f}  {100*r[4]:+6.1f} %  frozen at {r[5]}")
print(f"within 5 %: {within} of {len(rows)}")
for set_dir in sys.argv[2:]:
    name = os.path.basename(set_dir.rstrip("/"))
    res = {}
    for mode in ("auto", "true"):
        p = os.path.join(out, name, mode + ".json")
        if os.path.exists(p):
            res[mode] = json.load(open(p))["combined_mm"]
    print(f"{name}: combined mm, estimated scale {res.get('auto')}, true scale {res.get('true')}")
PY
