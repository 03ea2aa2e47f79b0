#!/usr/bin/env bash
# A SHIFT program using the MOB library's C-implemented Module as a native type:
# `type Module;`, a global link created from SHIFT, its outputs read in a guard.
set -u
bin=$1 src=$2 work=$3
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

out=$("$bin" shift "$src/tests/shift/programs/mob_watch.hs" \
  --module "$src/models/mob/module.yaml" --env "$src/models/mob/env-test.yaml" \
  --step 0.5 --until 600 --final 2> "$work/err") || fail "run: $(cat "$work/err")"
echo "$out" | grep -q '^Module:0 mode=floating x=' || fail "no Module line: $out"
echo "$out" | grep -q '^global:0 .*m=Module:0' || fail "the global link is not the Module: $out"
marks=$(echo "$out" | sed -n 's/^Watch:0 .*marks=\([0-9]*\).*/\1/p')
[ -n "$marks" ] && [ "$marks" -ge 1 ] || fail "the watch never saw the module move: $out"
# The offset the watch recorded is at most the largest |x| the module reached: it is
# read through the link at the instants of the watch's transitions.
peak=$(echo "$out" | sed -n 's/^Watch:0 .*peak=\([-0-9.e+]*\).*/\1/p')
python3 -c "import sys; p=float('$peak'); m=int('$marks'); sys.exit(0 if p >= m else 1)" ||
  fail "peak $peak below marks $marks"

# Three Modules in one world, each in its own sea: they keep their places 400 m apart
# and drift apart differently.
out=$("$bin" shift "$src/tests/shift/programs/mob_line.hs" \
  --module "$src/models/mob/module.yaml" --env "$src/models/mob/env-test.yaml" \
  --step 0.5 --until 300 --final 2> "$work/err4") || fail "mob_line: $(cat "$work/err4")"
[ "$(echo "$out" | grep -c '^Module:[0-2] mode=floating x=')" -eq 3 ] || fail "three Modules: $out"
python3 - "$out" <<'PY' || fail "mob_line positions or gaps: $out"
import re, sys
out = sys.argv[1]
x = {int(m.group(1)): float(m.group(2)) for m in re.finditer(r'^Module:(\d) mode=floating x=(\S+)', out, re.M)}
g = re.search(r'^Gaps:0 .*worst=(\S+)', out, re.M)
ok = abs(x[1] - x[0] - 400) < 50 and abs(x[2] - x[1] - 400) < 50 and g and float(g.group(1)) > 0.01
sys.exit(0 if ok else 1)
PY

# Misuse: --module without --env, and a field the Module does not have.
"$bin" shift "$src/tests/shift/programs/mob_watch.hs" --module "$src/models/mob/module.yaml" \
  > /dev/null 2> "$work/err2" && fail "--module without --env accepted"
grep -q -- "--module and --env go together" "$work/err2" || fail "message: $(cat "$work/err2")"
sed 's/abs(x(m))/abs(depth(m))/g' "$src/tests/shift/programs/mob_watch.hs" > "$work/bad.hs"
"$bin" shift "$work/bad.hs" --module "$src/models/mob/module.yaml" \
  --env "$src/models/mob/env-test.yaml" --step 0.5 --until 1 > /dev/null 2> "$work/err3" &&
  fail "unknown field accepted"
grep -q 'bad.hs:[0-9]*:[0-9]*: ' "$work/err3" || fail "no file:line:col: $(cat "$work/err3")"
echo "ok"
