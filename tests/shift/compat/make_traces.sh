#!/usr/bin/env bash
# Regenerates the 1998 traces of the compatibility suite (README.md here). Needs the
# SHIFT 1998 tool chain built by /work/shared/tools/shift98/build.sh (SHIFT98=its
# directory) and python3; not part of `make test`, which reads the committed traces.
#
#   SHIFT98=/tmp/shift98 EXAMPLES=SRC/examples tests/shift/compat/make_traces.sh
#
# EXAMPLES: the examples folder of a checkout of marcoxa/SHIFT (the 1998 distribution's
# programs are not in this repository); the programs written here are traced too.
#
# For every program: compile with the 1998 shic and run-time (Boehm GC build), trace
# every type through the tty debugger in batch mode, normalise (normalize.py) into
# traces/NAME.txt.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
S=${SHIFT98:?set SHIFT98 to the patched, built SHIFT 1998 tree}
ex=${EXAMPLES:?set EXAMPLES to the examples folder of a checkout of marcoxa/SHIFT}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$here/traces"

# trace98 NAME SRC.hs STEPS STEP [cpp options...]
trace98() {
  local name=$1 src=$2 ns=$3 is=$4
  shift 4
  local base
  base=$(basename "$src" .hs)
  mkdir -p "$work/$name"
  cp "$src" "$work/$name/$base.hs"
  local extra=""
  if [ "$name" = cfunction ]; then
    cp "$ex/cfun.c" "$work/$name/"
    extra="$work/$name/cfun.c"
  fi
  (cd "$work/$name" && CPP="/usr/bin/cpp $*" "$S/compiler/shic" "$base.hs") 2> "$work/$name/shic.err" ||
    { cat "$work/$name/shic.err" >&2; return 1; }
  gcc -g -O2 -fcommon -w -DUSE_GC_SUPPORT_P -I"$S/include" -o "$work/$name/prog" \
    "$work/$name/$base.c" $extra "$S/gc-build/shift.a" "$S/gc-build/libDebug.a" -lgc -lm
  : > "$work/$name/trace.dbg"
  for t in $(grep -oE '^[[:space:]]*type[[:space:]]+[A-Za-z_0-9]+' "$src" | awk '{print $2}'); do
    echo "dtt $t" >> "$work/$name/trace.dbg"
  done
  echo "cont $((ns + 2))" >> "$work/$name/trace.dbg"
  (cd "$work/$name" && echo exit | SHIFT_DEBUG_SCRIPT=trace.dbg SHIFT_OUTPUT_FILE=trace98.txt \
    timeout 300 ./prog -ns "$ns" -is "$is" > stdout.txt 2>&1) || true
  python3 "$here/normalize.py" 1998 "$work/$name/trace98.txt" "$is" > "$here/traces/$name.txt"
  echo "$name: $(wc -l < "$here/traces/$name.txt") collective transitions"
}

for f in bounce cfunction linklist ljoin manySprings manySprings2 manySprings3 mutex particle \
  precedence setupprec; do
  trace98 "$f" "$ex/$f.hs" 2000 0.05
done
# written here
trace98 ball "$here/../programs/ball.hs" 2000 0.05
# var-circuit: shic rejects the variable `count` (a keyword); renamed for 1998 only
sed 's/\bcount\b/cnt/g' "$ex/var-circuit.hs" > "$work/var-circuit.hs"
trace98 var-circuit "$work/var-circuit.hs" 2000 0.05
# road98 (h = 0.01 s, 2000 steps) at N = 100 and 1000
trace98 road98-100 "$here/road98.hs" 2000 0.01 -DN=100
trace98 road98-1000 "$here/road98.hs" 2000 0.01 -DN=1000
