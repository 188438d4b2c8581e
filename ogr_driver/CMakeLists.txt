# The OGR driver plugin: ogr_FocusLine.so, which GDAL loads from
# GDAL_DRIVER_PATH and registers with RegisterOGRFocusLine. The one C++
# file of the project, a shim over the C view (src/view.c).
enable_language(CXX)
add_library(ogr_FocusLine MODULE ogr_focusline.cpp)
set_target_properties(ogr_FocusLine PROPERTIES
  PREFIX ""
  CXX_STANDARD 11
  CXX_STANDARD_REQUIRED ON
  CXX_EXTENSIONS OFF
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_compile_options(ogr_FocusLine PRIVATE -Wall -Wextra -Werror)
target_link_libraries(ogr_FocusLine PRIVATE focusline GDAL::GDAL)
set(FOCUSLINE_GDAL_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/gdalplugins CACHE STRING
    "Where cmake --install puts the OGR driver plugin (GDAL looks in <libdir>/gdalplugins)")
install(TARGETS ogr_FocusLine LIBRARY DESTINATION ${FOCUSLINE_GDAL_PLUGIN_DIR})
