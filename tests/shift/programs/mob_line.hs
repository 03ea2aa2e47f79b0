type Module;

// Three C-implemented MOB modules in one world, 400 m apart along x, and a SHIFT
// supervisor recording the largest change of the gap between the first two: each
// module is in its own patch of sea, so the slow drift moves them differently.
global Module m0 := create(Module, x := 0);
global Module m1 := create(Module, x := 400);
global Module m2 := create(Module, x := 800, psi := 0.1);

type Gaps {
  state number worst := 0, changes := 0;
  discrete run;
  transition
    run -> run {} when abs(x(m1) - x(m0) - 400) > worst + 0.01
      do { worst := abs(x(m1) - x(m0) - 400); changes := changes + 1; };
}

global Gaps g := create(Gaps);
