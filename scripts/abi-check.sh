#!/usr/bin/env bash
# The ABI rule of docs/api.md ("Version"), checked with libabigail (Debian abigail-tools):
#   scripts/abi-check.sh BASELINE.abi[.xz] LIBRARY.so PUBLIC_HEADERS_DIR
# BASELINE.abi is the last release's ABI (abi/, made by scripts/abi-dump.sh, xz-compressed
# there: abidw's XML of libhotrack is 70 MB, mostly Eigen's and OpenCV's types); LIBRARY.so is
# the library just built, with DWARF (the build adds -g to the library's objects for this).
# Passes when the ABI is unchanged or only grew (new functions), or when the SONAME differs
# from the release's (the version was bumped, as the rule asks for any other change). Fails,
# printing abidiff's report, when the ABI changed in any other way (a struct grew or lost a
# field, a function went, a vtable moved) under the release's SONAME. Exit 2: cannot check.
set -uo pipefail

if [ $# -ne 3 ]; then
  echo "usage: $0 BASELINE.abi[.xz] LIBRARY.so PUBLIC_HEADERS_DIR" >&2
  exit 2
fi
baseline=$1 library=$2 headers=$3
for f in "$baseline" "$library"; do
  [ -f "$f" ] || { echo "abi-check: $f: no such file" >&2; exit 2; }
done
[ -d "$headers" ] || { echo "abi-check: $headers: not a directory" >&2; exit 2; }
command -v abidiff >/dev/null || { echo "abi-check: abidiff not found (abigail-tools)" >&2; exit 2; }

if [[ "$baseline" == *.xz ]]; then
  plain=$(mktemp --suffix=.abi)
  trap 'rm -f "$plain"' EXIT
  xz -dc "$baseline" >"$plain" || { echo "abi-check: $baseline: not an xz file" >&2; exit 2; }
  baseline=$plain
fi

old_soname=$(sed -n "s/.*<abi-corpus [^>]*soname='\([^']*\)'.*/\1/p" "$baseline" | head -n1)
new_soname=$(readelf -d "$library" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
if [ -z "$old_soname" ] || [ -z "$new_soname" ]; then
  echo "abi-check: no SONAME read (baseline '$old_soname', library '$new_soname')" >&2
  exit 2
fi
if ! readelf -S "$library" | grep -q '\.debug_info'; then
  echo "abi-check: $library has no DWARF (.debug_info): build it with -g" >&2
  exit 2
fi

# No --headers-dir2: the baseline holds only the public headers' types already, and without
# its locations (abi-dump.sh drops them, so it does not name a build tree) abidiff would
# filter every change out.
report=$(abidiff --no-added-syms "$baseline" "$library" 2>&1)
status=$?
if [ $((status & 1)) -ne 0 ]; then
  printf '%s\n' "$report"
  echo "abi-check: abidiff failed (exit $status)" >&2
  exit 2
fi
if [ "$old_soname" != "$new_soname" ]; then
  printf '%s\n' "$report" | grep 'changes summary' || true
  echo "abi-check: SONAME $old_soname -> $new_soname: the version was bumped, any ABI change is" \
       "allowed (abidiff exit $status)"
  exit 0
fi
if [ "$status" -eq 0 ]; then
  echo "abi-check: $new_soname: the ABI is the release's, or only grew"
  exit 0
fi
printf '%s\n' "$report"
echo "abi-check: the ABI changed under the release's SONAME $new_soname (abidiff exit $status):" \
     "bump the minor version (include/hotrack/version.h, docs/api.md 'Version') or undo the change"
exit 1
