#!/usr/bin/env bash
# cmake --install into a temporary prefix (docs/install.md): every file in its place,
# the shared library's soname and its exports (the public API only), a program outside
# the tree (examples/link) built against the prefix through pkg-config and through
# find_package(mobshift), shared and static, giving the CLI's own numbers; the man
# pages and the bash completion; then the prefix moved: the binary finds its shipped
# data there and runs the DP demo by bare file names from another folder.
# $1 = mobshift binary (BUILD/bin/mobshift), $2 = source dir, $3 = scratch dir.
set -euo pipefail
bin=$1 src=$2 out=$3
build=$(cd "$(dirname "$bin")/.." && pwd)
rm -rf "$out"
mkdir -p "$out/elsewhere"
fail() { echo "install.sh: $*" >&2; exit 1; }

P=$out/prefix
cmake --install "$build" --prefix "$P" > "$out/install.log"

# ---- the files
for f in bin/mobshift lib/libmobshift.so.0.1.0 lib/libmobshift.a lib/pkgconfig/mobshift.pc \
         lib/cmake/mobshift/mobshiftConfig.cmake lib/cmake/mobshift/mobshiftConfigVersion.cmake \
         lib/cmake/mobshift/mobshiftTargets.cmake share/mobshift/models/mob/module.yaml \
         share/mobshift/models/hydro/semisub/semisub.1 share/mobshift/models/plans/small.yaml \
         share/man/man1/mobshift.1 share/bash-completion/completions/mobshift; do
  test -f "$P/$f" || fail "$f not installed"
done
test "$(readlink "$P/lib/libmobshift.so")" = libmobshift.so.0
test "$(readlink "$P/lib/libmobshift.so.0")" = libmobshift.so.0.1.0
(cd "$src/include/mobshift" && ls *.h) > "$out/headers.src"
(cd "$P/include/mobshift" && ls *.h) > "$out/headers.inst"
diff "$out/headers.src" "$out/headers.inst" || fail "installed headers differ from include/mobshift"
readelf -d "$P/lib/libmobshift.so.0.1.0" | grep -q 'SONAME.*\[libmobshift.so.0\]' || fail "soname"

# ---- exports: the dynamic symbols are exactly the public headers' export list, and
# the archive's other global functions (layer-internal, e.g. the YAML helpers) are not
nm -D --defined-only "$P/lib/libmobshift.so.0.1.0" | awk '{print $3}' | sort > "$out/exported"
grep -o 'ms_[a-z0-9_]*;' "$build/mobshift.map" | tr -d ';' | sort > "$out/declared"
test "$(grep -c . "$out/exported")" -gt 100 || fail "too few exports"
extra=$(comm -23 "$out/exported" "$out/declared")
test -z "$extra" || fail "exported but not public: $extra"
# and every public declaration has its definition in the library (not in apps/)
missing=$(comm -13 "$out/exported" "$out/declared")
test -z "$missing" || fail "declared in include/mobshift but not in libmobshift.so: $missing"
nm -g --defined-only "$P/lib/libmobshift.a" 2> /dev/null | awk '$2 == "T" {print $3}' | sort -u \
  | comm -23 - "$out/declared" > "$out/internal"
test "$(grep -c . "$out/internal")" -gt 10 || fail "no internal functions found in the archive"
leaked=$(comm -12 "$out/internal" "$out/exported")
test -z "$leaked" || fail "internal functions exported: $leaked"

# ---- the known answer: the CLI's own time series at t = 10 s (20 steps of 0.5 s), run
# by the installed binary from another folder with bare file names (the shipped models)
(cd "$out/elsewhere" && "$P/bin/mobshift" simulate module.yaml --env env-ss5.yaml \
   --duration 10s --dt 0.5 --quiet --out sim > /dev/null)
want=$(grep '^10,' "$out/elsewhere/sim/timeseries.csv" | cut -d, -f1-4)
test -n "$want" || fail "no row at t = 10 s in the CLI's time series"
M=$P/share/mobshift/models/mob
check_demo() { # $1 = the program; its last line must be the CLI's row
  local got
  got=$("$1" "$M/module.yaml" "$M/env-ss5.yaml" 20 0.5 | tail -1)
  test "$got" = "$want" || fail "$1: '$got', the CLI: '$want'"
}

