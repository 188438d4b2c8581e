/*
 * srs.c: CRSs and reprojection with PROJ, through OGR's OSR API.
 */
#include "fl_srs.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>

OGRSpatialReferenceH fl_srs_from_user(const char *option, const char *def)
{
    OGRSpatialReferenceH srs = OSRNewSpatialReference(NULL);
    if (OSRSetFromUserInput(srs, def) != OGRERR_NONE) {
        OSRRelease(srs);
        CPLError(CE_Failure, CPLE_IllegalArg,
                 "%s: '%s' is not a CRS that GDAL/PROJ knows", option, def);
        return NULL;
    }
    OSRSetAxisMappingStrategy(srs, OAMS_TRADITIONAL_GIS_ORDER);
    return srs;
}

OGRSpatialReferenceH fl_srs_clone(OGRSpatialReferenceH srs)
{
    if (!srs)
        return NULL;
    OGRSpatialReferenceH copy = OSRClone(srs);
    OSRSetAxisMappingStrategy(copy, OAMS_TRADITIONAL_GIS_ORDER);
    return copy;
}

int fl_srs_is_metric_projected(OGRSpatialReferenceH srs)
{
    return srs && OSRIsProjected(srs) && OSRGetLinearUnits(srs, NULL) == 1.0;
}

OGRSpatialReferenceH fl_srs_local_tm(OGRSpatialReferenceH srs, double lon,
                                     double lat)
{
    OGRSpatialReferenceH tm = OSRNewSpatialReference(NULL);
    OSRCopyGeogCSFrom(tm, srs);
    OSRSetProjCS(tm, CPLSPrintf("focusline local Transverse Mercator at "
                                "%.6f %.6f",
                                lon, lat));
    OSRSetTM(tm, lat, lon, 1.0, 0.0, 0.0);
    OSRSetLinearUnits(tm, SRS_UL_METER, 1.0);
    OSRSetAxisMappingStrategy(tm, OAMS_TRADITIONAL_GIS_ORDER);
    return tm;
}

int fl_srs_transform(OGRSpatialReferenceH from, OGRSpatialReferenceH to,
                     OGRCoordinateTransformationH *ct)
{
    *ct = NULL;
    if (!from || !to || OSRIsSame(from, to))
        return 1;
    *ct = OCTNewCoordinateTransformation(from, to);
    if (!*ct) {
        CPLError(CE_Failure, CPLE_AppDefined,
                 "PROJ cannot transform from %s to %s", fl_srs_label(from),
                 fl_srs_label(to));
        return 0;
    }
    return 1;
}

const char *fl_srs_label(OGRSpatialReferenceH srs)
{
    if (!srs)
        return "(no CRS)";
    const char *auth = OSRGetAuthorityName(srs, NULL);
    const char *code = OSRGetAuthorityCode(srs, NULL);
    if (auth && code)
        return CPLSPrintf("%s:%s", auth, code);
    const char *name = OSRGetName(srs);
    return CPLSPrintf("'%s'", name ? name : "unnamed CRS");
}

void fl_srs_release(OGRSpatialReferenceH srs)
{
    if (srs)
        OSRRelease(srs);
}
