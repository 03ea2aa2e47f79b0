#!/usr/bin/env bash
# mobshift plot: the standard figures of a one-module run (the shipped module in sea state
# 5, 15 min, thruster fp1 stopped at 8 min) and of the shipped MOB (mob-3.yaml, 6 min):
# every figure its data allow exists and is valid SVG (python3's XML parser), the mode
# change is in the time axes' legend, the data gnuplot read after the warm-up (its stats,
# ranges.csv) have the summary's maxima (radial and heading error, power; a bridge's
# relative vertical motion), PNG output, no figure of a previous plot left, and the
# errors: usage (exit 2), no run, a bad CSV (file:line:col), no gnuplot (exit 1, no
# figure written).
# $1 = mobshift binary, $2 = source dir, $3 = scratch dir.
set -u
bin=$1 src=$(cd "$2" && pwd) dir=$3
rm -rf "$dir"
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
fail=0
die() { echo "FAIL: $*" >&2; fail=1; }
m=$src/models/mob

"$bin" --help | grep -q '^  plot ' || die "plot missing from mobshift --help"
"$bin" plot --help | grep -q -- '--format' || die "plot --help"
"$bin" plot > /dev/null 2>&1
[ $? -eq 2 ] || die "plot without a run: not a usage error"
"$bin" plot "$dir" --format jpg > /dev/null 2>&1
[ $? -eq 2 ] || die "--format jpg accepted"
"$bin" plot "$dir" --bogus > /dev/null 2>&1
[ $? -eq 2 ] || die "unknown option: not a usage error"
"$bin" plot "$dir/none" 2> "$dir/err"
[ $? -eq 1 ] && grep -q 'holds no run' "$dir/err" || die "no run: $(cat "$dir/err")"

cat > "$dir/fail.yaml" <<EOF
kind: scenario
name: fp1 stops at 8 min
ramp: 2min
commands:
  - {at: 8min, command: fail, target: fp1, failure: stopped}
EOF
"$bin" run "$m/module.yaml" --env "$m/env-ss5.yaml" --scenario "$dir/fail.yaml" --duration 15min \
  --warmup 5min --out "$dir/one" --quiet > /dev/null 2> "$dir/err" || die "run: $(cat "$dir/err")"
"$bin" plot "$dir/one" --model "$m/module.yaml" --env "$m/env-ss5.yaml" 2> "$dir/err" ||
  die "plot: $(cat "$dir/err")"
