/* road.hs: N vehicles on a 1 km road (the SHIFT benchmark, bench/bench_shift.c).
 *
 * Each vehicle has 4 continuous states (position x, speed v, lateral offset y and its
 * rate vy), two lane modes with a guarded lane change every 150 m, and belongs to the
 * controller's set `fleet`, which synchronises with all of them (tick: a new reference
 * speed) once per simulated second. At the end of the road (x >= 1000 m) a vehicle
 * exits, creating its successor at the start and adding it to the set.
 *
 *   mobshift shift models/shift/road.hs -DN=1000 --step 0.01 --steps 10000
 */
#ifndef N
#define N 1000
#endif

global Ctl ctl := create(Ctl);

type Ctl {
  input set(Veh) fleet;
  state continuous number c := 0;
  discrete run { c' = 1 };
  transition run -> run {fleet:tick(all)} when c >= 1 do { c := 0; };
  setup do { fleet := {create(Veh, ctl := self, x := 1000 * k / N, v := 20 + 7 * k / N,
                              next := 1000 * k / N + 150) : k in [0 .. N - 1]}; };
}

type Veh {
  state Ctl ctl; number vref := 25, next := 150;
  output continuous number x, v := 25, y := 0, vy := 0;
  export tick;
  flow default { x' = v; v' = 0.1 * (vref - v); y' = vy; vy' = -2 * y - 1.5 * vy };
  discrete lane0, lane1 { x' = v; v' = 0.1 * (vref - v); y' = vy;
                          vy' = -2 * (y - 3.5) - 1.5 * vy };
  transition
    lane0 -> lane1 {} when x >= next do { next := next + 150; },
    lane1 -> lane0 {} when x >= next do { next := next + 150; },
    lane0 -> lane0 {tick} do { vref := if vref > 26 then 24 else vref + 0.5; },
    lane1 -> lane1 {tick} do { vref := if vref > 26 then 24 else vref + 0.5; },
    all -> exit {} when x >= 1000
      do { fleet(ctl) +:= {create(Veh, ctl := ctl, x := x - 1000, v := v, next := 150)}; };
}
