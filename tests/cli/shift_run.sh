#!/usr/bin/env bash
# mobshift shift FILE.hs: runs a program; --trace (JSON lines), --dump (CSV), --final,
# exit 0 on a normal end, 1 with the kernel's message on a run-time error.
set -u
bin=$1 src=$2 work=$3
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
prog=$src/tests/shift/programs

"$bin" shift --help > "$work/help.txt" || fail "--help"
for o in --lib --step --until --steps --seed --semantics --code --cc --trace --dump --dump-vars --final --quiet; do
  grep -q -- "$o" "$work/help.txt" || fail "--help lacks $o"
done

# bouncing ball, located: first impact at sqrt(2/9.81) = 0.45152364098598 s
"$bin" shift "$prog/ball.hs" --semantics located --step 0.01 --until 1 \
  --trace "$work/ball.jsonl" --dump "$work/ball.csv" --dump-vars Ball.x,Ball.v \
  > "$work/ball.out" 2> "$work/ball.err" || { cat "$work/ball.err" >&2; fail "ball exit"; }
head -1 "$work/ball.jsonl" | grep -q '^{"t":0.4515236409859' || fail "ball first impact: $(head -1 "$work/ball.jsonl")"
grep -q '"type":"Ball","id":0,"from":"fall","to":"fall"' "$work/ball.jsonl" || fail "ball trace line"
head -1 "$work/ball.csv" | grep -q '^t\[s\],type,id,x,v' || fail "ball csv header: $(head -1 "$work/ball.csv")"
[ "$(grep -c ',Ball,0,' "$work/ball.csv")" -ge 100 ] || fail "ball csv rows"

# the same under the 1998 semantics: the guard is seen at the step end 0.46
"$bin" shift "$prog/ball.hs" --step 0.01 --until 1 --trace - | head -1 |
  grep -q '^{"t":0.46' || fail "ball shift semantics"

# precedence of initial values, --final
out=$("$bin" shift "$prog/precedence.hs" --steps 1 --final) || fail "precedence exit"
echo "$out" | grep -q '^A:0 mode=default k=5$' || fail "precedence A: $out"
echo "$out" | grep -q '^B:0 mode=default k=2$' || fail "precedence B"
echo "$out" | grep -q '^C:0 mode=default k=3.1$' || fail "precedence C"

# run-time errors: message with component, transition and time; exit 1
"$bin" shift "$prog/nil.hs" --steps 5 2> "$work/nil.err"
[ $? -eq 1 ] || fail "nil: exit status"
grep -q "nil link dereferenced reading 'y' in transition s0 -> s1" "$work/nil.err" || fail "nil message: $(cat "$work/nil.err")"
grep -q "F 0" "$work/nil.err" || fail "nil message names the component"
grep -q "t=0" "$work/nil.err" || fail "nil message names the time"
"$bin" shift "$prog/zeno.hs" --steps 5 2> "$work/zeno.err"
[ $? -eq 1 ] || fail "zeno: exit status"
grep -q "Zeno" "$work/zeno.err" || fail "zeno message"

# --code: native code and the bytecode give the same trace, dump and final state
cat > "$work/convoy.hs" <<'EOF'
global Lead lead := create(Lead);
type Lead { output continuous number x := 0, v := 10; state number n := 0;
  discrete cruise { x' = v; v' = 0 }, brake { x' = v; v' = -2 };
  transition cruise -> brake {} when x >= 100 * (n + 1) do { n := n + 1; },
             brake -> cruise {} when v <= 6 do { v := 10; }; }
global set(Car) cars := {create(Car, x := -30), create(Car, x := -60)};
type Car { output continuous number x, v := 10;
  discrete follow { x' = v; v' = 0.5 * (x(lead) - x - 30) + 0.8 * (v(lead) - v) }; }
EOF
for c in native bytecode; do
  "$bin" shift "$work/convoy.hs" --code $c --until 20 --trace "$work/convoy.$c.jsonl" \
    --dump "$work/convoy.$c.csv" --final > "$work/convoy.$c.out" 2> "$work/convoy.$c.err" ||
    { cat "$work/convoy.$c.err" >&2; fail "convoy --code $c"; }
done
[ -s "$work/convoy.native.jsonl" ] || fail "convoy trace empty"
cmp -s "$work/convoy.native.jsonl" "$work/convoy.bytecode.jsonl" || fail "convoy traces differ"
cmp -s "$work/convoy.native.csv" "$work/convoy.bytecode.csv" || fail "convoy dumps differ"
cmp -s "$work/convoy.native.out" "$work/convoy.bytecode.out" || fail "convoy final states differ"
# --emit-c: the generated C, one function per translated code object
"$bin" shift "$work/convoy.hs" --code native --steps 2 --emit-c "$work/convoy.c" > /dev/null ||
  fail "--emit-c"
grep -q '^int shn_0(' "$work/convoy.c" || fail "--emit-c: no shn_0 in $(head -5 "$work/convoy.c")"
grep -q '^int shk_[0-9]*_0(ms_eval \*ev, const double \*x' "$work/convoy.c" || fail "--emit-c: no flow entry"
# no compiler: native fails with the reason (exit 1), auto runs the bytecode with a note
"$bin" shift "$prog/ball.hs" --steps 3 --code native --cc /nonexistent/cc 2> "$work/nocc.err"
[ $? -eq 1 ] || fail "--code native without a compiler: exit status"
grep -q "native code: '/nonexistent/cc' could not be run" "$work/nocc.err" || fail "no compiler message: $(cat "$work/nocc.err")"
"$bin" shift "$prog/ball.hs" --steps 3 --cc /nonexistent/cc 2> "$work/auto.err" > /dev/null ||
  fail "--code auto without a compiler"
grep -q "note: running the bytecode" "$work/auto.err" || fail "auto note: $(cat "$work/auto.err")"
"$bin" shift "$prog/ball.hs" --code jit 2> /dev/null
[ $? -eq 2 ] || fail "--code jit"

# progress: every 10 % with --progress, none with --quiet
"$bin" shift "$prog/ball.hs" --steps 100 --progress 2> "$work/prog.err" > /dev/null || fail "--progress"
# ten lines, the last one 100 % (the run's end closes the progress, it once stopped at 90 %)
[ "$(grep -c '^shift: *[0-9]*0%  t = ' "$work/prog.err")" -eq 10 ] || fail "progress lines: $(cat "$work/prog.err")"
tail -1 "$work/prog.err" | grep -q '^shift: 100%  t = 5 s' || fail "progress end: $(tail -1 "$work/prog.err")"
"$bin" shift "$prog/ball.hs" --steps 100 --progress --quiet 2> "$work/quiet.err" > /dev/null || fail "--quiet"
[ ! -s "$work/quiet.err" ] || fail "--quiet printed: $(cat "$work/quiet.err")"

# bad usage
"$bin" shift "$prog/ball.hs" --until 1 --steps 3 2> /dev/null
[ $? -eq 2 ] || fail "--until with --steps"
"$bin" shift "$prog/ball.hs" --semantics odd 2> /dev/null
[ $? -eq 2 ] || fail "--semantics odd"
exit 0
