add_library(focusline SHARED
  version.c
  error.c
  distortion.c
  frame.c
  focus_line.c
  focus_point.c
  model.c
  blend.c
  smooth_distance.c
  flow_grid.c
  flow_cap.c
  flow_correct.c
  flow.c
  flow_repair.c
  flow_legs.c
  flow_shear.c
  flow_legs_auto.c
  flow_graph.c
  flow_mouths.c
  flow_rings.c
  flow_turns.c
  flow_index.c
  flow_memo.c
  watch.c
  parallel.c
  densify.c
  options.c
  srs.c
  foci.c
  roundabout_scan.c
  feature_batch.c
  run_prepare.c
  roundabout.c
  geometry.c
  output.c
  output_fields.c
  captured_errors.c
  display.c
  quality.c
  warp_dataset.c
  description.c
  view.c)
add_library(focusline::focusline ALIAS focusline)
set_target_properties(focusline PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  C_VISIBILITY_PRESET hidden
  PUBLIC_HEADER "focusline.h;focusline_ogr.h;focusline_view.h")
target_compile_options(focusline PRIVATE ${FOCUSLINE_WARNINGS})
# The exact d_s near the route sums its terms a chunk at a time in a loop
# the compiler vectorises (smooth_distance.c): sqrt without errno and
# arithmetic that may be computed on both sides of a select. Neither
# changes a value (no FMA, no reassociation: the sums are the same bit for
# bit).
set_source_files_properties(smooth_distance.c PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
target_include_directories(focusline PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Threads REQUIRED)
target_link_libraries(focusline PUBLIC GDAL::GDAL PRIVATE GEOS::geos_c Threads::Threads)
if(MATH_LIBRARY)
  target_link_libraries(focusline PRIVATE ${MATH_LIBRARY})
endif()

install(TARGETS focusline EXPORT focuslineTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  PUBLIC_HEADER DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
