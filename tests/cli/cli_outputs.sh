#!/usr/bin/env bash
# Issue 9, class 1: every write is checked and a failed run leaves nothing stale. For
# each command (simulate, run, shift, hydro, check, version): standard output to
# /dev/full is an error naming standard output with a non-zero exit; files to /dev/full
# (--dump, --trace, --emit-c) name the file; a small tmpfs filling up mid-run gives an
# error naming the file, exit 1 and no file left (no .part, no previous run's summary);
# a device or a symbolic link is written in place and never replaced; over-long --out and --trace paths are
# refused before anything is made.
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
  output continuous number x := 1, v := 0, c := 0;
  discrete run { x' = v; v' = -x; c' = 1 };
  transition run -> run {} when c >= 1 do { c := 0; };
}
global Osc o := create(Osc);
EOF

# expect CODE NEEDLE CMD...: exit status CODE (or any non-zero for "nz") and NEEDLE on stderr
expect() {
  local want=$1 needle=$2
  shift 2
  "$@" 2> "$dir/err" > /dev/null
  local rc=$?
  if [ "$want" = nz ]; then [ $rc -ne 0 ] || die "'$*': exit 0"
  else [ $rc -eq "$want" ] || die "'$*': exit $rc, want $want"; fi
  grep -qF -- "$needle" "$dir/err" || die "'$*': stderr lacks '$needle': $(head -3 "$dir/err")"
}
# stdout to /dev/full
expect_full() {
  "$@" > /dev/full 2> "$dir/err"
  local rc=$?
  [ $rc -ne 0 ] || die "'$* > /dev/full': exit 0"
  grep -q "error writing standard output: No space left on device" "$dir/err" ||
    die "'$* > /dev/full': $(head -3 "$dir/err")"
}

# --- standard output to /dev/full, every command --------------------------------
expect_full "$bin" --version
expect_full "$bin" --help
expect_full "$bin" simulate --help
expect_full "$bin" simulate "$mod" --env "$env" --duration 10 --quiet
expect_full "$bin" run "$mod" --env "$env" --duration 10 --warmup 0 --quiet
expect_full "$bin" shift "$dir/osc.hs" --code bytecode --until 1 --final --quiet
expect_full "$bin" shift "$dir/osc.hs" --code bytecode --until 10 --dump - --quiet
expect_full "$bin" shift "$dir/osc.hs" --code bytecode --until 10 --trace - --quiet
expect_full "$bin" shift "$dir/osc.hs" --check --summary
expect_full "$bin" hydro info "$hull" --json
expect_full "$bin" hydro info "$hull"
expect_full "$bin" check "$mod"

# --- files on /dev/full: the file is named, the device is not replaced --------------
expect 1 "error writing /dev/full: No space left on device" \
  "$bin" shift "$dir/osc.hs" --code bytecode --until 10 --dump /dev/full --quiet
expect 1 "error writing /dev/full: No space left on device" \
  "$bin" shift "$dir/osc.hs" --code bytecode --until 10 --trace /dev/full --quiet
if cc --version > /dev/null 2>&1; then
  expect nz "cannot write /dev/full: No space left on device" \
    "$bin" shift "$dir/osc.hs" --code native --until 1 --emit-c /dev/full --quiet
