#!/bin/sh
# Regenerate the XFOIL polars of the example aircraft (see aircraft/README.md).
# Needs the Debian packages `xfoil` and `xvfb` (`apt-get install xfoil xvfb`): XFOIL aborts at
# ASEQ without an X display, and switching its graphics off crashes it, so it runs under a
# virtual display.
# Each command script xfoil/<name>.in writes <name>.txt (PACC polar save). XFOIL runs in a
# scratch folder, so a committed polar is never appended to (PACC appends to an existing file)
# and stray dumps (XFOIL writes `:00.bl` and the like) stay out of the repository; the new
# polar replaces <name>.txt only when XFOIL finished within the time limit and wrote data rows.
# Usage: make_polars.sh            (all of xfoil/*.in)
#        make_polars.sh NAME...    (only those, e.g. naca4412_re3.0e5)
# XFOIL_TIMEOUT (seconds, default 120) bounds each run: at some Re XFOIL loops forever near
# stall (seen at α ≈ 11.5°).
set -eu
cd "$(dirname "$0")"
here=$(pwd)
limit=${XFOIL_TIMEOUT:-120}
command -v xfoil >/dev/null 2>&1 || { echo "xfoil not found: apt-get install xfoil xvfb" >&2; exit 1; }
command -v xvfb-run >/dev/null 2>&1 || { echo "xvfb-run not found: apt-get install xvfb" >&2; exit 1; }
if [ $# -eq 0 ]; then
    set -- $(for s in xfoil/*.in; do basename "$s" .in; done)
fi
scratch=$(mktemp -d "${TMPDIR:-/tmp}/make_polars.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
status=0
for name in "$@"; do
    script="$here/xfoil/$name.in"
    test -f "$script" || { echo "no command script xfoil/$name.in" >&2; status=1; continue; }
    echo "xfoil < xfoil/$name.in -> $name.txt" >&2
    log="$scratch/$name.log"
    if ! (cd "$scratch" && timeout "$limit" xvfb-run -a xfoil < "$script" > "$log" 2>&1); then
        echo "XFOIL failed or ran past ${limit} s on $name; $name.txt left as it was. Last lines:" >&2
        tail -n 5 "$log" >&2 || true
        status=1
        continue
    fi
    # data rows of a PACC file start with a number after the dashed header line
    if ! grep -Eq '^ *-?[0-9]+\.[0-9]+ ' "$scratch/$name.txt" 2>/dev/null; then
        echo "XFOIL wrote no converged point for $name; $name.txt left as it was" >&2
        status=1
        continue
    fi
    mv "$scratch/$name.txt" "$here/$name.txt"
done
exit $status
