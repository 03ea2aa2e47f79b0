#!/usr/bin/env bash
# mobshift check follows what a file refers to and names the referring key's
# file:line:col: a module's hull data and DP system, a DP system's controller plug-in, a
# MOB's module and DP system, a test plan's design, scenario and environment files (each
# checked as that file alone). Exit 1 with the position; the shipped files pass.
# $1 = mobshift binary, $2 = source dir, $3 = scratch dir.
set -u
bin=$1 src=$2 dir=$3
rm -rf "$dir"
mkdir -p "$dir"
fail=0
die() { echo "FAIL: $*" >&2; fail=1; }
m=$src/models/mob
cd "$dir" || exit 1

# refused FILE NEEDLE: check exits 1 and its first line is NEEDLE (the key's position)
refused() {
  "$bin" check "$1" > out.txt 2> err.txt
  local rc=$?
  [ $rc -eq 1 ] || die "$1: exit $rc, want 1"
  [ "$(head -1 err.txt)" = "$2" ] || die "$1: got '$(head -1 err.txt)', want '$2'"
}

# a module file whose hull data is missing: the `hull` key, line 9 column 7 of the file
grep -n '^hull:' "$m/module.yaml" | grep -q '^9:hull: ' || die "module.yaml: hull no longer on line 9"
sed "s|^hull: .*|hull: $dir/no-hull/semisub|" "$m/module.yaml" > mod-nohull.yaml
"$bin" check mod-nohull.yaml > /dev/null 2> err.txt
[ $? -eq 1 ] || die "missing hull: not exit 1"
head -1 err.txt | grep -q "^mod-nohull.yaml:9:7: hull: $dir/no-hull/semisub" ||
  die "missing hull: $(head -1 err.txt)"
# hull data that exists but does not read: the WAMIT file's own position
mkdir -p badhull && cp "$src/models/hydro/semisub/semisub."* badhull/
printf '  0.450000E+01     1     1  7.9x2E+03  4.4E+03\n' > badhull/semisub.1
sed "s|^hull: .*|hull: $dir/badhull/semisub|" "$m/module.yaml" > mod-badhull.yaml
"$bin" check mod-badhull.yaml > /dev/null 2> err.txt
[ $? -eq 1 ] || die "unreadable hull: not exit 1"
grep -q "^mod-badhull.yaml:9:7: hull: .*semisub.1:1:29: expected a finite number" err.txt ||
  die "unreadable hull: $(head -2 err.txt)"

# the module's DP system file missing: the `dp` key (line 75, column 5)
grep -n '^dp:' "$m/module.yaml" | grep -q '^75:dp: ' || die "module.yaml: dp no longer on line 75"
sed "s|^hull: .*|hull: $src/models/hydro/semisub/semisub|; s|^dp: .*|dp: no-dp.yaml|" \
  "$m/module.yaml" > mod-nodp.yaml
refused mod-nodp.yaml "mod-nodp.yaml:75:5: dp: no-dp.yaml: cannot open: No such file or directory"
mkdir -p a-folder.yaml
sed "s|^dp: .*|dp: a-folder.yaml|" mod-nodp.yaml > mod-dpdir.yaml
refused mod-dpdir.yaml "mod-dpdir.yaml:75:5: dp: a-folder.yaml: is a directory, expected a YAML file"

# a DP system's controller plug-in that does not exist: controller.plugin's position
sed "s|^  kind: builtin|  kind: plugin\n  plugin: $dir/libnone.so|" "$m/dp-8az.yaml" > dp-noplugin.yaml
line=$(grep -n "^  plugin: " dp-noplugin.yaml | cut -d: -f1)
"$bin" check dp-noplugin.yaml > /dev/null 2> err.txt
[ $? -eq 1 ] || die "missing plug-in: not exit 1"
head -1 err.txt | grep -q "^dp-noplugin.yaml:$line:11: controller.plugin: $dir/libnone.so" ||
  die "missing plug-in: $(head -1 err.txt)"

# a MOB file whose module file, or DP system, is missing
line=$(grep -n '^module:' "$m/mob-3.yaml" | cut -d: -f1)
sed "s|^module: .*|module: no-module.yaml|" "$m/mob-3.yaml" > mob-nomodule.yaml
refused mob-nomodule.yaml "mob-nomodule.yaml:$line:9: module: no-module.yaml: cannot open: No such file or directory"
line=$(grep -n '^dp:' "$m/mob-3.yaml" | cut -d: -f1)
sed "s|^module: .*|module: $m/module.yaml|; s|^dp: .*|dp: no-dp.yaml|" "$m/mob-3.yaml" > mob-nodp.yaml
refused mob-nodp.yaml "mob-nodp.yaml:$line:5: dp: no-dp.yaml: cannot open: No such file or directory"

# a plan: a missing environment file (the plan's reader), a design whose module is bad
p=$src/models/plans
sed "s|file: ../mob/module.yaml|file: $m/module.yaml|; s|file: scenario-small.yaml|file: $p/scenario-small.yaml|; s|file: ../mob/env-test.yaml|file: no-env.yaml|" \
  "$p/small.yaml" > plan-noenv.yaml
line=$(grep -n 'file: no-env.yaml' plan-noenv.yaml | cut -d: -f1)
refused plan-noenv.yaml "plan-noenv.yaml:$line:11: environments[].file: no-env.yaml: cannot open: No such file or directory"
sed "s|file: no-env.yaml|file: $m/env-test.yaml|; 0,/file: .*module.yaml/s|file: .*module.yaml|file: mod-nodp.yaml|" \
  plan-noenv.yaml > plan-baddesign.yaml
line=$(grep -n 'file: mod-nodp.yaml' plan-baddesign.yaml | cut -d: -f1)
"$bin" check plan-baddesign.yaml > /dev/null 2> err.txt
[ $? -eq 1 ] || die "plan with a bad design: not exit 1"
grep -qx "mod-nodp.yaml:75:5: dp: no-dp.yaml: cannot open: No such file or directory" err.txt ||
  die "plan with a bad design: the module's error: $(cat err.txt)"
grep -qx "plan-baddesign.yaml:$line:11: designs\[0\].file: mod-nodp.yaml has errors (above)" err.txt ||
  die "plan with a bad design: the plan's key: $(cat err.txt)"

# the shipped files pass, plans included
"$bin" check "$m/module.yaml" "$m/mob-3.yaml" "$m/dp-8az.yaml" "$p/small.yaml" > out.txt 2> err.txt ||
  die "shipped files: $(cat err.txt)"
grep -qx "$p/small.yaml: ok" out.txt || die "small.yaml: $(cat out.txt)"
"$bin" check --list | grep -q '^plan ' || die "--list lacks plan"
[ $fail -eq 0 ] && echo "cli check_refs: ok"
exit $fail
