add_executable(ogrfocusline ogrfocusline.c)
target_compile_options(ogrfocusline PRIVATE ${FOCUSLINE_WARNINGS})
target_link_libraries(ogrfocusline PRIVATE focusline GDAL::GDAL)
install(TARGETS ogrfocusline RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
