/*
 * output.c: the output dataset of a run. It is written under a temporary
 * name next to the destination and renamed only when complete, so a failed
 * or cancelled run leaves nothing behind and an existing output is replaced
 * only at the very end, and only with -overwrite.
 */
/* stat64 (VSIStatBufL) and getpid are POSIX and LFS, not C11 */
#define _GNU_SOURCE
#include "fl_output.h"
#include "fl_ogr_internal.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <cpl_vsi.h>

#include <stdio.h>
#include <string.h>
#include <unistd.h>

static int is_stream(const char *dest)
{
    return STARTS_WITH_CI(dest, "/vsistdout");
}

static int can_create_vector(GDALDriverH drv)
{
    return GDALGetMetadataItem(drv, GDAL_DCAP_VECTOR, NULL) &&
           GDALGetMetadataItem(drv, GDAL_DCAP_CREATE, NULL);
}

/* Whether drv lists ext (without the dot) among its extensions. */
static int lists_ext(GDALDriverH drv, const char *ext)
{
    const char *exts = GDALGetMetadataItem(drv, GDAL_DMD_EXTENSIONS, NULL);
    char **list = CSLTokenizeString(exts ? exts : "");
    const int found = ext[0] && CSLFindString(list, ext) >= 0;
    CSLDestroy(list);
    return found;
}

/* The last two parts of the file name's extension ("shp.zip" of
 * "out.shp.zip"), or "" when it has fewer; points into name. */
static const char *double_ext(const char *name)
{
    const char *file = CPLGetFilename(name);
    const char *last = strrchr(file, '.');
    if (!last || last == file)
        return "";
    for (const char *c = last - 1; c > file; c--)
        if (*c == '.')
            return c + 1;
    return "";
}

/* The extension of dest that names the dataset: its last two parts where
 * drv lists them (a zipped shapefile, out.shp.zip), else its last part
 * (which may be "" or one drv does not list); points into dest. */
static const char *dataset_ext(GDALDriverH drv, const char *dest)
{
    const char *two = double_ext(dest);
    if (drv && lists_ext(drv, two))
        return two;
    const char *dot = strrchr(CPLGetFilename(dest), '.');
    return dot && dot != CPLGetFilename(dest) ? dot + 1 : "";
}

/* The first vector driver that creates datasets with dest's extension,
 * its double one first (out.shp.zip). */
static GDALDriverH guess_driver(const char *dest)
{
    const char *exts[2] = {double_ext(dest), dataset_ext(NULL, dest)};
    for (int e = 0; e < 2; e++)
        for (int i = 0; exts[e][0] && i < GDALGetDriverCount(); i++) {
            GDALDriverH drv = GDALGetDriver(i);
            if (can_create_vector(drv) && lists_ext(drv, exts[e]))
                return drv;
        }
    return NULL;
}

static int exists(const char *path)
{
    VSIStatBufL st;
    return VSIStatExL(path, &st, VSI_STAT_EXISTS_FLAG) == 0;
}

/* Deletes a dataset the way its driver knows, or as plain files. */
static void remove_dataset(GDALDriverH drv, const char *path)
{
    CPLPushErrorHandler(CPLQuietErrorHandler);
    if (!drv || GDALDeleteDataset(drv, path) != CE_None || exists(path)) {
        VSIStatBufL st;
        if (VSIStatL(path, &st) == 0 && VSI_ISDIR(st.st_mode))
            VSIRmdirRecursive(path);
        else
            VSIUnlink(path);
    }
    CPLPopErrorHandler();
}

/* path without "." ext at its end (all of it when ext is ""). A copy,
 * the caller's. */
static char *stem_of(const char *path, const char *ext)
{
    const size_t n = strlen(path), k = ext[0] ? strlen(ext) + 1 : 0;
    char *stem = CPLStrdup(path);
    if (k && n > k && path[n - k] == '.' && EQUAL(path + n - k + 1, ext))
        stem[n - k] = '\0';
    return stem;
}

/* The files of the temporary dataset at path (whose extension is ext)
 * that are its own: every name in its folder that starts with its stem
 * and a dot (a.focusline-tmp-<pid>.), which holds the process id, so
 * that none is anybody else's. GDAL's file list of a dataset can leave
 * some out (the .xsd that GML writes, the .dat, .id and .map of a MapInfo
 * table that failed half way). A CSL of full paths, the caller's. */
