# The QGIS plugin: `cmake --build build --target plugin_zip` packs it with
# the library into build/focusline-plugin-<version>.zip for QGIS's "Install
# from ZIP"; `cmake --install` puts it into <datadir>/qgis/python/plugins.
file(GLOB_RECURSE FOCUSLINE_PLUGIN_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     focusline/*.py focusline/metadata.txt)
set(FOCUSLINE_PLUGIN_STAGE ${CMAKE_CURRENT_BINARY_DIR}/stage)
set(FOCUSLINE_PLUGIN_ZIP ${PROJECT_BINARY_DIR}/focusline-plugin-${PROJECT_VERSION}.zip)
add_custom_command(OUTPUT ${FOCUSLINE_PLUGIN_ZIP}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${FOCUSLINE_PLUGIN_STAGE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FOCUSLINE_PLUGIN_STAGE}/focusline/lib
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/focusline
          ${FOCUSLINE_PLUGIN_STAGE}/focusline
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:focusline>
          ${FOCUSLINE_PLUGIN_STAGE}/focusline/lib/$<TARGET_SONAME_FILE_NAME:focusline>
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${FOCUSLINE_PLUGIN_STAGE}/focusline/__pycache__
          ${FOCUSLINE_PLUGIN_STAGE}/focusline/algorithms/__pycache__
  COMMAND ${CMAKE_COMMAND} -E chdir ${FOCUSLINE_PLUGIN_STAGE}
          ${CMAKE_COMMAND} -E tar cf ${FOCUSLINE_PLUGIN_ZIP} --format=zip focusline
  DEPENDS focusline ${FOCUSLINE_PLUGIN_FILES}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "Packing the QGIS plugin with libfocusline into ${FOCUSLINE_PLUGIN_ZIP}")
add_custom_target(plugin_zip ALL DEPENDS ${FOCUSLINE_PLUGIN_ZIP})

set(FOCUSLINE_QGIS_PLUGIN_DIR ${CMAKE_INSTALL_DATADIR}/qgis/python/plugins
    CACHE STRING "Where cmake --install puts the QGIS plugin")
install(DIRECTORY focusline DESTINATION ${FOCUSLINE_QGIS_PLUGIN_DIR}
        PATTERN __pycache__ EXCLUDE)
# the installed plugin finds the installed library by its place relative
# to the plugin folder
file(RELATIVE_PATH FOCUSLINE_PLUGIN_TO_LIB /prefix/${FOCUSLINE_QGIS_PLUGIN_DIR}/focusline
     /prefix/${CMAKE_INSTALL_LIBDIR})
configure_file(install_paths.py.in ${CMAKE_CURRENT_BINARY_DIR}/_install_paths.py @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_install_paths.py
        DESTINATION ${FOCUSLINE_QGIS_PLUGIN_DIR}/focusline)
