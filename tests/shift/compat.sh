#!/usr/bin/env bash
# Runs every example of the SHIFT 1998 distribution with mobshift and checks what
# /work/shared/SHIFT-NOTES.md (what each example did under the 1998 run-time) and the
# examples' own comments say. Not part of `make test`: the examples are not ours to
# copy, so they come from a checkout of the public repository marcoxa/SHIFT.
#
#   tests/shift/compat.sh DIR [MOBSHIFT]
#
# DIR: the checkout (DIR/examples/*.hs, DIR/examples/cfun.c). MOBSHIFT: the binary
# (default build/bin/mobshift). Runs with the 1998 defaults: --semantics shift,
# h = 0.05, 2000 steps (t = 100). Prints one line per example, "ok NAME: ..." or
# "DIFF NAME: ...", and exits 1 when any differs.
set -u
dir=${1:?usage: compat.sh DIR [MOBSHIFT]}
here=$(cd "$(dirname "$0")/../.." && pwd)
bin=${2:-$here/build/bin/mobshift}
ex=$dir/examples
[ -d "$ex" ] || { echo "no $ex" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
bad=0
ok() { echo "ok   $1: $2"; }
diff_() { echo "DIFF $1: $2"; bad=1; }

# run NAME [options]: trace in $work/NAME.jsonl, --final in $work/NAME.final
run() {
  local name=$1
  shift
  "$bin" shift "$ex/$name.hs" --trace "$work/$name.jsonl" --final "$@" > "$work/$name.final" \
    2> "$work/$name.err"
  echo $?
}
count() { grep -c -- "$2" "$work/$1.jsonl"; }
final() { grep -c -- "$2" "$work/$1.final"; }

# bounce: the SV creates three balls (t = 1, 2, 3) that fly, reflect and collide
rc=$(run bounce)
nb=$(final bounce '^Ball:')
ncol=$(count bounce '"from":"fly","to":"flyc"')
[ "$rc" = 0 ] && [ "$nb" = 3 ] && [ "$(count bounce '"type":"SV"')" = 3 ] && [ "$ncol" -gt 0 ] &&
  ok bounce "3 balls, $(count bounce '"t"') transitions, $ncol collisions (1998: 630, 42; random() differs)" ||
  diff_ bounce "rc=$rc balls=$nb collisions=$ncol"

# cfunction: external C functions from cfun.c (built here as a shared object)
if cc -shared -fPIC -w -include stdio.h -o "$work/cfun.so" "$ex/cfun.c" 2> "$work/cc.err"; then
  rc=$(run cfunction --lib "$work/cfun.so")
  n=$(count cfunction '"type":"Speaker"')
  first=$(head -1 "$work/cfunction.jsonl" | sed 's/.*"t":\([0-9.]*\),.*/\1/')
  [ "$rc" = 0 ] && [ "$n" = 184 ] && [ "${first:0:4}" = 0.25 ] &&
    ok cfunction "184 transitions, the first at t=0.25 (tclick 5), as in 1998" ||
    diff_ cfunction "rc=$rc transitions=$n first=$first"
else
  diff_ cfunction "cannot compile cfun.c: $(head -1 "$work/cc.err")"
fi

# linklist: a ListNode per second, each linked from the previous one
rc=$(run linklist)
chain=1
for k in 0 1 50 97; do
  grep -q "^ListNode:$k mode=default nextN=ListNode:$((k + 1)) " "$work/linklist.final" || chain=0
done
[ "$rc" = 0 ] && [ $chain = 1 ] && grep -q 'firstNode=ListNode:0 ' "$work/linklist.final" &&
  ok linklist "$(count linklist '"t"') transitions by t=100, ListNode k.nextN = ListNode k+1, firstNode = ListNode 0" ||
  diff_ linklist "rc=$rc chain=$chain"

# ljoin: one platoon: Supervisor 2 leader with followers {0, 1} (ljoin.doc)
rc=$(run ljoin)
if [ "$rc" = 0 ] && grep -q '^Supervisor:2 mode=Leader .*followers={Supervisor:[01],Supervisor:[01]}' "$work/ljoin.final" &&
  grep -q '^Supervisor:0 mode=Follower leader=Supervisor:2' "$work/ljoin.final" &&
  grep -q '^Supervisor:1 mode=Follower leader=Supervisor:2' "$work/ljoin.final"; then
  ok ljoin "one platoon, leader Supervisor 2, followers 0 and 1"
else
  diff_ ljoin "$(count ljoin '"t"') transitions (1998: 13); modes: $(grep -o '^Supervisor:[0-9] mode=[A-Za-z]*' "$work/ljoin.final" | tr '\n' ' ')"
fi

# manySprings: S:e(all): 9 collective transitions of 4, every 10.70 from t = 11.10
rc=$(run manySprings)
n=$(count manySprings '"type":"observer"')
first=$(head -1 "$work/manySprings.jsonl" | sed 's/.*"t":\([0-9.]*\),.*/\1/')
[ "$rc" = 0 ] && [ "$n" = 9 ] && [ "$(count manySprings '"t"')" = 36 ] && [ "${first:0:5}" = 11.10 ] &&
  ok manySprings "9 collective transitions (observer + 3 springs), the first at t=11.10" ||
  diff_ manySprings "rc=$rc observer=$n first=$first"

# manySprings2: S:e(one:p): 258 two-party transitions, spring 0 first at 1.25
rc=$(run manySprings2)
n=$(count manySprings2 '"type":"observer"')
[ "$rc" = 0 ] && [ "$n" = 258 ] &&
  sed -n 1,2p "$work/manySprings2.jsonl" | grep -q '"t":1.25.*"type":"spring","id":0' &&
  ok manySprings2 "258 two-party transitions, the first t=1.25 with spring 0" ||
  diff_ manySprings2 "rc=$rc observer=$n"

# manySprings3: no transition is possible
rc=$(run manySprings3)
[ "$rc" = 0 ] && [ ! -s "$work/manySprings3.jsonl" ] && ok manySprings3 "no transition" ||
  diff_ manySprings3 "rc=$rc, $(count manySprings3 '"t"') transitions"

# mutex: the resource grants one request at a time (each grant with exactly one);
# `one` picks in set order and the sweep restarts after each collective transition,
# so grants alternate between Requests 0 and 1 and Request 2 is never served (1998:
# 91 grants each to 0 and 1 in t < 100)
rc=$(run mutex)
grants=$(count mutex '"type":"Resource","id":0,"from":"idle"')
alone=$(awk '/"type":"Request".*"from":"start","to":"act"/' "$work/mutex.jsonl" | wc -l)
g0=$(count mutex '"type":"Request","id":0,"from":"start","to":"act"')
g1=$(count mutex '"type":"Request","id":1,"from":"start","to":"act"')
g2=$(count mutex '"type":"Request","id":2,"from":"start","to":"act"')
order=$(grep -o '"type":"Request","id":[0-9],"from":"start"' "$work/mutex.jsonl" | cut -d: -f3 |
  cut -d, -f1 | tr -d '\n')
if [ "$rc" = 0 ] && [ "$grants" -gt 0 ] && [ "$alone" = "$grants" ] && [ "$g2" = 0 ] &&
   [ "${order:0:6}" = "010101" ]; then
  ok mutex "$grants grants, one request each: Request 0 $g0, Request 1 $g1, Request 2 $g2 (alternating 0,1 as in 1998)"
else
  diff_ mutex "$grants grants, $alone request starts; Request 0 $g0, 1 $g1, 2 $g2; order ${order:0:12}"
fi

# particle: 95 exits synchronised with the Monitor, 19 raiseSpeed(all), 5 alive at the end
rc=$(run particle)
ne=$(count particle 'notifyExit(one)')
nr=$(count particle 'raiseSpeed(all)')
na=$(final particle '^Particle:')
speed=$(grep -o '^Monitor:0 mode=start speed=[0-9.]*' "$work/particle.final" | sed 's/.*speed=//')
[ "$rc" = 0 ] && [ "$ne" = 95 ] && [ "$nr" = 19 ] && [ "$na" = 5 ] &&
  ok particle "95 exits, 19 raiseSpeed(all), 5 alive; Monitor speed $speed (1998: 214.49)" ||
  diff_ particle "rc=$rc exits=$ne raise=$nr alive=$na speed=$speed"

# precedence: A.a = 5 (setup), B.a = 2 (create argument), C.a = 3.1 (default)
rc=$(run precedence --steps 1)
[ "$rc" = 0 ] && grep -q '^A:0 mode=default a=5$' "$work/precedence.final" &&
  grep -q '^B:0 mode=default a=2$' "$work/precedence.final" &&
  grep -q '^C:0 mode=default a=3.1$' "$work/precedence.final" &&
  ok precedence "A.a=5 B.a=2 C.a=3.1" || diff_ precedence "$(grep '^[ABC]:' "$work/precedence.final" | tr '\n' ' ')"

# setupprec: defines in order, old values on right-hand sides, connect after do
rc=$(run setupprec)
f=$work/setupprec.final
[ "$rc" = 0 ] && grep -q '^A:0 mode=default myB=B:1 otherB=B:0 myC=C:0 otherC=C:0 b=5 c=1$' "$f" &&
  grep -q '^A:1 .*otherB=nil' "$f" && grep -q '^B:0 mode=default xIn=0$' "$f" &&
  grep -q '^B:1 mode=default xIn=100$' "$f" && grep -q '^B:2 mode=default xIn=100$' "$f" &&
  ok setupprec "a0: b=5 c=1 myC=otherC=C0 otherB=B0 myB=B1; a1.otherB=nil; B1.xIn=B2.xIn=100 at t=100, B0.xIn=0" ||
  diff_ setupprec "$(grep '^[AB]:' "$f" | tr '\n' ' ')"

# tank_monit: runs with its event ties (1998 could not compile them), no Zeno loop
rc=$(run tank_monit)
n=$(count tank_monit '"t"')
tied=$(awk -F'"t":' 'NR > 0 {split($2, a, ","); print a[1]}' "$work/tank_monit.jsonl" | uniq -c |
  awk '$1 != 2' | wc -l)
[ "$rc" = 0 ] && [ "$n" -gt 0 ] && [ "$tied" = 0 ] &&
  ok tank_monit "$n transitions, tank and monitor always together (turn_off at t=11.00, turn_on at 16.55, ...)" ||
  diff_ tank_monit "rc=$rc transitions=$n untied instants=$tied $(head -1 "$work/tank_monit.err")"

# var-circuit: `count` as a variable; 19 dumps, 20 RCCircuits, ticks and toggles
rc=$(run var-circuit)
nd=$(count var-circuit '"b:dump"')
nc=$(final var-circuit '^RCCircuit:')
nt=$(count var-circuit '"tick"')
[ "$rc" = 0 ] && [ "$nd" = 19 ] && [ "$nc" = 20 ] && [ "$nt" -gt 0 ] &&
  ok var-circuit "count as a variable; 19 dumps, 20 RCCircuits, $nt ticks" ||
  diff_ var-circuit "rc=$rc dumps=$nd circuits=$nc ticks=$nt $(head -1 "$work/var-circuit.err")"

exit $bad
