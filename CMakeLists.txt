cmake_minimum_required(VERSION 3.18)
project(mobshift VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MS_WERROR "Treat warnings as errors" ON)
option(MS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MS_BUILD_BENCH "Build the benchmarks in bench/" OFF)
option(MS_FUZZ "Build the libFuzzer targets in tests/fuzz (clang)" OFF)
option(MS_WITH_MPI "mobshift plan run under mpirun (Open MPI: apps/mobshift/plan_mpi.c)" OFF)

# Determinism: no fused multiply-add contraction, so gcc and clang builds agree with
# themselves across optimisation levels on the same machine kind.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off)
if(MS_WERROR)
  add_compile_options(-Werror)
endif()
add_compile_definitions(_POSIX_C_SOURCE=200809L)
if(MS_SANITIZE)
  # float-cast-overflow is not part of GCC's `undefined`: a double too large for the
  # integer it is converted to (a step count from --duration 1e30) must stop the test
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
if(MS_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Optimised builds inline across files (the kernel calls user callbacks that call
# back into the kernel for every value they read).
include(CheckIPOSupported)
check_ipo_supported(RESULT ms_ipo OUTPUT ms_ipo_msg LANGUAGES C)
if(ms_ipo)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELEASE ON)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(FYAML REQUIRED IMPORTED_TARGET libfyaml)
pkg_check_modules(SQLITE REQUIRED IMPORTED_TARGET sqlite3)
find_library(MATH_LIB m)

# One static library per layer; each links only to the layers below it
# (ARCHITECTURE.md §1). Sources are found by folder, so a new file needs no edit here.
# Each layer's sources compile once, into an object library ms_<layer>_objs; the
# layer's static library and the installed libmobshift.so / libmobshift.a
# (cmake/ms_library.cmake) are all made of those objects.
function(ms_layer name)
  cmake_parse_arguments(L "" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.c)
  set(incs ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src)
  if(srcs)
    add_library(ms_${name}_objs OBJECT ${srcs})
    target_include_directories(ms_${name}_objs PUBLIC ${incs})
    target_link_libraries(ms_${name}_objs PUBLIC ${L_DEPS})
    set_target_properties(ms_${name}_objs PROPERTIES POSITION_INDEPENDENT_CODE ON)
    add_library(ms_${name} STATIC $<TARGET_OBJECTS:ms_${name}_objs>)
    target_include_directories(ms_${name} PUBLIC ${incs})
    target_link_libraries(ms_${name} PUBLIC ${L_DEPS})
    set_property(GLOBAL APPEND PROPERTY MS_LAYER_OBJECTS $<TARGET_OBJECTS:ms_${name}_objs>)
  else() # a layer not written yet
    add_library(ms_${name} INTERFACE)
    target_include_directories(ms_${name} INTERFACE ${incs})
    target_link_libraries(ms_${name} INTERFACE ${L_DEPS})
  endif()
endfunction()

ms_layer(base   DEPS PkgConfig::FYAML ${MATH_LIB} ${CMAKE_DL_LIBS})
ms_layer(hybrid DEPS ms_base)
ms_layer(mob    DEPS ms_hybrid)
ms_layer(shift  DEPS ms_hybrid ms_mob)
ms_layer(eval   DEPS ms_mob ms_shift PkgConfig::SQLITE)
# The view's page template, kept readable in share/view/, compiled into the eval layer as
# the C string ms_view_template (cmake/ms_embed.cmake, docs/view.md).
include(cmake/ms_embed.cmake)
ms_embed(ms_eval_objs ${CMAKE_SOURCE_DIR}/share/view/view.html.in ms_view_template)

# What the tests, the benchmarks and the CLI link: the layers' static libraries.
add_library(mobshift INTERFACE)
target_link_libraries(mobshift INTERFACE ms_eval ms_shift ms_mob ms_hybrid ms_base)

# The installed libraries: libmobshift.so (public API only) and libmobshift.a.
include(cmake/ms_library.cmake)

file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/mobshift/*.c)
if(NOT MS_WITH_MPI) # the MPI scheduler only in the MPI variant (docs/eval.md)
  list(REMOVE_ITEM app_srcs ${CMAKE_SOURCE_DIR}/apps/mobshift/plan_mpi.c)
endif()
add_executable(mobshift_cli ${app_srcs})
set_target_properties(mobshift_cli PROPERTIES OUTPUT_NAME mobshift RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(mobshift_cli PRIVATE mobshift)
include(cmake/ms_cli.cmake)
if(MS_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  target_link_libraries(mobshift_cli PRIVATE MPI::MPI_C)
  target_compile_definitions(mobshift_cli PRIVATE MS_WITH_MPI=1)
endif()

add_subdirectory(examples)

# cmake --install: binary, libraries, headers, pkg-config and CMake packages, models,
# man pages, completion (docs/install.md).
include(cmake/ms_install.cmake)

enable_testing()
if(NOT MS_FUZZ)
  add_subdirectory(tests)
endif()
if(MS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(MS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