grep -q '11 figures (svg)' "$dir/err" || die "plot said: $(cat "$dir/err")"
ls "$dir/one/plots"/*.part > /dev/null 2>&1 && die "a .part left in the plots"

# --- a MOB run: 3 modules x 11 figures, 2 bridges
"$bin" run "$m/mob-3.yaml" --env "$m/env-ss5.yaml" --duration 6min --warmup 2min \
  --out "$dir/mob" --quiet > /dev/null 2> "$dir/err" || die "MOB run: $(cat "$dir/err")"
"$bin" plot "$dir/mob" -o "$dir/mobplots" --model "$m/mob-3.yaml" --env "$m/env-ss5.yaml" \
  2> "$dir/err" || die "MOB plot: $(cat "$dir/err")"
grep -q '35 figures (svg)' "$dir/err" || die "MOB plot said: $(cat "$dir/err")"

python3 - "$dir" <<'EOF' || fail=1
import csv, sys, xml.etree.ElementTree as ET
d = sys.argv[1]
errors = []
KINDS = ["pose", "errors", "footprint", "heading", "forces", "loads", "thrust", "azimuth", "power",
         "buses", "spectra"]

def svg(path, texts=()):
    try:
        root = ET.parse(path).getroot()
    except Exception as e:  # not XML, or missing
        errors.append(f"{path}: {e}")
        return
    if not root.tag.endswith("svg"):
        errors.append(f"{path}: root {root.tag}")
    body = " ".join(t for t in root.itertext())
    for t in texts:
        if t not in body:
            errors.append(f"{path}: no text {t!r}")

def summary(path):
    return {r["metric"]: float(r["value"]) for r in csv.DictReader(open(path))}

def ranges(path):
    return {(r["figure"], r["column"]): (float(r["min"]), float(r["max"]))
            for r in csv.DictReader(open(path))}

def close(a, b, what, rel=1e-7):
    if not abs(a - b) <= rel * max(abs(b), 1e-12):
        errors.append(f"{what}: plotted {a!r}, summary {b!r}")

# one module: the figures, the failure in the time axes' legend, the summary's maxima
for k in KINDS:
    svg(f"{d}/one/plots/{k}.svg", ("mode change",) if k in ("errors", "thrust") else ())
svg(f"{d}/one/plots/spectra.svg", ("RAO prediction", "runway_centre z"))
s, r = summary(f"{d}/one/summary.csv"), ranges(f"{d}/one/plots/ranges.csv")
close(r[("errors", "error_radial[m]")][1], s["radial_error_max"], "radial error max")
close(r[("heading", "error_heading[deg]")][1], s["heading_error_max"], "heading error max")
close(r[("power", "power_total[W]")][1], s["power_max"], "power max")

# the MOB: every module's figures, the bridges', the summary's figures per module and bridge
for mod in ("m1", "m2", "m3"):
    for k in KINDS:
        svg(f"{d}/mobplots/{mod}_{k}.svg")
for b in ("bridge_1", "bridge_2"):
    svg(f"{d}/mobplots/{b}_motion.svg", ("tolerance", "rel_vertical"))
s, r = summary(f"{d}/mob/summary.csv"), ranges(f"{d}/mobplots/ranges.csv")
for mod in ("m1", "m2", "m3"):
    close(r[(f"{mod}_errors", "error_radial[m]")][1], s[f"{mod}.radial_error_max"], mod)
for b in ("bridge_1", "bridge_2"):
    lo, hi = r[(f"{b}_motion", "rel_vertical[m]")]
    close(max(-lo, hi), s[f"{b}.rel_vertical_max"], b)
for e in errors:
    print("FAIL:", e, file=sys.stderr)
sys.exit(1 if errors else 0)
EOF

# --- PNG
"$bin" plot "$dir/one" -o "$dir/png" --format png 2> "$dir/err" || die "png: $(cat "$dir/err")"
for k in pose errors footprint; do
  head -c 8 "$dir/png/$k.png" | od -An -c | grep -q 'P   N   G' || die "$k.png is not a PNG"
done
[ -e "$dir/png/spectra.png" ] && die "spectra drawn without --model"

# --- errors: a bad CSV, no gnuplot
mkdir -p "$dir/bad"
printf 't[s],x[m]\n0,1\n0.5,zz\n' > "$dir/bad/timeseries.csv"
"$bin" plot "$dir/bad" 2> "$dir/err"
[ $? -eq 1 ] && grep -q 'timeseries.csv:3:5: field 2 (x\[m\]) is not a number' "$dir/err" ||
  die "bad CSV: $(cat "$dir/err")"
"$bin" plot "$dir/one" -o "$dir/nognu" --gnuplot "$dir/no-such-gnuplot" 2> "$dir/err"
[ $? -eq 1 ] && grep -q 'cannot run .*no-such-gnuplot' "$dir/err" || die "no gnuplot: $(cat "$dir/err")"
[ -n "$(ls -A "$dir/nognu" 2> /dev/null)" ] && die "a failed plot left files: $(ls "$dir/nognu")"

# --- nothing stale: again without --model, the old spectra figure goes
"$bin" plot "$dir/one" 2> "$dir/err" || die "second plot: $(cat "$dir/err")"
[ -e "$dir/one/plots/spectra.svg" ] && die "a previous plot's spectra.svg left beside the new figures"
[ -e "$dir/one/plots/pose.svg" ] || die "second plot: no pose.svg"

[ $fail -eq 0 ] && echo "plot: ok"
exit $fail
