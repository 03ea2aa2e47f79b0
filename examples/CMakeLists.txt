# Examples: built with the project; `make demo` runs them.
add_executable(kernel_demo kernel_demo.c)
target_link_libraries(kernel_demo PRIVATE mobshift)

# The MOB demo: the default module (models/mob/module.yaml) held by a station-keeping
# spring through 3 hours of sea state 5 with wind, current and a soliton passing
# (models/mob/env-ss5.yaml); the time series goes to build/demo-mob/. Then the same module
# on DP (its DP system models/mob/dp-8az.yaml, docs/dp.md) in the same sea for 3 hours
# with thruster fp1 stopped at 1 h (models/mob/scenario-thruster-failure.yaml): the
# station-keeping summary is printed, the outputs go to build/demo-dp/. Then the MOB of
# three modules (models/mob/mob-3.yaml, docs/mob-base.md) in the same sea for 3 hours with
# a thruster failure, a disassembly and a reassembly of module 3
# (models/mob/scenario-mob-ss5.yaml): its summary is printed, the outputs go to
# build/demo-mob3/.
add_custom_target(run-demo
  COMMAND ${CMAKE_COMMAND} -E echo "== kernel example: creation, synchronisation, event location"
  COMMAND $<TARGET_FILE:kernel_demo>
  COMMAND ${CMAKE_COMMAND} -E echo ""
  COMMAND ${CMAKE_COMMAND} -E echo "== MOB module: 3 h of sea state 5, wind 15 m/s, current 0.5 m/s, soliton at 1.5 h"
  COMMAND $<TARGET_FILE:mobshift_cli> simulate models/mob/module.yaml
          --env models/mob/env-ss5.yaml --duration 3h --dt 0.5
          --spring 1.2e6,1.7e6,1.5e10 --every 10 --out ${CMAKE_BINARY_DIR}/demo-mob
  COMMAND ${CMAKE_COMMAND} -E echo ""
  COMMAND ${CMAKE_COMMAND} -E echo "== MOB module on DP: 3 h of sea state 5, thruster fp1 stops at 1 h, repaired at 2 h"
  COMMAND $<TARGET_FILE:mobshift_cli> run models/mob/module.yaml
          --env models/mob/env-ss5.yaml
          --scenario models/mob/scenario-thruster-failure.yaml --duration 3h --dt 0.5
          --every 10 --out ${CMAKE_BINARY_DIR}/demo-dp
  COMMAND ${CMAKE_COMMAND} -E echo ""
  COMMAND ${CMAKE_COMMAND} -E echo "== the MOB: three modules assembled, 3 h of sea state 5, m2's fp1 stops at 30 min, m3 leaves at 1 h and rejoins at 1 h 40 min"
  COMMAND $<TARGET_FILE:mobshift_cli> run models/mob/mob-3.yaml
          --env models/mob/env-ss5.yaml
          --scenario models/mob/scenario-mob-ss5.yaml --duration 3h --dt 0.5
          --every 10 --out ${CMAKE_BINARY_DIR}/demo-mob3
  DEPENDS kernel_demo mobshift_cli
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  USES_TERMINAL
  VERBATIM) # the titles' quotes (m2's) reach the shell of the Makefile generator quoted

# The example controller plug-in (a shared object, docs/plugins.md).
add_subdirectory(plugin-pid)
