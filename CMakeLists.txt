cmake_minimum_required(VERSION 3.18)
project(focusline VERSION 0.1.0 LANGUAGES C
        DESCRIPTION "Focus Line map distortion for tactile route maps")

include(GNUInstallDirs)

option(FOCUSLINE_BUILD_TESTS "Build the tests" ON)
option(FOCUSLINE_BUILD_BENCH "Build the benchmarks (never run as tests)" ON)
option(FOCUSLINE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# The warp is arithmetic: -O3 instead of -O2 makes the flow model 6-8 %
# faster with the same results bit for bit (no fast-math: IEEE order kept);
# the debug information stays.
string(REPLACE "-O2" "-O3" CMAKE_C_FLAGS_RELWITHDEBINFO "${CMAKE_C_FLAGS_RELWITHDEBINFO}")

# The project's own code is held to these; dependencies' headers are
# included as SYSTEM so they are not.
set(FOCUSLINE_WARNINGS -Wall -Wextra -Werror -Wpedantic -Wshadow
    -Wstrict-prototypes -Wmissing-prototypes)

if(FOCUSLINE_SANITIZE)
  set(FOCUSLINE_SANITIZER_FLAGS -fsanitize=address,undefined
      -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${FOCUSLINE_SANITIZER_FLAGS})
  add_link_options(${FOCUSLINE_SANITIZER_FLAGS})
endif()

find_library(MATH_LIBRARY m)
find_package(GDAL 3.6 REQUIRED)
find_package(GEOS 3.9 REQUIRED CONFIG)

add_subdirectory(src)
add_subdirectory(apps)
add_subdirectory(plugin)
add_subdirectory(ogr_driver)
add_subdirectory(examples)

# The manual page, built with Sphinx from docs/ogrfocusline.rst.
find_program(SPHINX_BUILD sphinx-build)
if(SPHINX_BUILD)
  set(FOCUSLINE_MAN ${CMAKE_CURRENT_BINARY_DIR}/man/ogrfocusline.1)
  add_custom_command(OUTPUT ${FOCUSLINE_MAN}
    COMMAND ${SPHINX_BUILD} -q -b man ${CMAKE_CURRENT_SOURCE_DIR}/docs
            ${CMAKE_CURRENT_BINARY_DIR}/man
    DEPENDS docs/ogrfocusline.rst docs/conf.py docs/index.rst
    COMMENT "Building the manual page ogrfocusline(1)")
  add_custom_target(man ALL DEPENDS ${FOCUSLINE_MAN})
  install(FILES ${FOCUSLINE_MAN} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "sphinx-build not found: the manual page is not built")
endif()

if(FOCUSLINE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FOCUSLINE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# --- packaging: CMake package config and pkg-config --------------------
include(CMakePackageConfigHelpers)
set(FOCUSLINE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/focusline)
install(EXPORT focuslineTargets NAMESPACE focusline::
        DESTINATION ${FOCUSLINE_CMAKE_DIR})
configure_package_config_file(cmake/focuslineConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/focuslineConfig.cmake
  INSTALL_DESTINATION ${FOCUSLINE_CMAKE_DIR})
write_basic_package_version_file(
  ${CMAKE_CURRENT_BINARY_DIR}/focuslineConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/focuslineConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/focuslineConfigVersion.cmake
        DESTINATION ${FOCUSLINE_CMAKE_DIR})
# A relocatable .pc file: the prefix is found from the file's own place.
file(RELATIVE_PATH FOCUSLINE_PC_TO_PREFIX
     /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" FOCUSLINE_PC_TO_PREFIX "${FOCUSLINE_PC_TO_PREFIX}")
configure_file(cmake/focusline.pc.in ${CMAKE_CURRENT_BINARY_DIR}/focusline.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/focusline.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
