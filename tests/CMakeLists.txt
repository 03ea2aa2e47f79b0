# Every tests/<layer>/.../test_<name>.c is one cmocka program and one CTest test,
# named <layer>_<name>. Tests find shipped data through MS_SOURCE_DIR.
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

file(GLOB_RECURSE test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${test_srcs})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${src})
  get_filename_component(dir ${rel} DIRECTORY)
  get_filename_component(stem ${src} NAME_WE)
  string(REPLACE "/" "_" prefix "${dir}")
  string(REGEX REPLACE "^test_" "" short ${stem})
  set(name "${prefix}_${short}")
  add_executable(t_${name} ${src})
  target_include_directories(t_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(t_${name} PRIVATE mobshift PkgConfig::CMOCKA)
  target_compile_definitions(t_${name} PRIVATE MS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             MS_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_test(NAME ${name} COMMAND t_${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT 300)
endforeach()

# Each public header compiles alone: one translation unit per header, built into one
# program that CTest runs.
file(GLOB pub_headers CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/include/mobshift/*.h)
set(hdr_srcs "")
foreach(h ${pub_headers})
  get_filename_component(hn ${h} NAME_WE)
  set(f ${CMAKE_CURRENT_BINARY_DIR}/header_alone_${hn}.c)
  file(WRITE ${f}.in "#include <mobshift/${hn}.h>\nint header_alone_${hn}(void) { return 0; }\n")
  configure_file(${f}.in ${f} COPYONLY)
  list(APPEND hdr_srcs ${f})
endforeach()
add_executable(t_headers_alone ${CMAKE_CURRENT_SOURCE_DIR}/headers_alone_main.c ${hdr_srcs})
target_include_directories(t_headers_alone PRIVATE ${CMAKE_SOURCE_DIR}/include)
add_test(NAME headers_alone COMMAND t_headers_alone)

# The same headers compiled as C++, where a compiler is there: they wrap extern "C".
include(CheckLanguage)
check_language(CXX)
if(CMAKE_CXX_COMPILER)
  enable_language(CXX)
  set(hdr_cxx "")
  foreach(h ${pub_headers})
    get_filename_component(hn ${h} NAME_WE)
    set(f ${CMAKE_CURRENT_BINARY_DIR}/header_cxx_${hn}.cpp)
    file(WRITE ${f}.in "#include <mobshift/${hn}.h>\nextern \"C\" int header_cxx_${hn}(void) { return 0; }\n")
    configure_file(${f}.in ${f} COPYONLY)
    list(APPEND hdr_cxx ${f})
  endforeach()
  add_executable(t_headers_cxx ${CMAKE_CURRENT_SOURCE_DIR}/headers_alone_main.c ${hdr_cxx})
  target_include_directories(t_headers_cxx PRIVATE ${CMAKE_SOURCE_DIR}/include)
  add_test(NAME headers_cxx COMMAND t_headers_cxx)
endif()

# CLI tests: shell scripts tests/cli/*.sh, run with the built binary and the source dir.
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(sh ${cli_tests})
  get_filename_component(stem ${sh} NAME_WE)
  add_test(NAME cli_${stem} COMMAND bash ${sh} $<TARGET_FILE:mobshift_cli> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_${stem})
  set_tests_properties(cli_${stem} PROPERTIES TIMEOUT 300)
endforeach()

# SHIFT lowering tests: a shared object with external functions (tests/shift/testfn.c)
# that test_lower.c loads through ms_shift_lower's libs (dlopen), as --lib does.
add_library(shift_testfn SHARED ${CMAKE_CURRENT_SOURCE_DIR}/shift/testfn.c)
set_target_properties(shift_testfn PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/shift)
if(TARGET t_shift_lower)
  add_dependencies(t_shift_lower shift_testfn)
endif()

# Controller plug-in tests (tests/mob/control/test_plugin.c): the example plug-in
# examples/plugin-pid and small bad plug-ins, each built from test_plugin.c itself with
# MS_BAD_PLUGIN set to the defect (missing symbol, wrong ABI version, init failure,
# compute failure, NaN force; and for tests/cli/plan.sh a segfault and an endless loop),
# loaded by path.
if(TARGET t_mob_control_plugin)
  set(ms_bad_plugins nosym abi init fail nan segv hang)
  foreach(kind ${ms_bad_plugins})
    add_library(ctl_bad_${kind} SHARED ${CMAKE_CURRENT_SOURCE_DIR}/mob/control/test_plugin.c)
    target_include_directories(ctl_bad_${kind} PRIVATE ${CMAKE_SOURCE_DIR}/include)
    target_compile_definitions(ctl_bad_${kind} PRIVATE MS_BAD_PLUGIN_${kind})
    set_target_properties(ctl_bad_${kind} PROPERTIES
      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/mob/control)
    add_dependencies(t_mob_control_plugin ctl_bad_${kind})
    if(kind STREQUAL "segv") # a real segfault under the sanitizers too (UBSan would stop
      target_compile_options(ctl_bad_${kind} PRIVATE -fno-sanitize=all) # it at the store)
    endif()
    target_compile_definitions(t_mob_control_plugin PRIVATE
      MS_BAD_PLUGIN_PATH_${kind}="$<TARGET_FILE:ctl_bad_${kind}>")
  endforeach()
  add_dependencies(t_mob_control_plugin pid_plugin)
  target_compile_definitions(t_mob_control_plugin PRIVATE
    MS_PID_PLUGIN_PATH="$<TARGET_FILE:pid_plugin>")
endif()

# DP closed-loop determinism tests (tests/mob/dp/test_dp_determinism.c): the example
# plug-in examples/plugin-pid as the controller, loaded by path.
if(TARGET t_mob_dp_dp_determinism)
  add_dependencies(t_mob_dp_dp_determinism pid_plugin)
  target_compile_definitions(t_mob_dp_dp_determinism PRIVATE
    MS_PID_PLUGIN_PATH="$<TARGET_FILE:pid_plugin>")
endif()

# The Python package (python/mobshift) under Debian's pytest, against the built
# libmobshift.so and CLI (tests/python; label python). Not in sanitizer builds: a Python
# process cannot load a library built with AddressSanitizer (docs/python.md).
find_program(MS_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(MS_PYTHON3 AND NOT MS_SANITIZE AND TARGET mobshift_shared)
  execute_process(COMMAND ${MS_PYTHON3} -c "import numpy, pytest" RESULT_VARIABLE ms_py_missing
                  OUTPUT_QUIET ERROR_QUIET)
  if(ms_py_missing)
    message(STATUS "tests/python skipped: ${MS_PYTHON3} lacks numpy or pytest (scripts/deps.sh)")
  else()
    add_test(NAME python COMMAND ${MS_PYTHON3} -m pytest -q -p no:cacheprovider
             ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python PROPERTIES LABELS python TIMEOUT 600 ENVIRONMENT
      "MOBSHIFT_LIB=$<TARGET_FILE:mobshift_shared>;MOBSHIFT_CLI=$<TARGET_FILE:mobshift_cli>;MOBSHIFT_SOURCE_DIR=${CMAKE_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
  endif()
endif()
