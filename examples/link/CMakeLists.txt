# Builds examples/link/link_demo.c against an installed mobshift through its CMake
# package (docs/install.md):
#   cmake -S examples/link -B build-link -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-link && build-link/link_demo module.yaml env-ss5.yaml
# -DLINK_STATIC=ON links libmobshift.a (mobshift::mobshift_static) instead of the
# shared library.
cmake_minimum_required(VERSION 3.18)
project(link_demo LANGUAGES C)
option(LINK_STATIC "link libmobshift.a instead of libmobshift.so" OFF)

find_package(mobshift 0.1 REQUIRED)
add_executable(link_demo link_demo.c)
if(LINK_STATIC)
  target_link_libraries(link_demo PRIVATE mobshift::mobshift_static)
else()
  target_link_libraries(link_demo PRIVATE mobshift::mobshift)
endif()
