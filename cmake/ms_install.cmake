# `cmake --install BUILD --prefix P` (docs/install.md): the CLI, both libraries, the
# public headers, mobshift.pc, the CMake package mobshift::mobshift, the shipped models,
# the man pages and the bash completion (cmake/ms_manpages.cmake). Every path is
# GNUInstallDirs', and every file that names another does it relative to itself, so an
# installed tree can be moved.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(MS_INSTALL_DATA_DIR ${CMAKE_INSTALL_DATADIR}/mobshift)
set(MS_INSTALL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mobshift)

# What a program linking libmobshift.a needs after it, as plain names once installed
# (the build's PkgConfig:: targets do not exist in another project).
foreach(lib fyaml sqlite3 m dl)
  target_link_libraries(mobshift_static INTERFACE $<INSTALL_INTERFACE:${lib}>)
endforeach()
set_target_properties(mobshift_shared PROPERTIES EXPORT_NAME mobshift)
set_target_properties(mobshift_static PROPERTIES EXPORT_NAME mobshift_static)

install(TARGETS mobshift_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS mobshift_shared mobshift_static EXPORT mobshiftTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} NAMELINK_COMPONENT Development
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/include/mobshift DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")

# pkg-config: the prefix is ${pcfiledir}/<this>, the way up from LIBDIR/pkgconfig.
file(RELATIVE_PATH MS_PC_PREFIX_REL /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(${CMAKE_SOURCE_DIR}/cmake/mobshift.pc.in ${CMAKE_BINARY_DIR}/mobshift.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/mobshift.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# CMake package: find_package(mobshift) gives mobshift::mobshift (shared) and
# mobshift::mobshift_static; 0.x releases are compatible within one minor version.
install(EXPORT mobshiftTargets NAMESPACE mobshift:: DESTINATION ${MS_INSTALL_CMAKE_DIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/mobshiftConfig.cmake.in
  ${CMAKE_BINARY_DIR}/mobshiftConfig.cmake
  INSTALL_DESTINATION ${MS_INSTALL_CMAKE_DIR}
  PATH_VARS MS_INSTALL_DATA_DIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/mobshiftConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/mobshiftConfig.cmake
  ${CMAKE_BINARY_DIR}/mobshiftConfigVersion.cmake DESTINATION ${MS_INSTALL_CMAKE_DIR})

# The shipped data: every model, and the hydrodynamic data and files they name, which
# all live under models/ and name each other by relative paths.
install(DIRECTORY ${CMAKE_SOURCE_DIR}/models DESTINATION ${MS_INSTALL_DATA_DIR})

# Man pages (one per command, by help2man from the same --help text) and the bash
# completion, both generated from the built binary whenever it changes.
find_program(MS_HELP2MAN help2man)
set(ms_man_dir ${CMAKE_BINARY_DIR}/man/man1)
set(ms_completion ${CMAKE_BINARY_DIR}/completion/mobshift)
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/man/stamp ${ms_completion}
  COMMAND ${CMAKE_COMMAND} -DMOBSHIFT=$<TARGET_FILE:mobshift_cli> -DVERSION=${PROJECT_VERSION}
          -DHELP2MAN=${MS_HELP2MAN} -DMAN_DIR=${ms_man_dir} -DCOMPLETION=${ms_completion}
          -DWORK_DIR=${CMAKE_BINARY_DIR}/man/work
          -DFILTER=${CMAKE_SOURCE_DIR}/cmake/ms_help2man_filter.awk -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -P ${CMAKE_SOURCE_DIR}/cmake/ms_cli_docs.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_BINARY_DIR}/man/stamp
  DEPENDS mobshift_cli ${CMAKE_SOURCE_DIR}/cmake/ms_cli_docs.cmake
          ${CMAKE_SOURCE_DIR}/cmake/ms_help2man_filter.awk
  COMMENT "Man pages and bash completion from mobshift --help"
  VERBATIM)
add_custom_target(mobshift_man ALL DEPENDS ${CMAKE_BINARY_DIR}/man/stamp)
install(DIRECTORY ${ms_man_dir} DESTINATION ${CMAKE_INSTALL_MANDIR} OPTIONAL)
install(FILES ${ms_completion} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
