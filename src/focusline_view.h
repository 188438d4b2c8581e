/*
 * focusline_view.h: a warped map as a read-only set of OGR layers whose
 * features are warped as they are read. This is the C core of the OGR
 * driver plugin (ogr_driver/), which adapts it to GDAL's C++ classes; it
 * is usable from C directly.
 *
 * A view is opened from a description file (<FocusLineDataSource>, see
 * docs/driver.rst) or a connection string "FOCUSLINE:<ogrfocusline
 * options> <source>...". Both are turned into ogrfocusline's options and
 * parsed by fl_warp_options_new: one parser, one meaning.
 *
 * Errors are CPLErrors. A view and its layers are not thread-safe (as GDAL
 * datasets are not).
 */
#ifndef FOCUSLINE_VIEW_H
#define FOCUSLINE_VIEW_H

#include "focusline_ogr.h"

#include <ogr_api.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fl_view fl_view;
typedef struct fl_view_layer fl_view_layer;

/** Non-zero when name is a FOCUSLINE: connection string, or header (the
 * first header_len bytes of a file, may be NULL) starts a description.
 * Cheap: looks at the bytes only. */
FL_API int fl_view_identify(const char *name, const char *header, int header_len);

/** Opens a view (a description file or a FOCUSLINE: string). NULL after a
 * CPLError naming the problem. The caller owns the view; release with
 * fl_view_close. */
FL_API fl_view *fl_view_open(const char *name);

/** Releases a view and its layers. Accepts NULL. */
FL_API void fl_view_close(fl_view *view);

/** The number of layers: every source layer, then the display layers
 * (focus_lines, focus_points, grid). */
FL_API int fl_view_layer_count(const fl_view *view);

/** Layer i (owned by the view), or NULL. */
FL_API fl_view_layer *fl_view_layer_at(fl_view *view, int i);

/** The layer's name and definition (owned by the view). */
FL_API const char *fl_view_layer_name(const fl_view_layer *layer);
FL_API OGRFeatureDefnH fl_view_layer_defn(fl_view_layer *layer);

/** Starts reading the layer from its first feature. */
FL_API void fl_view_layer_reset(fl_view_layer *layer);

/** The next feature, warped (the caller owns it; OGR_F_Destroy), or NULL
 * at the end or after a CPLError. No filter is applied here. */
FL_API OGRFeatureH fl_view_layer_next(fl_view_layer *layer);

/** The feature with this FID, warped (the caller owns it), or NULL. */
FL_API OGRFeatureH fl_view_layer_get(fl_view_layer *layer, GIntBig fid);

/** The number of features (-1 when the source cannot tell without
 * reading and force is 0). Attribute filters set with
 * fl_view_layer_set_attribute_filter are taken into account. */
FL_API GIntBig fl_view_layer_feature_count(fl_view_layer *layer, int force);

/** Passes an attribute filter down to the source layer (attributes are
 * not changed by the warp). NULL clears it. Returns OGRERR_NONE or an
 * error after a CPLError. */
FL_API OGRErr fl_view_layer_set_attribute_filter(fl_view_layer *layer, const char *where);

/** Non-zero when the source layer can fetch features by FID. */
FL_API int fl_view_layer_random_read(const fl_view_layer *layer);

#ifdef __cplusplus
}
#endif

#endif /* FOCUSLINE_VIEW_H */
