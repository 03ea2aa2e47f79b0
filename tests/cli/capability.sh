#!/usr/bin/env bash
# mobshift capability: the shipped module's Level 1 polar (CSV columns, 36 directions,
# symmetric port/starboard, a bus out takes rows off), the SVG polar, no gnuplot, and
# the errors (unknown failure name, a malformed one, no module).
# $1 = mobshift binary, $2 = source dir, $3 = scratch dir.
set -euo pipefail
bin=$1 src=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
mod="$src/models/mob/module.yaml"

"$bin" capability "$mod" --out "$out/intact" > "$out/intact.txt"
"$bin" capability "$mod" --failure bus:A --out "$out/bus" > "$out/bus.txt"
python3 - "$out/intact/capability.csv" "$out/bus/capability.csv" <<'PY'
import csv, sys
def rows(p):
    r = list(csv.reader(open(p)))
    assert r[0] == ["direction[deg]", "highest_row[-]", "wind[m/s]", "hs[m]", "tp[s]",
                    "current[m/s]", "utilisation[-]"], r[0]
    return [[float(x) for x in row] for row in r[1:]]
a, b = rows(sys.argv[1]), rows(sys.argv[2])
assert len(a) == 36 and [r[0] for r in a] == [10.0 * i for i in range(36)]
for i in range(36):
    # dp-8az and the hull are symmetric port/starboard: d and 360 - d agree
    j = (36 - i) % 36
    assert a[i][1] == a[j][1], (i, a[i], a[j])
    assert abs(a[i][6] - a[j][6]) < 1e-3, (i, a[i], a[j])
    assert 0 < a[i][6] <= 1 + 1e-9
    assert b[i][1] <= a[i][1]
assert sum(r[1] for r in b) < sum(r[1] for r in a)
PY
grep -q "<svg" "$out/intact/capability.svg"
grep -q "highest Beaufort number held" "$out/intact/capability.svg"
test "$(grep -c . "$out/intact.txt")" -eq 38

# no gnuplot: the table and CSV, no SVG, and it says so
"$bin" capability "$mod" --gnuplot /nonexistent/gnuplot --out "$out/nogp" > /dev/null 2> "$out/nogp.err"
test -f "$out/nogp/capability.csv" && test ! -e "$out/nogp/capability.svg"
test ! -e "$out/nogp/capability.svg.part"
grep -q "no capability.svg" "$out/nogp.err"

# errors: a name the DP file lacks (1), a malformed failure and no module (2)
set +e
"$bin" capability "$mod" --failure thr:nope > /dev/null 2> "$out/e1"; r1=$?
"$bin" capability "$mod" --failure gen:A > /dev/null 2> "$out/e2"; r2=$?
"$bin" capability > /dev/null 2> "$out/e3"; r3=$?
set -e
test $r1 -eq 1 && grep -q "no such thruster" "$out/e1"
test $r2 -eq 2 && grep -q "bus:NAME" "$out/e2"
test $r3 -eq 2 && grep -q "usage" "$out/e3"
# Level 3: short runs; the CSV gains the time-domain columns, the polar its second curve,
# and each direction's answer is a row of the table with its runs counted
"$bin" capability "$mod" --level 3 --duration 100s --warmup=50s --out "$out/l3" > "$out/l3.txt" 2> "$out/l3.err"
head -1 "$out/l3/capability.csv" | grep -q ",l3_highest_row\[-\],l3_beaufort\[-\],l3_max_radial\[m\],l3_max_heading\[deg\],l3_runs\[-\]$"
grep -q "Level 3 (time domain)" "$out/l3/capability.svg"
grep -q "Level 3 100%" "$out/l3.err"
/usr/bin/python3 - "$out/l3/capability.csv" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))[1:]
assert len(rows) == 36
for r in rows:
    h3, b3, rad, hdg, runs = int(r[7]), int(r[8]), float(r[9]), float(r[10]), int(r[11])
    assert -1 <= h3 <= 11 and (b3 == h3 if h3 >= 0 else b3 == -1), r  # DNV rows are Beaufort 0..11
    assert 3 <= runs <= 4, r  # bisection over 12 rows
    assert h3 < 0 or (0 <= rad <= 10 and 0 <= hdg <= 2), r  # the default limits
PY
set +e
"$bin" capability "$mod" --duration 100s > /dev/null 2> "$out/e4"; r4=$?
"$bin" capability "$mod" --level 2 > /dev/null 2> "$out/e5"; r5=$?
"$bin" capability "$mod" --level 3 --duration 100s --warmup 100s > /dev/null 2> "$out/e6"; r6=$?
set -e
test $r4 -eq 2 && grep -q "for --level 3" "$out/e4"
test $r5 -eq 2 && grep -q "1 or 3" "$out/e5"
test $r6 -eq 2 && grep -q "shorter than the duration" "$out/e6"
echo "capability.sh: ok"