# A sanitizer build's library needs the sanitizer runtime in the program too.
cc=$(sed -n 's/^CMAKE_C_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")
san=""
if "$bin" version | grep -q 'sanitizers on'; then san="-fsanitize=address,undefined"; fi

# ---- pkg-config, shared and static
cp -r "$src/examples/link" "$out/link"
export PKG_CONFIG_PATH=$P/lib/pkgconfig
pkg-config --exists 'mobshift = 0.1.0' || fail "pkg-config: no mobshift 0.1.0"
pkg-config --print-requires-private mobshift | grep -q libfyaml
make -s -C "$out/link" CC="$cc" CFLAGS="-O2 -Wall -Wextra -Werror $san" link_demo static \
  > "$out/make.log" 2>&1 || { cat "$out/make.log"; fail "pkg-config build"; }
readelf -d "$out/link/link_demo" | grep -q 'NEEDED.*libmobshift.so.0' || fail "not linked shared"
if readelf -d "$out/link/link_demo_static" | grep -q 'NEEDED.*libmobshift'; then
  fail "link_demo_static needs libmobshift.so"
fi
check_demo "$out/link/link_demo"
check_demo "$out/link/link_demo_static"

# ---- find_package(mobshift): mobshift::mobshift and mobshift::mobshift_static
for kind in OFF ON; do
  cmake -S "$src/examples/link" -B "$out/cmake-$kind" -DCMAKE_C_COMPILER="$cc" \
    -DCMAKE_C_FLAGS="$san" -DCMAKE_PREFIX_PATH="$P" -DLINK_STATIC=$kind \
    > "$out/cmake-$kind.log" 2>&1 || { cat "$out/cmake-$kind.log"; fail "find_package configure"; }
  cmake --build "$out/cmake-$kind" >> "$out/cmake-$kind.log" 2>&1 \
    || { cat "$out/cmake-$kind.log"; fail "find_package build"; }
  check_demo "$out/cmake-$kind/link_demo"
done
# a bad file: the position of the error, exit 1
printf 'kind: module\nname: [\n' > "$out/bad.yaml"
rc=0
"$out/cmake-OFF/link_demo" "$out/bad.yaml" "$M/env-ss5.yaml" 2> "$out/bad.err" || rc=$?
test $rc -eq 1 && grep -q "bad.yaml:[0-9]*:[0-9]*:" "$out/bad.err" || fail "bad file: rc $rc"

# ---- man pages: one per command of `mobshift --help`, each a page of that command
cmds=$("$bin" --help | sed -n '/^commands:/,/^$/p' | awk 'NF > 1 {print $1}')
test "$(echo "$cmds" | grep -c .)" -ge 10 || fail "commands not read from --help"
for c in $cmds; do
  page=$P/share/man/man1/mobshift-$c.1
  test -f "$page" || fail "no man page for $c"
  grep -q '^\.TH MOBSHIFT-'"${c^^}"' "1"' "$page" || fail "$page: no .TH"
  sed -n '/^\.SH SYNOPSIS/,/^\.SH DESCRIPTION/p' "$page" | grep -q "$c" || fail "$page: no synopsis"
done
grep -q '^.BR mobshift-run (1)' "$P/share/man/man1/mobshift.1" || fail "mobshift.1: no SEE ALSO"

# ---- completion: commands, sub-commands, options, fixed values, files
complete_words() { # the words typed, the last one being completed
  bash -c 'source "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); _mobshift
           echo "${COMPREPLY[*]}"' _ "$P/share/bash-completion/completions/mobshift" "$@"
}
test "$(complete_words mobshift ru)" = run
test "$(complete_words mobshift sim)" = simulate
test "$(complete_words mobshift run --scen)" = --scenario
test "$(complete_words mobshift plan st)" = status
test "$(complete_words mobshift shift x.hs --semantics l)" = located
test "$(complete_words mobshift hydro i)" = info
test -z "$(complete_words mobshift run module.yaml)" # file names: bash's default
case " $(complete_words mobshift run --) " in *" --env "*" --help "*) ;; *) fail "run --";; esac

# ---- moved: the data is found beside the binary, wherever it is
mv "$P" "$out/moved"
Q=$out/moved
"$Q/bin/mobshift" version > "$out/version.txt"
grep -q "^mobshift 0.1.0$" "$out/version.txt"
grep -q "^data: *$Q/share/mobshift$" "$out/version.txt" || fail "moved: $(cat "$out/version.txt")"
test "$("$Q/bin/mobshift" --version)" = "$(cat "$out/version.txt")"
PKG_CONFIG_PATH=$Q/lib/pkgconfig pkg-config --cflags mobshift | grep -q -- "-I$Q/lib/pkgconfig/../../include"
# the DP demo (make demo's second run, 20 min of it) by bare names from another folder
rm -rf "$out/elsewhere/dp"
(cd "$out/elsewhere" && "$Q/bin/mobshift" run module.yaml --env env-ss5.yaml \
   --scenario scenario-thruster-failure.yaml --duration 20min --quiet --out dp > dp.txt)
grep -q "radial_error_p95" "$out/elsewhere/dp.txt"
test -s "$out/elsewhere/dp/timeseries.csv"
# a name that is nowhere: the error names what was typed
rc=0
(cd "$out/elsewhere" && "$Q/bin/mobshift" check nosuch.yaml > /dev/null 2> nosuch.err) || rc=$?
test $rc -eq 1 && grep -q "^nosuch.yaml: " "$out/elsewhere/nosuch.err" || fail "nosuch: rc $rc"
# --opt=FILE too, and the build tree's binary finds the source tree's models
(cd "$out/elsewhere" && "$Q/bin/mobshift" simulate module.yaml --env=env-calm.yaml \
   --duration 1s --quiet > /dev/null)
(cd "$out/elsewhere" && "$bin" check models/plans/small.yaml) | grep -q "^$src/models/plans/small.yaml: ok"
# MOBSHIFT_DATA_DIR wins; a local file wins over the shipped one
MOBSHIFT_DATA_DIR=$src "$Q/bin/mobshift" version | grep -q "^data: *$src$"
printf 'kind: environment\nname: local\n' > "$out/elsewhere/env-ss5.yaml"
(cd "$out/elsewhere" && "$Q/bin/mobshift" check env-ss5.yaml) | grep -q "^env-ss5.yaml: ok"
echo "install.sh: ok"
