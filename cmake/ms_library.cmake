# The libraries a program outside the tree links (docs/install.md), made of the
# layers' objects (ms_<layer>_objs, compiled once for these and for the layers' own
# static libraries):
#   mobshift_shared  lib/libmobshift.so.0.1.0, soname libmobshift.so.0; exports only
#                    the public API (a version script generated from the declarations
#                    in include/mobshift/*.h by cmake/ms_exports.cmake)
#   mobshift_static  lib/libmobshift.a, every layer in one archive
get_property(ms_objects GLOBAL PROPERTY MS_LAYER_OBJECTS)
set(ms_lib_dir ${CMAKE_BINARY_DIR}/lib)

file(GLOB ms_public_headers CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/include/mobshift/*.h)
set(ms_version_script ${CMAKE_BINARY_DIR}/mobshift.map)
add_custom_command(
  OUTPUT ${ms_version_script}
  COMMAND ${CMAKE_COMMAND} -DHEADER_DIR=${CMAKE_SOURCE_DIR}/include/mobshift
          -DOUTPUT=${ms_version_script} -P ${CMAKE_SOURCE_DIR}/cmake/ms_exports.cmake
  DEPENDS ${ms_public_headers} ${CMAKE_SOURCE_DIR}/cmake/ms_exports.cmake
  COMMENT "Export list of libmobshift.so from include/mobshift/*.h")
add_custom_target(mobshift_exports DEPENDS ${ms_version_script})

# The libraries the layers need, in one place for both libraries and for mobshift.pc.
set(ms_link_deps PkgConfig::FYAML PkgConfig::SQLITE ${MATH_LIB} ${CMAKE_DL_LIBS})

add_library(mobshift_shared SHARED ${ms_objects})
add_dependencies(mobshift_shared mobshift_exports)
target_link_libraries(mobshift_shared PRIVATE ${ms_link_deps})
target_link_options(mobshift_shared PRIVATE "LINKER:--version-script=${ms_version_script}")
# Every symbol resolved at link time: a library the layers need and the link forgot is
# an error here, not in a user's program. Not in sanitizer builds: clang leaves the
# sanitizer runtime to the executable.
if(NOT MS_SANITIZE AND NOT MS_FUZZ)
  target_link_options(mobshift_shared PRIVATE "LINKER:--no-undefined")
endif()
set_target_properties(mobshift_shared PROPERTIES
  OUTPUT_NAME mobshift
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  LIBRARY_OUTPUT_DIRECTORY ${ms_lib_dir}
  LINK_DEPENDS ${ms_version_script})
target_include_directories(mobshift_shared INTERFACE
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>)

add_library(mobshift_static STATIC ${ms_objects})
foreach(dep ${ms_link_deps}) # once installed, plain names instead (ms_install.cmake)
  target_link_libraries(mobshift_static INTERFACE $<BUILD_INTERFACE:${dep}>)
endforeach()
set_target_properties(mobshift_static PROPERTIES
  OUTPUT_NAME mobshift
  ARCHIVE_OUTPUT_DIRECTORY ${ms_lib_dir})
target_include_directories(mobshift_static INTERFACE
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>)
