#!/usr/bin/env bash
# One command-line grammar for every command (docs/cli.md): --opt=value is --opt value
# (the same outputs, bit for bit), durations take units wherever a time is asked, '-' is
# standard output where a file is written and refused where a folder is, and the exit
# status is the same everywhere: 0 ok, 1 a bad file or a failed run, 2 a usage error;
# --help on every command prints a usage line, a description and an options list (the
# form help2man reads) and exits 0.
# $1 = mobshift binary, $2 = source dir, $3 = scratch dir.
set -u
bin=$1 src=$2 dir=$3
rm -rf "$dir"
mkdir -p "$dir"
cd "$dir" || exit 1
fail=0
die() { echo "FAIL: $*" >&2; fail=1; }
m=$src/models/mob
mod=$m/module.yaml env=$m/env-test.yaml hull=$src/models/hydro/semisub/semisub

# status WANT CMD...: the command exits WANT (stdout and stderr into last.out, last.err)
status() {
  local want=$1
  shift
  timeout 60 "$bin" "$@" > last.out 2> last.err
  local rc=$?
  [ $rc -eq "$want" ] || die "'$*': exit $rc, want $want: $(head -2 last.err)"
}
# same A B: the two directories hold the same files with the same bytes
same() {
  local a=$1 b=$2 f
  [ -n "$(ls "$a")" ] || die "$a: nothing written"
  for f in "$a"/*; do
    cmp -s "$f" "$b/$(basename "$f")" || die "$(basename "$f") differs between $a and $b"
  done
  [ "$(ls "$a" | wc -l)" -eq "$(ls "$b" | wc -l)" ] || die "$a and $b hold different files"
}
# both NAME ARGS_A -- ARGS_B: runs `mobshift ARGS_A` in NAME.a and `mobshift ARGS_B` in
# NAME.b (stdout to stdout.txt there, "@" in the arguments is the directory), both exit 0,
# and everything written is the same
both() {
  local name=$1
  shift
  local a=() b=() side=a x
  for x in "$@"; do
    if [ "$x" = "--" ] && [ $side = a ]; then side=b; continue; fi
    if [ $side = a ]; then a+=("${x//@/$name.a}"); else b+=("${x//@/$name.b}"); fi
  done
  mkdir -p "$name.a" "$name.b"
  timeout 60 "$bin" "${a[@]}" > "$name.a/stdout.txt" 2> "$name.a.err" || die "$name: '${a[*]}' failed: $(head -2 "$name.a.err")"
  timeout 60 "$bin" "${b[@]}" > "$name.b/stdout.txt" 2> "$name.b.err" || die "$name: '${b[*]}' failed: $(head -2 "$name.b.err")"
  sed -i "s|$name\.[ab]|DIR|g" "$name.a/stdout.txt" "$name.b/stdout.txt" # paths said on stdout
  same "$name.a" "$name.b"
}

# A tiny plan: one case of one minute, recorded.
cat > tiny.yaml <<EOF
kind: plan
name: tiny
seed: 1
duration: 1min
dt: 0.5
replications: 1
wall_limit: 60s
record_every: 5s
criteria:
  warmup: 10s
designs:
  - name: builtin
    file: $mod
scenarios:
  - name: keep
environments:
  - name: sea
    file: $env
    record: true
EOF
cat > osc.hs <<'EOF'
type Osc {
  output continuous number x := 1, v := 0;
  discrete run { x' = v; v' = -x };
}
global Osc o := create(Osc);
EOF

# --- --opt=value is --opt value; durations with units are their seconds -------------
both simulate simulate "$mod" --env "$env" --duration 60 --dt 0.5 --seed 4 --every 2 --quiet --out @ -- \
  simulate "$mod" --env="$env" --duration=1min --dt=500ms --seed=4 --every=2 --quiet --out=@
both run run "$mod" --env "$env" --duration 90 --warmup 30 --dt 0.5 --quiet --out @ -- \
  run "$mod" --env="$env" --duration=1min30s --warmup=30s --dt=0.5s --quiet --out=@
both shift shift osc.hs --code bytecode --step 0.05 --until 3 --quiet --trace @/t.jsonl --dump @/d.csv -- \
  shift osc.hs --code=bytecode --step=50ms --until=3s --quiet --trace=@/t.jsonl --dump=@/d.csv
both hydro hydro info "$hull" --json --scale 2 --period 10 -- hydro info "$hull" --json --scale=2 --period=10s
both check check --max-errors 3 "$mod" -- check --max-errors=3 "$mod"
both capability capability "$mod" --failure thr:fp1 --quiet -- capability "$mod" --failure=thr:fp1 --quiet
both list plan list tiny.yaml -- plan list -- tiny.yaml
status 0 plan run tiny.yaml --db a.db --wall-limit 60 -j 1 --quiet
status 0 plan run tiny.yaml --db=b.db --wall-limit=1min --jobs=1 --quiet
id=$("$bin" plan list tiny.yaml | cut -d' ' -f1)
both export export a.db --case "$id" --csv -o @/s.csv -- export b.db --case="$id" --csv --output=@/s.csv
status 0 plan status --case="$id" a.db
status 0 plan merge a.db b.db --output=merged.db
status 0 report a.db --output=r.html --max-cases=0 --timeout=2min
status 0 report a.db -or2.html --max-cases 0 --timeout 120 # -oVALUE, as getopt
cmp -s r.html r2.html || die "report: -oFILE and --output=FILE differ"
# --quiet is silence on stderr wherever it is given
for c in "simulate $mod --env $env --duration 10 --out q1" "run $mod --env $env --duration 10 --warmup 0 --out q2" \
  "shift osc.hs --code bytecode --until 1 --progress" "capability $mod" "plan run tiny.yaml --db q.db" \
  "report a.db -o q.html --max-cases 0"; do
  # shellcheck disable=SC2086
  status 0 $c --quiet
  [ ! -s last.err ] || die "$c --quiet said: $(head -2 last.err)"
done

# --- '-' is standard output where a file is written ---------------------------------
"$bin" shift osc.hs --code bytecode --until 1 --quiet --dump - | head -1 | grep -q '^t\[s\],type,id,x,v$' ||
  die "shift --dump -: no table on stdout"
"$bin" shift osc.hs --code bytecode --until 1 --quiet --trace=- > /dev/null || die "shift --trace=-"
"$bin" export a.db --case "$id" --csv -o - | head -1 | grep -q '^module\[-\],t\[s\]' || die "export -o -"
"$bin" report a.db -o - --max-cases 0 2> /dev/null | grep -q '^<!DOCTYPE html>' || die "report -o -"
# ... and refused (a usage error, exit 2, nothing made) where a folder is
for c in "simulate $mod --env $env --duration 10 --out" "run $mod --env $env --duration 10 --warmup 0 --out" \
  "capability $mod --out"; do
  # shellcheck disable=SC2086
  status 2 $c -
  grep -qF "names a folder" last.err || die "$c -: $(cat last.err)"
  [ ! -e ./- ] || die "$c -: made a folder '-'"
done
status 2 plan run tiny.yaml --db -
grep -qF "names a results store" last.err || die "plan --db -: $(cat last.err)"
status 2 plan merge a.db -o -
status 2 shift osc.hs --emit-c -
grep -qF -- "--emit-c needs a file" last.err || die "shift --emit-c -: $(cat last.err)"

# --- durations with units wherever a time is asked; a bare number is seconds ----------
status 0 shift osc.hs --code bytecode --step 0.1 --until 1min --quiet --dump until.csv
[ "$(tail -1 until.csv | cut -d, -f1)" = "60" ] || die "shift --until 1min ends at $(tail -1 until.csv | cut -d, -f1)"
status 0 hydro info "$hull" --json --period 1.5min
python3 -c "import json,sys; a=json.load(open(sys.argv[1]))['at_periods'][0]; sys.exit(a['period_s'] != 90)" last.out ||
  die "hydro --period 1.5min is not 90 s"
for c in "simulate $mod --env $env --duration" "run $mod --env $env --duration" "shift osc.hs --until" \
  "shift osc.hs --step" "plan run tiny.yaml --db c.db --wall-limit" "report a.db -o x.html --timeout" \
  "hydro info $hull --period"; do
  # shellcheck disable=SC2086
  status 2 $c 3parsecs
  grep -qF "needs a" last.err && grep -qF "duration" last.err || die "$c 3parsecs: $(cat last.err)"
done

# --- the same exit status everywhere: 0 ok (above), 1 a bad file, 2 usage -------------
status 1 simulate nothere.yaml --env "$env" --duration 10
status 1 run nothere.yaml --env "$env" --duration 10
status 1 shift nothere.hs
status 1 hydro info nothere
status 1 check nothere.yaml
status 1 capability nothere.yaml
status 1 plan run nothere.yaml --db c.db
status 1 plan list nothere.yaml
status 1 plan status nothere.db
status 1 plan merge nothere.db -o c.db
status 1 export nothere.db --case x --csv
status 1 report nothere.db -o x.html
# usage: an unknown option, a missing value, a value given to a flag, a missing argument
for c in "simulate $mod --env $env" "run $mod --env $env" "shift osc.hs" "hydro info $hull" \
  "check $mod" "capability $mod" "plan run tiny.yaml --db c.db" "plan list tiny.yaml" \
  "plan status a.db" "plan merge a.db -o c.db" "export a.db --case $id --csv" "report a.db -o x.html"; do
  # shellcheck disable=SC2086
  status 2 $c --no-such-option
  grep -qF "unknown option '--no-such-option'" last.err || die "$c --no-such-option: $(cat last.err)"
done
status 2 simulate "$mod" --env
grep -qF -- "--env needs a value" last.err || die "--env without a value: $(cat last.err)"
status 2 run "$mod" --env "$env" --quiet=yes
grep -qF -- "--quiet takes no value" last.err || die "--quiet=yes: $(cat last.err)"
status 2 shift osc.hs --quie # options are never abbreviated
for c in simulate run shift capability report export "plan run" "plan status" "plan merge" \
  "hydro info" check; do
  # shellcheck disable=SC2086
  status 2 $c
done
status 2 no-such-command

# --- --help: exit 0, a usage line, a description, an options list ---------------------
for c in simulate run shift capability report export "plan" "plan run" hydro "hydro info" check; do
  # shellcheck disable=SC2086
  status 0 $c --help
  head -1 last.out | grep -q '^usage: mobshift ' || die "$c --help: first line $(head -1 last.out)"
  grep -q '^options:' last.out || die "$c --help: no 'options:' list"
  grep -q -- '--help' last.out || die "$c --help: -h, --help not listed"
  [ "$(wc -l < last.out)" -gt 5 ] || die "$c --help: no description"
  # shellcheck disable=SC2086
  status 0 $c -h
done

[ $fail -eq 0 ] && echo "cli grammar: ok"
exit $fail
