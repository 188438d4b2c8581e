/*
 * output_fields.c: a source field in an output layer, as the output's
 * format can hold it. ogr2ogr passes every field on and drops, with an
 * error message, those the driver refuses (and FlatGeobuf takes a list
 * field, then fails on the first feature); here a list or Binary field
 * that the format does not list as a field type is written as String,
 * with the values as OGR gives them as text ("(2:a,b)", hex), as GDAL's
 * GeoPackage driver does by itself, and an Integer64 as Real, as ogr2ogr
 * does; a field the format cannot create at all (DXF and GPX have fixed
 * fields) is left out. Each with a warning.
 */
#include "fl_output.h"
#include "fl_ogr_internal.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <ogr_api.h>

#include <string.h>

/* Whether the format lists type t among the field types it creates
 * (DMD_CREATIONFIELDDATATYPES, a list of names); 1 when it lists none. */
static int lists_type(GDALDriverH drv, OGRFieldType t)
{
    const char *types = GDALGetMetadataItem(drv, GDAL_DMD_CREATIONFIELDDATATYPES, NULL);
    if (!types)
        return 1;
    char **names = CSLTokenizeString2(types, " ", 0);
    const int found = CSLFindString(names, OGR_GetFieldTypeName(t)) >= 0;
    CSLDestroy(names);
    return found;
}

static int is_list_or_binary(OGRFieldType t)
{
    return t == OFTIntegerList || t == OFTInteger64List || t == OFTRealList ||
           t == OFTStringList || t == OFTBinary;
}

/* The type the field is written as: String for a list or Binary, Real
 * for an Integer64 (as ogr2ogr does), where the format lists the field's
 * type but not that one; the field's own type otherwise. */
static OGRFieldType written_type(GDALDriverH drv, OGRFieldType t)
{
    if (lists_type(drv, t))
        return t;
    if (is_list_or_binary(t) && lists_type(drv, OFTString))
        return OFTString;
    if (t == OFTInteger64 && lists_type(drv, OFTReal))
        return OFTReal;
    return t;
}

int fl_output_create_field(GDALDriverH drv, OGRLayerH dst, const char *layer,
                           OGRFieldDefnH fd)
{
    const OGRFieldType t = OGR_Fld_GetType(fd), as = written_type(drv, t);
    const char *name = OGR_Fld_GetNameRef(fd);
    OGRFieldDefnH other = NULL;
    if (as != t) {
        other = OGR_Fld_Create(name, as);
        OGR_Fld_SetNullable(other, OGR_Fld_IsNullable(fd));
        CPLError(CE_Warning, CPLE_AppDefined,
                 "field '%s' of layer '%s' is written as %s: %s has no %s fields", name,
                 layer, OGR_GetFieldTypeName(as), GDALGetDriverShortName(drv),
                 OGR_GetFieldTypeName(t));
    }
    const OGRErr e = OGR_L_CreateField(dst, other ? other : fd, TRUE);
    if (other)
        OGR_Fld_Destroy(other);
    if (e != OGRERR_NONE) {
        /* the reason without the line breaks some drivers end it with */
        char *why = CPLStrdup(CPLGetLastErrorMsg());
        for (char *c = why; *c; c++)
            if (*c == '\n')
                *c = ' ';
        for (size_t n = strlen(why); n > 0 && why[n - 1] == ' '; n--)
            why[n - 1] = '\0';
        CPLError(CE_Warning, CPLE_AppDefined, "field '%s' of layer '%s' is left out: %s",
                 name, layer, why);
        CPLFree(why);
        return -1;
    }
    /* by name: a driver may put the field elsewhere (GPX has fixed
     * fields) or launder its name (Shapefile), then it was appended */
    OGRFeatureDefnH ddefn = OGR_L_GetLayerDefn(dst);
    const int by_name = OGR_FD_GetFieldIndex(ddefn, name);
    return by_name >= 0 ? by_name : OGR_FD_GetFieldCount(ddefn) - 1;
}
