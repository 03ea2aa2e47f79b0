# What the CLI knows of its own build and install (apps/mobshift/main.c, data_dir.c):
# the build information `mobshift version` prints, regenerated at every build, and
# where the shipped data is relative to the binary (docs/install.md, "Relocation").
include(GNUInstallDirs)

set(ms_gen_dir ${CMAKE_BINARY_DIR}/generated)
set(ms_build_info ${ms_gen_dir}/ms_build_info.h)
set(ms_options "MPI $<IF:$<BOOL:${MS_WITH_MPI}>,on,off>, sanitizers $<IF:$<BOOL:${MS_SANITIZE}>,on,off>")
if(ms_ipo AND CMAKE_BUILD_TYPE STREQUAL "Release")
  string(APPEND ms_options ", LTO")
endif()
# No OUTPUT: a target always out of date, so git describe is read at every build; the
# header is rewritten only when its text changes.
add_custom_target(mobshift_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${ms_build_info}
          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          "-DCOMPILER=${CMAKE_C_COMPILER_ID} ${CMAKE_C_COMPILER_VERSION}"
          "-DOPTIONS=${ms_options}" -P ${CMAKE_SOURCE_DIR}/cmake/ms_build_info.cmake
  BYPRODUCTS ${ms_build_info}
  COMMENT "Build information for mobshift version"
  VERBATIM)
add_dependencies(mobshift_cli mobshift_build_info)
target_include_directories(mobshift_cli PRIVATE ${ms_gen_dir})

# The data folder relative to the bin folder, for a prefix that may be moved; an
# absolute DATADIR (-DCMAKE_INSTALL_DATADIR=/usr/share) stays absolute.
if(IS_ABSOLUTE "${CMAKE_INSTALL_DATADIR}")
  set(ms_data_rel "${CMAKE_INSTALL_DATADIR}/mobshift")
else()
  file(RELATIVE_PATH ms_data_rel /prefix/${CMAKE_INSTALL_BINDIR}
       /prefix/${CMAKE_INSTALL_DATADIR}/mobshift)
endif()
set_property(SOURCE ${CMAKE_SOURCE_DIR}/apps/mobshift/data_dir.c APPEND PROPERTY
  COMPILE_DEFINITIONS MS_DATA_REL="${ms_data_rel}" MS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