static char **own_files(const char *path, const char *ext)
{
    char *stem = stem_of(path, ext);
    char *dir = CPLStrdup(CPLGetPath(path));
    char *prefix = CPLStrdup(CPLSPrintf("%s.", CPLGetFilename(stem)));
    char **names = VSIReadDir(dir[0] ? dir : ".");
    char **files = NULL;
    for (char **n = names; n && *n; n++)
        if (strncmp(*n, prefix, strlen(prefix)) == 0)
            files = CSLAddString(files, CPLFormFilename(dir, *n, NULL));
    CSLDestroy(names);
    CPLFree(prefix);
    CPLFree(dir);
    CPLFree(stem);
    return files;
}

/* Deletes the temporary dataset at path: as its driver knows, then every
 * file of its own that is left. */
static void remove_temporary(GDALDriverH drv, const char *path, const char *ext)
{
    remove_dataset(drv, path);
    char **files = own_files(path, ext);
    for (char **f = files; f && *f; f++)
        VSIUnlink(*f);
    CSLDestroy(files);
}

/* Renames the temporary dataset at from (a directory, or the files of its
 * own, own_files) to to, both with the extension ext, each file keeping
 * what follows its stem (a.focusline-tmp-1.shp.xml -> out.shp.xml).
 * GDALRenameDataset cannot be used: its fallback opens raster datasets
 * only. */
static int rename_dataset(const char *from, const char *to, const char *ext)
{
    VSIStatBufL st;
    if (VSIStatL(from, &st) == 0 && VSI_ISDIR(st.st_mode))
        return VSIRename(from, to) == 0;
    char **files = own_files(from, ext);
    if (!files)
        return VSIRename(from, to) == 0;
    char *from_stem = stem_of(from, ext), *to_stem = stem_of(to, ext);
    const size_t skip = strlen(CPLGetFilename(from_stem)) + 1;
    int ok = 1;
    for (char **f = files; *f && ok; f++) {
        char *target = CPLStrdup(CPLSPrintf("%s.%s", to_stem, CPLGetFilename(*f) + skip));
        ok = VSIRename(*f, target) == 0;
        CPLFree(target);
    }
    CPLFree(from_stem);
    CPLFree(to_stem);
    CSLDestroy(files);
    return ok;
}

/* Whether the output holds several layers. Drivers that keep one file a
 * layer hold several as a directory (out/), but named as a file (out.shp,
 * out.csv) the dataset is that one layer, and more layers would land as
 * loose files beside it. */
static int holds_several_layers(GDALDriverH drv, const char *dest)
{
    /* a file holds one layer, a directory one per file */
    static const char *const per_file[] = {"ESRI Shapefile", "CSV", "MapInfo File",
                                           "FlatGeobuf"};
    /* several layers when read, one written: DXF and DGN write one layer
     * of entities, GPX its fixed waypoints, routes and tracks */
    static const char *const writes_one[] = {"DXF", "DGN", "GPX"};
    for (size_t i = 0; i < sizeof writes_one / sizeof writes_one[0]; i++)
        if (EQUAL(GDALGetDriverShortName(drv), writes_one[i]))
            return 0;
    for (size_t i = 0; i < sizeof per_file / sizeof per_file[0]; i++) {
        if (!EQUAL(GDALGetDriverShortName(drv), per_file[i]))
            continue;
        /* out.shp.zip holds several shapefiles, out.shz one */
        const char *ext = dataset_ext(drv, dest);
        return !lists_ext(drv, ext) || EQUAL(ext, "shp.zip");
    }
    const char *multi = GDALGetMetadataItem(drv, GDAL_DCAP_MULTIPLE_VECTOR_LAYERS, NULL);
    return multi && CPLTestBool(multi);
}

