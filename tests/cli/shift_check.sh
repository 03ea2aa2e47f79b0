#!/usr/bin/env bash
# mobshift shift --check: exit 0 on a clean file, 1 with file:line:col diagnostics on
# stderr for a bad one, 2 for bad usage; --help lists the running options.
set -u
bin=$1 src=$2 work=$3
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$bin" shift --help > "$work/help.txt" || fail "--help exit status"
grep -q -- "--check" "$work/help.txt" || fail "--help lacks --check"
grep -q -- "--until" "$work/help.txt" || fail "--help lacks the running options"

out=$("$bin" shift "$src/tests/shift/programs/convoy.hs" --check --summary 2> "$work/ok.err")
[ $? -eq 0 ] || { cat "$work/ok.err" >&2; fail "convoy.hs should be clean"; }
[ ! -s "$work/ok.err" ] || fail "clean file printed diagnostics"
[ "$out" = "types=4 globals=3 functions=2" ] || fail "summary: $out"

cat > "$work/bad.hs" <<'HS'
#define LIMIT 5
type Tank {
  output continuous number level := 0;
  discrete fill { level' = 1 }, full;
  transition fill -> full {} when level > LIMIT and true + 1,
             full -> empty {};
}
HS
"$bin" shift "$work/bad.hs" --check 2> "$work/bad.err"
rc=$?
[ $rc -eq 1 ] || fail "bad.hs: exit $rc, expected 1"
# column 54, not 58: columns are those of the preprocessed line, where LIMIT became 5
grep -q "bad.hs:5:54: operator '+' needs two numbers or two sets of one type, found logical and number" "$work/bad.err" ||
  { cat "$work/bad.err" >&2; fail "missing type error"; }
grep -q "bad.hs:6:22: unknown mode 'empty' in type 'Tank'" "$work/bad.err" ||
  { cat "$work/bad.err" >&2; fail "missing mode error"; }
grep -q "bad.hs: 2 errors" "$work/bad.err" || fail "missing error count"

# -D reaches the preprocessor; --no-cpp reads the text as it is
printf 'global number x := N;\n' > "$work/def.hs"
"$bin" shift "$work/def.hs" --check -D N=3 2> /dev/null || fail "-D N=3"
"$bin" shift "$work/def.hs" --check --no-cpp 2> "$work/def.err" && fail "--no-cpp with undefined N"
grep -q "def.hs:1:20: undeclared identifier 'N'" "$work/def.err" || fail "--no-cpp diagnostic"

# -I for includes
"$bin" shift "$src/tests/shift/programs/withinc.hs" --check -I "$src/tests/shift/programs" 2> "$work/inc.err"
[ $? -eq 1 ] || fail "withinc.hs should have errors"
grep -q "params.hsi:4:23: undeclared identifier 'speeed'" "$work/inc.err" || { cat "$work/inc.err" >&2; fail "include location"; }

# usage errors
"$bin" shift 2> /dev/null; [ $? -eq 2 ] || fail "no file: exit 2"
"$bin" shift x.hs --bogus 2> /dev/null; [ $? -eq 2 ] || fail "bad option: exit 2"
"$bin" shift "$work/nonexistent.hs" --check 2> "$work/none.err"; [ $? -eq 1 ] || fail "missing file: exit 1 (bad input)"
grep -q "cannot open file" "$work/none.err" || fail "missing file message"
"$bin" shift "$work/def.hs" -D N=3 --steps 1 2> /dev/null || fail "without --check the program runs"
echo ok
