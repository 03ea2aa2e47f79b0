#!/usr/bin/env bash
# mobshift shift under hostile inputs (issue 9, classes 3 and 4), end to end:
#   - a FIFO, /dev/zero or a directory as the file, or #include'd: refused at once
#     (exit 2, or 2 with the directive's file:line:col), never read or waited on;
#   - a --cpp program that never finishes, and one that leaves a child holding its
#     output: stopped at MS_SHIFT_CHILD_TIMEOUT with their process group (exit 2);
#   - --code auto with a C compiler that never finishes: the bytecode runs (exit 0);
#   - 1e999, ln(0) in a global, an algebraic definition dividing by zero: exit 1 with
#     the position, whatever --dump asks;
#   - 100 000 components each taking an edge at one instant under the default
#     (restart) sweep: a second or so, not minutes.
# $1 = mobshift binary, $2 = source dir, $3 = scratch dir.
set -u
bin=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
# seconds since the epoch with a fraction; took T0: seconds since; under LIMIT: 0/1
now() { date +%s.%N; }
took() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.2f", b - a }'; }
under() { awk -v t="$1" -v l="$2" 'BEGIN { exit !(t < l) }'; }

mkfifo "$work/fifo.hs"
for f in "$work/fifo.hs" /dev/zero "$work"; do
  for o in "" --no-cpp; do
    timeout 20 "$bin" shift "$f" --check $o 2> "$work/nr.err"
    rc=$?
    [ $rc -eq 1 ] || fail "$f $o: exit $rc, expected 1 (bad input)"
    grep -q "not a regular file" "$work/nr.err" || fail "$f $o: $(cat "$work/nr.err")"
  done
done
printf 'global number x := 1;\n#include "fifo.hs"\n' > "$work/inc.hs"
timeout 20 "$bin" shift "$work/inc.hs" --check 2> "$work/inc.err"
[ $? -eq 1 ] || fail "include of a FIFO: exit status"
grep -q "inc.hs:2:10: #include 'fifo.hs' (.*): not a regular file (a FIFO); refused" "$work/inc.err" ||
  fail "include of a FIFO: $(cat "$work/inc.err")"

# helpers that hang: the whole group is killed at the limit
cat > "$work/hang.sh" <<EOF
#!/bin/sh
sleep 30 &
echo \$! > "$work/hang.pid"
sleep 30
EOF
chmod +x "$work/hang.sh"
printf 'global number x := 1;\n' > "$work/ok.hs"
t0=$(now)
MS_SHIFT_CHILD_TIMEOUT=0.5 timeout 20 "$bin" shift "$work/ok.hs" --check --cpp "$work/hang.sh" 2> "$work/cpp.err"
rc=$?
[ $rc -eq 1 ] || fail "hanging cpp: exit $rc: $(cat "$work/cpp.err")"
grep -q "the preprocessor did not finish in time" "$work/cpp.err" || fail "cpp message: $(cat "$work/cpp.err")"
dt=$(took "$t0"); under "$dt" 5 || fail "hanging cpp took $dt s"
sleep 0.2
pid=$(cat "$work/hang.pid")
if [ -e "/proc/$pid/stat" ]; then
  state=$(sed 's/.*) \(.\).*/\1/' "/proc/$pid/stat")
  [ "$state" = Z ] || fail "the cpp's child $pid is still running"
fi

cp "$src/tests/shift/programs/ball.hs" "$work/ball.hs"
t0=$(now)
MS_SHIFT_CHILD_TIMEOUT=0.5 timeout 20 "$bin" shift "$work/ball.hs" --cc "$work/hang.sh" --steps 10 \
  > /dev/null 2> "$work/cc.err" || fail "hanging cc with --code auto: $(cat "$work/cc.err")"
grep -q "note: running the bytecode (native code: '.*hang.sh' did not finish in 0.5 s" "$work/cc.err" ||
  fail "cc note: $(cat "$work/cc.err")"
dt=$(took "$t0"); under "$dt" 5 || fail "hanging cc took $dt s"
MS_SHIFT_CHILD_TIMEOUT=-1 "$bin" shift "$work/ok.hs" --check 2> "$work/env.err"
[ $? -ne 0 ] || fail "a negative MS_SHIFT_CHILD_TIMEOUT is accepted"
grep -q "MS_SHIFT_CHILD_TIMEOUT: expected a number of seconds" "$work/env.err" ||
  fail "env message: $(cat "$work/env.err")"

# numbers: errors with their position, exit 1, with or without --dump
printf 'global number g := 1e999;\n' > "$work/big.hs"
"$bin" shift "$work/big.hs" --steps 1 2> "$work/big.err"
[ $? -eq 1 ] || fail "1e999: exit status"
grep -q "big.hs:1:20: numeric constant '1e999' is out of range" "$work/big.err" || fail "1e999: $(cat "$work/big.err")"
printf 'global number g := ln(0);\n' > "$work/ln.hs"
"$bin" shift "$work/ln.hs" --steps 1 2> "$work/ln.err"
[ $? -eq 1 ] || fail "ln(0): exit status"
grep -q "ln.hs:1:20: the value for 'g' is not a finite number" "$work/ln.err" || fail "ln(0): $(cat "$work/ln.err")"
printf 'type A { state number k := 1; output number y;\n  flow default { y = 1 / (k - 1) }; }\nglobal A a := create(A);\n' > "$work/alg.hs"
for d in "" "--dump $work/alg.csv"; do
  # shellcheck disable=SC2086
  "$bin" shift "$work/alg.hs" --steps 3 $d > /dev/null 2> "$work/alg.err"
  [ $? -eq 1 ] || fail "algebraic 1/0 ($d): exit status"
  grep -q "division by zero in algebraic definition of 'y' in mode default (.*alg.hs:2)" "$work/alg.err" ||
    fail "algebraic 1/0: $(cat "$work/alg.err")"
done

# 100 000 components each taking an edge at t = 0, default (restart) sweep
cat > "$work/many.hs" <<'EOF'
type B { state number k := 0; discrete m0, m1; transition m0 -> m1 {} do { k := 1; }; }
global set(B) s := {create(B, k := i) : i in [1 .. 100000]};
EOF
t0=$(now)
out=$(timeout 120 "$bin" shift "$work/many.hs" --steps 1 --code bytecode --quiet --final 2> "$work/many.err") ||
  fail "100000 components: $(cat "$work/many.err")"
echo "$out" | head -1 | grep -q "transitions=100000" || fail "100000 components: $(echo "$out" | head -1)"
dt=$(took "$t0"); under "$dt" 20 || fail "100000 components took $dt s"
echo ok
