#!/usr/bin/env bash
# Issue 9, class 4: numbers from the command line. Step counts and durations from user
# numbers are checked for overflow (--dt 1e-300, --duration 1e30, --steps
# 99999999999999999999 are errors, exit 2, before anything runs); a duration that is not
# a whole number of steps is refused by simulate and run and reached exactly by shift
# --until (last step shortened); negative, NaN, inf, hex and trailing garbage are clear
# errors; `hydro info` with extreme --scale/--ulen/--period/--rho/--g gives an error or
# valid JSON (python3 -m json.tool), never a half or non-finite JSON, whatever bytes
# the path holds.
# $1 = mobshift binary, $2 = source dir, $3 = scratch dir.
set -u
bin=$1
src=$2
dir=$3
rm -rf "$dir"
mkdir -p "$dir"
fail=0
die() { echo "FAIL: $*" >&2; fail=1; }
mod=$src/models/mob/module.yaml
env=$src/models/mob/env-test.yaml
hull=$src/models/hydro/semisub/semisub
cat > "$dir/osc.hs" <<'EOF'
type Osc {
  output continuous number x := 1, v := 0;
  discrete run { x' = v; v' = -x };
}
global Osc o := create(Osc);
EOF

# refused CMD OPTION VALUE NEEDLE: `mobshift CMD ... OPTION VALUE` exits 2 at once with
# NEEDLE on stderr and nothing on stdout.
refused() {
  local cmd=$1 opt=$2 val=$3 needle=$4 base
  case $cmd in
    simulate) base=("$mod" --env "$env" --quiet) ;;
    run) base=("$mod" --env "$env" --quiet --warmup 0) ;;
    shift) base=("$dir/osc.hs" --code bytecode --quiet) ;;
  esac
  local out
  out=$(timeout 20 "$bin" "$cmd" "${base[@]}" "$opt" "$val" 2> "$dir/err")
  local rc=$?
  [ $rc -eq 2 ] || die "$cmd $opt '$val': exit $rc, want 2 ($(head -2 "$dir/err"))"
  [ -z "$out" ] || die "$cmd $opt '$val': printed $out"
  grep -qF -- "$needle" "$dir/err" || die "$cmd $opt '$val': stderr lacks '$needle': $(head -2 "$dir/err")"
}

# every kind of bad number on simulate; run parses with the same functions (cli_util.c):
# one of each kind there
for cmd in simulate run; do
  refused $cmd --dt 1e-300 "steps, more than the 1000000000 a run may take"
  refused $cmd --duration 1e30 "needs a positive duration up to 1e+10 s"
  refused $cmd --duration 10.2 "is not a whole number of steps of 0.5 s (20.4 steps): give 10 s or 10.5 s"
  refused $cmd --duration 0.2 "the duration 0.2 s is shorter than one step of 0.5 s"
  refused $cmd --dt 61 "--dt must be in (0, 60] s"
  refused $cmd --seed 99999999999999999999 "--seed needs a whole number in [0, 2147483647]"
  refused $cmd --every 0 "--every needs a whole number in [1, 2147483647]"
done
for bad in -1 0 nan NaN inf .inf -inf 0x10 10x "10 s x" ""; do
  refused simulate --duration "$bad" "needs a positive duration"
done
# a bare number of seconds follows the strict number rules and says them
refused simulate --duration 1e400 "--duration: '1e400' is out of the range of a double"
refused run --duration nan "needs a positive duration"
refused run --duration 0x10 "needs a positive duration"
for bad in -0.5 0 nan inf 0x1p-1 0.5x 1e-400 1e400 " 0.5" ""; do
  refused simulate --dt "$bad" "--dt"
done
refused run --dt 0x1p-1 "--dt"
for bad in -1 2147483648 0x10 1.5 7x ""; do
  refused simulate --seed "$bad" "--seed needs a whole number in [0, 2147483647]"