fi
[ -c /dev/full ] || die "/dev/full is no longer a character device"
ls /dev/*.part > /dev/null 2>&1 && die "a .part file was made in /dev"
# /dev/null is written in place too (exit 0, still a device)
"$bin" shift "$dir/osc.hs" --code bytecode --until 1 --dump /dev/null --quiet || die "--dump /dev/null"
[ -c /dev/null ] || die "/dev/null is no longer a character device"

# a symbolic link is written through, not replaced
: > "$dir/target.csv"
ln -s "$dir/target.csv" "$dir/link.csv"
"$bin" shift "$dir/osc.hs" --code bytecode --until 1 --dump "$dir/link.csv" --quiet || die "--dump link"
[ -L "$dir/link.csv" ] || die "--dump link.csv: the link was replaced"
grep -q '^t\[s\],type,id' "$dir/target.csv" || die "--dump link.csv: the target was not written"

# --- over-long paths: refused before anything is made -------------------------------
long=$dir/long
for _ in $(seq 11); do long=$long/$(printf 'd%.0s' $(seq 95)); done
expect 1 "output path too long" "$bin" simulate "$mod" --env "$env" --duration 10 --quiet --out "$long"
expect 1 "output path too long" "$bin" run "$mod" --env "$env" --duration 10 --warmup 0 --quiet --out "$long"
[ -e "$dir/long" ] && die "an over-long --out made $(find "$dir/long" | head -1)"
huge=$long$long
expect 1 "too long" "$bin" simulate "$mod" --env "$env" --duration 10 --quiet --out "$huge"
expect 1 "too long an output path" "$bin" shift "$dir/osc.hs" --until 1 --trace "$huge/t.jsonl"
expect 1 "too long an output path" "$bin" shift "$dir/osc.hs" --until 1 --dump "$huge/d.csv"
[ -e "$dir/long" ] && die "an over-long path made $(find "$dir/long" | head -1)"

# --- a previous run's files are not left beside a failed run ------------------------
"$bin" simulate "$mod" --env "$env" --duration 10 --quiet --out "$dir/prev" > /dev/null ||
  die "simulate into prev"
[ -s "$dir/prev/summary.csv" ] || die "simulate wrote no summary"
expect 1 "cannot open" "$bin" simulate "$mod" --env "$dir/missing.yaml" --duration 10 --quiet --out "$dir/prev"
left=$(ls -A "$dir/prev")
[ -z "$left" ] || die "a failed simulate left the previous run's $left"
"$bin" run "$mod" --env "$env" --duration 10 --warmup 0 --quiet --out "$dir/prevr" > /dev/null ||
  die "run into prevr"
expect 1 "cannot open" "$bin" run "$mod" --env "$dir/missing.yaml" --duration 10 --quiet --out "$dir/prevr"
left=$(ls -A "$dir/prevr")
[ -z "$left" ] || die "a failed run left the previous run's $left"

# --- a small tmpfs that fills up mid-run --------------------------------------------
mnt=$dir/mnt
mkdir -p "$mnt"
if ! mount -t tmpfs -o size=64k tmpfs "$mnt" 2> /dev/null; then
  echo "SKIP: the small-tmpfs cases (mount -t tmpfs not allowed here)"
else
  trap 'umount "$mnt" 2> /dev/null' EXIT
  # a run that fits, then one that does not: its error names the file and nothing of
  # either run is left (the previous summary removed, no .part)
  "$bin" simulate "$mod" --env "$env" --duration 2 --quiet --out "$mnt/sim" > /dev/null ||
    die "tmpfs: a short simulate does not fit in 64k"
  [ -s "$mnt/sim/summary.csv" ] || die "tmpfs: no summary of the short run"
  expect 1 "error writing $mnt/sim/timeseries.csv: No space left on device" \
    "$bin" simulate "$mod" --env "$env" --duration 10min --quiet --out "$mnt/sim"
  left=$(ls -A "$mnt/sim")
  [ -z "$left" ] || die "tmpfs: simulate left $left"
  expect 1 "error writing $mnt/run/timeseries.csv: No space left on device" \
    "$bin" run "$mod" --env "$env" --duration 10min --warmup 0 --quiet --out "$mnt/run"
  left=$(ls -A "$mnt/run")
  [ -z "$left" ] || die "tmpfs: run left $left"
  expect 1 "error writing $mnt/d.csv: No space left on device" \
    "$bin" shift "$dir/osc.hs" --code bytecode --until 1000 --dump "$mnt/d.csv" --quiet
  expect 1 "error writing $mnt/t.jsonl: No space left on device" \
    "$bin" shift "$dir/osc.hs" --code bytecode --until 10000 --trace "$mnt/t.jsonl" --quiet
  left=$(ls -A "$mnt")
  [ "$left" = "$(printf 'run\nsim')" ] || die "tmpfs: shift left: $left"
  umount "$mnt" || die "umount $mnt"
  trap - EXIT
fi

exit $fail
