#!/usr/bin/env bash
# Table outputs read as they are by pandas (or Python's csv module where pandas is not
# installed) and json: `shift --dump` of several types is one tidy table (long format
# t[s],type,id,variable,unit,value) starting at t = 0, equal to the wide tables of each
# type; `hydro info --json` pairs each period with its frequency; every CSV header of
# simulate, run (one module and a MOB), capability and export says its units.
# $1 = mobshift binary, $2 = source dir, $3 = scratch dir.
set -u
bin=$1 src=$2 dir=$3
rm -rf "$dir"
mkdir -p "$dir"
cd "$dir" || exit 1
fail=0
die() { echo "FAIL: $*" >&2; fail=1; }
m=$src/models/mob
# Debian's Python, where python3-pandas is (scripts/deps.sh); another python3 else
py=/usr/bin/python3
[ -x "$py" ] || py=python3

# two types: a lead vehicle at 10 m/s (x = 10 t exactly under RK4: x' is constant) and
# two cars following it
cat > convoy.hs <<'EOF'
global Lead lead := create(Lead);
type Lead { output continuous number x := 0, v := 10;
  discrete cruise { x' = v; v' = 0 }; }
global set(Car) cars := {create(Car, x := -30), create(Car, x := -60)};
type Car { output continuous number x, v := 10;
  discrete follow { x' = v; v' = 0.5 * (x(lead) - x - 30) + 0.8 * (v(lead) - v) }; }
EOF
"$bin" shift convoy.hs --code bytecode --step 0.1 --until 2 --quiet --dump long.csv ||
  die "shift --dump of two types"
head -1 long.csv | grep -qx 't\[s\],type,id,variable,unit,value' || die "long header: $(head -1 long.csv)"
"$bin" shift convoy.hs --code bytecode --step 0.1 --until 2 --quiet --dump lead.csv \
  --dump-vars Lead.x,Lead.v || die "wide dump of Lead"
"$bin" shift convoy.hs --code bytecode --step 0.1 --until 2 --quiet --dump car.csv \
  --dump-format wide --dump-vars Car.x,Car.v || die "wide dump of Car"
"$bin" shift convoy.hs --code bytecode --step 0.1 --until 2 --quiet --dump l2.csv \
  --dump-format long --dump-vars Lead.x || die "long dump of one type"
head -1 l2.csv | grep -qx 't\[s\],type,id,variable,unit,value' || die "--dump-format long: $(head -1 l2.csv)"
"$bin" shift convoy.hs --code bytecode --until 1 --quiet --dump w.csv --dump-format wide 2> err.txt
[ $? -eq 2 ] || die "--dump-format wide of two types: not a usage error"
grep -qF "wide holds one type, and 2 are dumped" err.txt || die "wide of two types: $(cat err.txt)"
[ ! -e w.csv ] || die "a refused dump left w.csv"

"$py" - long.csv lead.csv car.csv <<'PY' || die "the tidy dump does not read back"
import csv, math, sys
try:
    import pandas as pd
except ImportError:
    pd = None

def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))

long_path, lead_path, car_path = sys.argv[1:]
if pd is not None:  # the table as pandas reads it, pivoted back to one column per variable
    d = pd.read_csv(long_path)
    assert list(d.columns) == ["t[s]", "type", "id", "variable", "unit", "value"], d.columns
    wide = d.pivot_table(index=["type", "id", "t[s]"], columns="variable", values="value")
    assert len(wide) == 3 * 21, len(wide)
    lead = pd.read_csv(lead_path)
    got = wide.loc["Lead"].reset_index()
    assert (got["x"].to_numpy() == lead["x"].to_numpy()).all()
long = rows(long_path)
# t = 0 first: every component's every variable, before any step
t0 = [r for r in long if float(r["t[s]"]) == 0]
assert {(r["type"], r["id"], r["variable"]) for r in t0} == {
    ("Lead", "0", "x"), ("Lead", "0", "v"), ("Car", "0", "x"), ("Car", "0", "v"),
    ("Car", "1", "x"), ("Car", "1", "v")}, t0
assert long[0]["t[s]"] == "0", long[0]
value = {(r["type"], r["id"], r["variable"], float(r["t[s]"])): float(r["value"]) for r in long}
assert {value[("Car", i, "x", 0.0)] for i in "01"} == {-30, -60}  # the initial values
# known answer: x = 10 t for the lead (constant speed, exact for RK4 up to rounding)
for k in range(21):
    t = round(0.1 * k, 10)
    key = [x for x in value if x[:3] == ("Lead", "0", "x") and abs(x[3] - t) < 1e-9]
    assert len(key) == 1 and abs(value[key[0]] - 10 * t) < 1e-9, (t, key)
# the long table holds exactly the wide tables' values (same %.17g text)
for path, typ in ((lead_path, "Lead"), (car_path, "Car")):
    for r in rows(path):
        for var in ("x", "v"):
            assert value[(typ, r["id"], var, float(r["t[s]"]))] == float(r[var]), (typ, r)
    assert rows(path)[0]["t[s]"] == "0"
PY

# hydro info --json: periods and frequencies paired, as arrays and as objects
"$bin" hydro info "$src/models/hydro/semisub/semisub" --json > h.json || die "hydro --json"
"$py" - h.json <<'PY' || die "hydro --json: periods and frequencies not paired"
import json, math, sys
d = json.load(open(sys.argv[1]))
f = d["frequencies"]
assert len(f) == len(d["periods_s"]) == len(d["omega_rad_s"]) == 29
for i, x in enumerate(f):
    assert set(x) == {"period_s", "omega_rad_s"}, x
    assert x["period_s"] == d["periods_s"][i] and x["omega_rad_s"] == d["omega_rad_s"][i]
    assert abs(x["period_s"] * x["omega_rad_s"] - 2 * math.pi) < 1e-8, x
# semisub.1: the first period of the run is 4.5 s, omega = 2 pi / 4.5 = 1.3962634 rad/s
assert f[0]["period_s"] == 4.5 and abs(f[0]["omega_rad_s"] - 1.396263402) < 1e-9
assert all(a["period_s"] < b["period_s"] for a, b in zip(f, f[1:]))
PY

# every CSV header names its units: name[unit] in each column of the tables, a unit
# column in the summaries
"$bin" simulate "$m/module.yaml" --env "$m/env-test.yaml" --duration 10 --quiet --out sim > /dev/null || die simulate
"$bin" run "$m/module.yaml" --env "$m/env-test.yaml" --duration 10 --warmup 0 --quiet --out run > /dev/null || die run
"$bin" run "$m/mob-3.yaml" --env "$m/env-test.yaml" --duration 4 --warmup 0 --quiet --out mob > /dev/null || die "run MOB"
"$bin" capability "$m/module.yaml" --quiet --out cap --gnuplot /nonexistent/gnuplot > /dev/null 2>&1 || die capability
"$py" - sim/timeseries.csv run/timeseries.csv mob/module_m1.csv mob/bridge_1.csv cap/capability.csv <<'PY' || die "a CSV header without units"
import csv, re, sys
for path in sys.argv[1:]:
    with open(path, newline="") as f:
        header = next(csv.reader(f))
    bad = [c for c in header if not re.fullmatch(r"[A-Za-z0-9_.]+\[[^\]]+\]", c)]
    assert not bad, (path, bad[:5])
PY
for f in sim/summary.csv run/summary.csv mob/summary.csv; do
  head -1 "$f" | tr ',' '\n' | grep -qx unit || die "$f: no unit column: $(head -1 "$f")"
done

[ $fail -eq 0 ] && echo "cli tables: ok"
exit $fail