done
refused simulate --every 99999999999999999999 "--every needs a whole number"
refused simulate --spring 1,2,inf "--spring needs a decimal number, got 'inf'"
refused simulate --spring 1,2,0x3 "--spring needs a decimal number, got '0x3'"
refused simulate --spring 1,2,-3 "--spring needs KX,KY,KPSI"
refused simulate --spring 1,2 "--spring needs KX,KY,KPSI"
refused run --warmup 1e30 "--warmup needs a non-negative duration up to 1e+10 s"

refused shift --steps 99999999999999999999 "--steps needs a whole number in [0, 1000000000]"
refused shift --steps 1000000001 "--steps needs a whole number in [0, 1000000000]"
refused shift --steps -1 "--steps needs a whole number"
refused shift --until 1e30 "--until needs a non-negative duration up to 1e+10 s"
refused shift --until nan "--until needs a non-negative duration up to 1e+10 s (3h, 10min, 1h30min, 90s, 50ms, or a number of seconds), got 'nan'"
refused shift --until inf "got 'inf'"
refused shift --until 1e400 "--until: '1e400' is out of the range of a double"
refused shift --until 10x "--until needs a non-negative duration"
refused shift --step 0x1p-4 "--step needs a positive duration"
refused shift --step -0.1 "--step needs a positive duration"
refused shift --step 1e-320 "--step: '1e-320' is out of the range of a double"
refused shift --seed 99999999999999999999 "--seed needs a whole number"
refused shift --max-errors 99999999999999999999 "--max-errors needs a whole number in [1, 100000]"
# a step too small for the run: 1e-300 s steps to t = 10 s
out=$("$bin" shift "$dir/osc.hs" --code bytecode --step 1e-300 --until 10 2>&1)
[ $? -eq 2 ] || die "shift --step 1e-300 --until 10: not exit 2"
echo "$out" | grep -qF "is 1e+301 steps, more than the 1000000000 a run may take" || die "shift 1e-300: $out"
out=$("$bin" shift "$dir/osc.hs" --code bytecode --step 1e300 --steps 10 2>&1)
[ $? -eq 2 ] || die "shift --step 1e300 --steps 10: not exit 2"
# a step is a duration, at most 1e10 s as every duration (docs/cli.md)
echo "$out" | grep -qF -- "--step needs a positive duration up to 1e+10 s" || die "shift 1e300: $out"

# correct results: shift --until between steps ends exactly there (the kernel shortens
# the last step): --step 0.1 --until 1.03 ends at t = 1.03 after 11 steps (the dump
# starts with the row at t = 0: 12 rows)
"$bin" shift "$dir/osc.hs" --code bytecode --step 0.1 --until 1.03 --dump "$dir/d.csv" --quiet ||
  die "shift --until 1.03"
[ "$(tail -1 "$dir/d.csv" | cut -d, -f1)" = "1.03" ] || die "shift --until 1.03 ends at $(tail -1 "$dir/d.csv")"
[ "$(($(wc -l < "$dir/d.csv") - 1))" -eq 12 ] || die "shift --until 1.03: not 12 rows (t = 0 and 11 steps)"
# x = cos t (RK4 at 0.1 s, error ~1e-6): x(1.03) = cos(1.03) = 0.51482...
x=$(tail -1 "$dir/d.csv" | cut -d, -f4)
python3 -c "import math, sys; sys.exit(abs(float(sys.argv[1]) - math.cos(1.03)) > 1e-5)" "$x" ||
  die "shift x(1.03) = $x, want cos(1.03) = 0.514819"
# simulate and run: a whole number of steps written as decimals (0.1 s steps for 3.3 s)
"$bin" simulate "$mod" --env "$env" --dt 0.1 --duration 3.3 --quiet --out "$dir/s" > /dev/null ||
  die "simulate 3.3 s at 0.1 s"
