/*
 * fl_display.h: the extra layers a run writes for display: the foci used
 * and the distortion grid (display.c). Not installed.
 */
#ifndef FL_DISPLAY_H
#define FL_DISPLAY_H

#include "fl_output.h"
#include "focusline.h"

#include <ogr_api.h>
#include <ogr_srs_api.h>

/* Writes the layers focus_lines (kind, w_old, w_new, damping) and
 * focus_points (r_old, r_new) of the model, reprojected from the working
 * CRS by ct (NULL: none) into srs. Widths in working units. Returns the
 * number of layers written, or -1 after a CPLError. */
int fl_display_write_foci(fl_output *out, const fl_model *model,
                          OGRSpatialReferenceH srs,
                          OGRCoordinateTransformationH ct, char **lco);

/* The number of lines of the grid every spacing across frame (xmin,
 * ymin, xmax, ymax): those of constant x and those of constant y. */
double fl_display_grid_lines(const double frame[4], double spacing);

/* Writes the layer grid: lines every spacing across the frame (fields axis
 * "x" or "y" and value, the line's working coordinate), warped and
 * densified at tolerance, reporting its progress (0 to 1) to progress
 * (NULL: none). Returns 1, or -1 after a CPLError or when progress
 * returned FALSE (which says why). */
int fl_display_write_grid(fl_output *out, const fl_model *model,
                          double spacing, double tolerance,
                          OGRSpatialReferenceH srs,
                          OGRCoordinateTransformationH ct, char **lco,
                          GDALProgressFunc progress, void *progress_data);

#endif /* FL_DISPLAY_H */
