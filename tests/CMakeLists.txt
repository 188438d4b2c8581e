find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
find_package(Threads REQUIRED)
find_package(Python3 COMPONENTS Interpreter)

# One cmocka executable per file, named after the file.
function(focusline_c_test name)
  add_executable(${name} ${name}.c)
  target_compile_options(${name} PRIVATE ${FOCUSLINE_WARNINGS})
  target_link_libraries(${name} PRIVATE focusline PkgConfig::CMOCKA
                        Threads::Threads ${MATH_LIBRARY})
  add_test(NAME ${name} COMMAND ${name} ${ARGN})
endfunction()

focusline_c_test(test_distortion)
focusline_c_test(test_focus_line)
focusline_c_test(test_focus_point)
focusline_c_test(test_blend)
focusline_c_test(test_model)
focusline_c_test(test_densify)
focusline_c_test(test_threads)
focusline_c_test(test_flow)
focusline_c_test(test_parallel)
focusline_c_test(test_watch)
target_sources(test_parallel PRIVATE ${PROJECT_SOURCE_DIR}/src/parallel.c)
focusline_c_test(test_flow_memo)
target_sources(test_flow_memo PRIVATE ${PROJECT_SOURCE_DIR}/src/flow_memo.c)
# The repair's internals, which the library hides: the flow model's
# sources compiled into the test itself.
set(FLOW_SOURCES version.c error.c distortion.c frame.c focus_line.c focus_point.c
    model.c blend.c smooth_distance.c flow_grid.c flow_cap.c flow_correct.c flow.c flow_repair.c
    flow_legs.c flow_shear.c flow_legs_auto.c flow_graph.c flow_mouths.c flow_rings.c
    flow_turns.c flow_index.c flow_memo.c watch.c parallel.c roundabout.c)
list(TRANSFORM FLOW_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/src/)
function(focusline_flow_test name)
  add_executable(${name} ${name}.c ${FLOW_SOURCES})
  target_compile_options(${name} PRIVATE ${FOCUSLINE_WARNINGS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src
                             ${PROJECT_BINARY_DIR}/src)
  target_link_libraries(${name} PRIVATE PkgConfig::CMOCKA Threads::Threads GDAL::GDAL
                        ${MATH_LIBRARY})
  add_test(NAME ${name} COMMAND ${name})
endfunction()
focusline_flow_test(test_flow_repair)
focusline_flow_test(test_flow_correct)
focusline_c_test(test_flow_legs)
target_sources(test_flow_legs PRIVATE ${PROJECT_SOURCE_DIR}/src/flow_legs.c
               ${PROJECT_SOURCE_DIR}/src/focus_line.c ${PROJECT_SOURCE_DIR}/src/frame.c
               ${PROJECT_SOURCE_DIR}/src/distortion.c ${PROJECT_SOURCE_DIR}/src/error.c)
focusline_c_test(test_reference_cases ${CMAKE_CURRENT_SOURCE_DIR}/data/reference_cases.txt)
focusline_c_test(test_warp_options ${PROJECT_SOURCE_DIR}/testdata/town.gpkg
                 ${CMAKE_CURRENT_BINARY_DIR}/scratch_warp_options)
target_link_libraries(test_warp_options PRIVATE GDAL::GDAL)
focusline_c_test(test_view ${PROJECT_SOURCE_DIR}/testdata/town.gpkg
                 ${CMAKE_CURRENT_BINARY_DIR}/scratch_view)
target_link_libraries(test_view PRIVATE GDAL::GDAL)

# The reference file is what the independent script computes today.
if(Python3_Interpreter_FOUND)
  add_test(NAME reference_cases_are_current
           COMMAND ${Python3_EXECUTABLE}
                   ${CMAKE_CURRENT_SOURCE_DIR}/reference/model_reference.py
                   --check ${CMAKE_CURRENT_SOURCE_DIR}/data/reference_cases.txt)
endif()

# The public header compiles as plain C on its own, with nothing before it.
add_test(NAME public_header_compiles_alone
         COMMAND ${CMAKE_C_COMPILER} -std=c11 -pedantic-errors -Wall -Wextra
                 -Werror -fsyntax-only -x c
                 ${PROJECT_SOURCE_DIR}/src/focusline.h)

# An installed libfocusline can be found with find_package and pkg-config.
# Not under the sanitizers: the consumer is built without them.
if(NOT FOCUSLINE_SANITIZE)
  add_test(NAME installed_library_is_found_by_cmake_and_pkg_config
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.sh
                   ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/install_consumer)
endif()

# ogrfocusline as a user runs it: pytest under Debian's python3 (osgeo).
set(FOCUSLINE_PYTEST_ENV
    "FOCUSLINE_OGRFOCUSLINE=$<TARGET_FILE:ogrfocusline>"
    "FOCUSLINE_LIBRARY=$<TARGET_FILE:focusline>"
    "FOCUSLINE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "FOCUSLINE_BUILD_DIR=${PROJECT_BINARY_DIR}"
    "FOCUSLINE_SHARED_DATA=${PROJECT_SOURCE_DIR}/../shared/data"
    "PROJ_NETWORK=OFF")
if(FOCUSLINE_SANITIZE)
  # Python is not built with the sanitizers: tests that load the library
  # into the interpreter (ctypes) skip themselves
  list(APPEND FOCUSLINE_PYTEST_ENV "FOCUSLINE_SANITIZED=1")
endif()

# A pytest suite (a folder of tests/) as one CTest test.
function(focusline_pytest name folder)
  add_test(NAME ${name}
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/${folder})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "${FOCUSLINE_PYTEST_ENV};QT_QPA_PLATFORM=offscreen")
endfunction()

focusline_pytest(ogrfocusline_pytest utility)

# Every option of ogrfocusline --help is documented, in the page and the man page.
if(SPHINX_BUILD)
  add_test(NAME every_option_is_documented
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_options_documented.py
                   $<TARGET_FILE:ogrfocusline> ${PROJECT_SOURCE_DIR}/docs/ogrfocusline.rst
                   ${FOCUSLINE_MAN})
endif()

# Not under the sanitizers: QGIS's Python, ogrinfo and ogr2ogr cannot load a
# sanitized library or plugin.
if(NOT FOCUSLINE_SANITIZE)
  # the QGIS plugin in real QGIS 3.22, headless
  focusline_pytest(qgis_plugin_pytest plugin)
  # the plugin zip holds the plugin and the library, as "Install from ZIP" needs
  add_test(NAME plugin_zip_is_installable
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plugin/check_zip.py
                   ${PROJECT_BINARY_DIR}/focusline-plugin-${PROJECT_VERSION}.zip)
  # the OGR driver plugin through GDAL's own programs and QGIS
  focusline_pytest(ogr_driver_pytest driver)
endif()