[ "$(tail -1 "$dir/s/timeseries.csv" | cut -d, -f1)" = "3.3" ] || die "simulate 3.3 s ends at $(tail -1 "$dir/s/timeseries.csv" | cut -d, -f1)"
[ "$(($(wc -l < "$dir/s/timeseries.csv") - 1))" -eq 34 ] || die "simulate 3.3 s at 0.1 s: not 34 rows"
"$bin" run "$mod" --env "$env" --dt 0.1 --duration 3.3 --warmup 0 --quiet --out "$dir/r" > /dev/null ||
  die "run 3.3 s at 0.1 s"
[ "$(tail -1 "$dir/r/timeseries.csv" | cut -d, -f1)" = "3.3" ] || die "run 3.3 s ends at $(tail -1 "$dir/r/timeseries.csv" | cut -d, -f1)"

# hydro info: every extreme is an error (exit 1 or 2, nothing on stdout) or valid JSON
# with finite numbers.
n_err=0 n_ok=0
for opt in "--scale 1e300" "--scale 1e100" "--scale 1e-300" "--scale 4e-320" "--scale 1e400" \
  "--ulen 1e300" "--ulen 1e-300" "--ulen 1e200" "--period 1e-300" "--period 1e300" \
  "--period 5e-324" "--rho 1e308" "--rho 1e-308" "--g 1e308" "--g 1e-300" \
  "--scale nan" "--scale inf" "--scale 0x10" "--scale -2" "--period 10x" "--ulen ''"; do
  # shellcheck disable=SC2086
  eval "\"$bin\" hydro info \"$hull\" --json $opt" > "$dir/h.json" 2> "$dir/h.err"
  rc=$?
  if [ $rc -eq 0 ]; then
    python3 -m json.tool "$dir/h.json" > /dev/null 2>&1 || die "hydro $opt: invalid JSON"
    python3 - "$dir/h.json" <<'PY' || die "hydro $opt: a non-finite number in the JSON"
import json, math, sys
def walk(v):
    if isinstance(v, float): assert math.isfinite(v)
    elif isinstance(v, list): [walk(x) for x in v]
    elif isinstance(v, dict): [walk(x) for x in v.values()]
walk(json.load(open(sys.argv[1]), parse_constant=lambda c: float(c)))
PY
    n_ok=$((n_ok + 1))
  else
    [ $rc -eq 1 ] || [ $rc -eq 2 ] || die "hydro $opt: exit $rc"
    [ -s "$dir/h.json" ] && die "hydro $opt: failed but printed $(head -c 80 "$dir/h.json")"
    grep -q '^mobshift hydro: ' "$dir/h.err" || die "hydro $opt: no message: $(cat "$dir/h.err")"
    n_err=$((n_err + 1))
  fi
done
# the overflowing ones are among the errors, the plain small ones among the results
"$bin" hydro info "$hull" --json --scale 1e300 > /dev/null 2> "$dir/h.err" && die "hydro --scale 1e300 accepted"
grep -qF "would not be finite" "$dir/h.err" || die "hydro --scale 1e300: $(cat "$dir/h.err")"
"$bin" hydro info "$hull" --scale 1e300 > "$dir/h.txt" 2> /dev/null && die "hydro text --scale 1e300 accepted"
[ -s "$dir/h.txt" ] && die "hydro text --scale 1e300 printed"
[ $n_ok -ge 3 ] && [ $n_err -ge 10 ] || die "hydro: $n_ok results, $n_err errors"
# a path that is not UTF-8, with a quote: still valid JSON (the bad byte as U+FFFD)
odd=$dir/$(printf 'h\xffd\xc3\xa9"q')
mkdir -p "$odd"
cp "$hull".* "$odd/"
"$bin" hydro info "$odd/semisub" --json > "$dir/u.json" || die "hydro of a non-UTF-8 path"
python3 -c 'import json, sys; p = json.load(open(sys.argv[1], encoding="utf-8"))["path"]; sys.exit(not p.endswith("h\ufffdd\u00e9\"q/semisub"))' "$dir/u.json" ||
  die "hydro of a non-UTF-8 path: $(head -2 "$dir/u.json")"

exit $fail
