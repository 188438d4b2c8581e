/*
 * fl_srs.h: CRSs and reprojection with PROJ, through OGR's OSR API
 * (srs.c). Not installed. Every SRS made here uses the traditional GIS
 * axis order (x = easting or longitude).
 */
#ifndef FL_SRS_H
#define FL_SRS_H

#include <ogr_srs_api.h>

/* An SRS from user input (EPSG:n, WKT, PROJ string, file name). NULL after
 * a CPLError naming the option. Release with OSRRelease. */
OGRSpatialReferenceH fl_srs_from_user(const char *option, const char *def);

/* A copy of srs (which may be NULL) with the traditional axis order, or
 * NULL. Release with OSRRelease. */
OGRSpatialReferenceH fl_srs_clone(OGRSpatialReferenceH srs);

/* Non-zero when srs is projected with a linear unit of one metre. */
int fl_srs_is_metric_projected(OGRSpatialReferenceH srs);

/* A transverse Mercator CRS in metres centred at (lon, lat) on the datum of
 * srs (geographic or projected). Release with OSRRelease. */
OGRSpatialReferenceH fl_srs_local_tm(OGRSpatialReferenceH srs, double lon,
                                     double lat);

/* The transformation from -> to, or NULL in *ct when they are the same
 * CRS. Returns 0 after a CPLError when PROJ cannot make one. Release *ct
 * with OCTDestroyCoordinateTransformation. */
int fl_srs_transform(OGRSpatialReferenceH from, OGRSpatialReferenceH to,
                     OGRCoordinateTransformationH *ct);

/* OSRRelease that accepts NULL. */
void fl_srs_release(OGRSpatialReferenceH srs);

/* A short name for messages: "EPSG:25833" or the CRS's name. Static
 * storage rotating through a few buffers (CPLSPrintf). */
const char *fl_srs_label(OGRSpatialReferenceH srs);

#endif /* FL_SRS_H */