int fl_output_open(fl_output *out, const char *dest, const char *format,
                   char **dsco, int overwrite, int *usage)
{
    memset(out, 0, sizeof *out);
    if (format) {
        out->driver = GDALGetDriverByName(format);
        if (!out->driver) {
            *usage = 1;
            CPLError(CE_Failure, CPLE_IllegalArg,
                     "-f %s: unknown output format (ogrinfo --formats lists "
                     "them)",
                     format);
            return 0;
        }
        if (!can_create_vector(out->driver)) {
            *usage = 1;
            CPLError(CE_Failure, CPLE_IllegalArg,
                     "-f %s: this driver cannot create vector datasets", format);
            return 0;
        }
    } else {
        out->driver = guess_driver(dest);
        if (!out->driver) {
            *usage = 1;
            CPLError(CE_Failure, CPLE_IllegalArg,
                     "cannot guess the output format of '%s' from its "
                     "extension: use -f <format>",
                     dest);
            return 0;
        }
    }
    out->multi_layer = holds_several_layers(out->driver, dest);
    out->dest = CPLStrdup(dest);
    out->in_place = is_stream(dest);
    if (!out->in_place && exists(dest) && !overwrite) {
        *usage = 1;
        CPLError(CE_Failure, CPLE_FileIO,
                 "output '%s' already exists: use -overwrite to replace it",
                 dest);
        return 0;
    }
    if (out->in_place) {
        out->path = CPLStrdup(dest);
    } else {
        /* the dataset's extension kept at the end (out.shp.zip ->
         * out.focusline-tmp-<pid>.shp.zip), which tells the driver what
         * to make */
        out->ext = CPLStrdup(dataset_ext(out->driver, dest));
        char *stem = stem_of(dest, out->ext);
        out->path = CPLStrdup(CPLSPrintf("%s.focusline-tmp-%ld%s%s", stem, (long)getpid(),
                                         out->ext[0] ? "." : "", out->ext));
        CPLFree(stem);
        remove_temporary(out->driver, out->path, out->ext); /* a crash's leftover */
    }
    out->ds = GDALCreate(out->driver, out->path, 0, 0, 0, GDT_Unknown, dsco);
    if (!out->ds) {
        const char *why = fl_last_error();
        CPLError(CE_Failure, CPLE_FileIO, "cannot create output '%s'%s%s", dest,
                 why[0] ? ": " : "", why);
        fl_output_abandon(out);
        return 0;
    }
    return 1;
}

static void CPL_STDCALL keep_first(CPLErr cls, CPLErrorNum no, const char *msg)
{
    (void)no;
    fl_first_failure *f = CPLGetErrorHandlerUserData();
    if ((cls == CE_Failure || cls == CE_Fatal) && !f->failed) {
        f->failed = 1;
        /* a long one (an SQL statement quoted whole) keeps its start and
         * its end, where SQLite's reason stands */
        const size_t n = strlen(msg), keep = 160;
        if (n <= 2 * keep + 5)
            snprintf(f->msg, sizeof f->msg, "%s", msg);
        else
            snprintf(f->msg, sizeof f->msg, "%.*s ... %s", (int)keep, msg,
                     msg + n - keep);
    }
}

void fl_first_failure_push(fl_first_failure *f)
{
    f->failed = 0;
    f->msg[0] = '\0';
    CPLPushErrorHandlerEx(keep_first, f);
}

const char *fl_first_failure_pop(fl_first_failure *f)
{
    CPLPopErrorHandler();
    return f->msg;
}

GDALDatasetH fl_output_commit(fl_output *out)
{
    if (out->in_place) {
        GDALDatasetH ds = out->ds;
        out->ds = NULL;
        return ds;
    }
    fl_first_failure first;
    fl_first_failure_push(&first);
    GDALClose(out->ds);
    out->ds = NULL;
    const char *why = fl_first_failure_pop(&first);
    if (first.failed) {
        CPLError(CE_Failure, CPLE_FileIO, "writing '%s' failed: %s", out->dest, why);
        fl_output_abandon(out);
        return NULL;
    }
    if (exists(out->dest))
        remove_dataset(GDALIdentifyDriver(out->dest, NULL), out->dest);
    if (!rename_dataset(out->path, out->dest, out->ext)) {
        CPLError(CE_Failure, CPLE_FileIO, "cannot rename '%s' to '%s'", out->path,
                 out->dest);
        fl_output_abandon(out);
        return NULL;
    }
    GDALDatasetH ds = GDALOpenEx(out->dest, GDAL_OF_VECTOR | GDAL_OF_VERBOSE_ERROR,
                                 NULL, NULL, NULL);
    CPLFree(out->path);
    out->path = NULL;
    CPLFree(out->ext);
    out->ext = NULL;
    CPLFree(out->dest);
    out->dest = NULL;
    return ds;
}

void fl_output_abandon(fl_output *out)
{
    if (out->ds) {
        CPLPushErrorHandler(CPLQuietErrorHandler);
        GDALClose(out->ds);
        CPLPopErrorHandler();
        out->ds = NULL;
    }
    if (out->path && !out->in_place)
        remove_temporary(out->driver, out->path, out->ext ? out->ext : "");
    CPLFree(out->path);
    out->path = NULL;
    CPLFree(out->ext);
    out->ext = NULL;
    CPLFree(out->dest);
    out->dest = NULL;
    CSLDestroy(out->names);
    out->names = NULL;
}

const char *fl_unique_name(char ***names, const char *want)
{
    const char *name = want;
    for (int k = 2; CSLFindString(*names, name) >= 0; k++)
        name = CPLSPrintf("%s_%d", want, k);
    *names = CSLAddString(*names, name);
    return (*names)[CSLCount(*names) - 1];
}

const char *fl_output_layer_name(fl_output *out, const char *want)
{
    return fl_unique_name(&out->names, want);
}
