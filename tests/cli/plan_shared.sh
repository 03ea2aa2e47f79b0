#!/usr/bin/env bash
# mobshift plan run with shared phases: a plan of the paper's three scenarios (intact,
# bus A blackout at 20 min, dgps1 drifting at 20 min; models/plans/scenario-*.yaml) x 2
# replications, 22 min each, forms 2 groups of 3 that run their 20-min warm-up once; the
# store's table shared holds the 6 cases (group id = the group's first id, prefix
# 1199.5 s, 3 cases), which plan merge copies; plan status says 6 shared; and `plan run --case ID` - the case
# alone from its start - prints the metrics the shared run stored, byte for byte.
# $1 = mobshift binary, $2 = source dir, $3 = scratch dir.
set -u
bin=$1 src=$(cd "$2" && pwd) dir=$3
rm -rf "$dir"
mkdir -p "$dir"
fail=0
die() { echo "FAIL: $*" >&2; fail=1; }
p=$dir/shared.yaml
sed -e "s|scenario-|$src/models/plans/scenario-|" -e "s|\.\./mob/|$src/models/mob/|" > "$p" <<'YAML'
kind: plan
name: shared_test
seed: 4
duration: 22min
dt: 0.5
replications: 2
criteria: {warmup: 19min}
designs: [{name: builtin, file: ../mob/module.yaml}]
scenarios:
  - {name: intact, file: scenario-intact.yaml}
  - {name: bus, file: scenario-bus.yaml}
  - {name: drift, file: scenario-drift.yaml}
environments: [{name: sea, file: ../mob/env-test.yaml}]
YAML
"$bin" plan run "$p" --db "$dir/s.db" -j 2 --quiet 2> "$dir/err" || die "plan run: $(cat "$dir/err")"
"$bin" plan status "$dir/s.db" > "$dir/status"
grep -q "^6 cases shared a prefix" "$dir/status" || die "status: $(cat "$dir/status")"
if command -v sqlite3 > /dev/null; then
  rows=$(sqlite3 "$dir/s.db" "SELECT count(*), count(DISTINCT group_id), min(prefix_s), max(prefix_s), min(n_cases), max(n_cases) FROM shared")
  [ "$rows" = "6|2|1199.5|1199.5|3|3" ] || die "shared table: $rows"
  gid=$(sqlite3 "$dir/s.db" "SELECT group_id FROM shared s WHERE group_id <> (SELECT min(case_id) FROM shared t WHERE t.group_id = s.group_id)")
  [ -z "$gid" ] || die "group ids not their first case's: $gid"
  # plan merge carries the table
  "$bin" plan merge "$dir/s.db" -o "$dir/m.db" > /dev/null 2>&1 || die "plan merge failed"
  q="SELECT case_id, group_id, printf('%!.17e', prefix_s), n_cases FROM shared ORDER BY case_id"
  [ "$(sqlite3 "$dir/s.db" "$q")" = "$(sqlite3 "$dir/m.db" "$q")" ] || die "merge lost the shared table"
fi
n=0
for id in $("$bin" plan status "$dir/s.db" --cases | awk '{print $1}' | grep -E '^[0-9a-f]{16}$'); do
  "$bin" plan run "$p" --case "$id" > "$dir/one_$id.csv" 2> "$dir/one_err" ||
    die "--case $id: $(cat "$dir/one_err")"
  "$bin" plan status "$dir/s.db" --case "$id" > "$dir/stored_$id.csv"
  [ -s "$dir/one_$id.csv" ] || die "--case $id printed nothing"
  cmp -s "$dir/one_$id.csv" "$dir/stored_$id.csv" ||
    die "--case $id differs from the shared run: $(diff "$dir/one_$id.csv" "$dir/stored_$id.csv" | head -4)"
  n=$((n + 1))
done
[ "$n" = 6 ] || die "$n cases compared, not 6"
[ $fail = 0 ] && echo "plan_shared: 6 cases in 2 groups, each equal to its run alone"
exit $fail
