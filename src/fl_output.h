/*
 * fl_output.h: the output dataset of a run: driver, a temporary name next
 * to the destination, and the final rename (output.c). Not installed.
 */
#ifndef FL_OUTPUT_H
#define FL_OUTPUT_H

#include <gdal.h>
#include <ogr_api.h>

typedef struct fl_output {
    char *dest;          /* the destination the user named */
    char *path;          /* where it is written: a temporary name, or dest */
    char *ext;           /* the dataset's extension (shp.zip, gpkg, ""), or NULL
                          * when written in place */
    GDALDriverH driver;
    GDALDatasetH ds;
    int in_place;        /* written straight to dest (/vsistdout/) */
    int multi_layer;     /* the format holds more than one layer */
    char **names;        /* layer names used so far (CSL) */
} fl_output;

/* A name not in *names yet (want, want_2, want_3, ...; compared without
 * case), added to *names; the result lives in *names. */
const char *fl_unique_name(char ***names, const char *want);

/* fl_unique_name over the layer names used so far in the output. */
const char *fl_output_layer_name(fl_output *out, const char *want);

/* Creates source field fd in output layer dst of a dataset of driver drv
 * (output_fields.c): as String where drv has no fields of its list or
 * Binary type, as Real where it has no Integer64 fields, and not at all
 * where drv refuses it, with a warning each that names it with layer.
 * Returns the field's index in dst, or -1 when it was left out. fd and
 * layer stay the caller's. */
int fl_output_create_field(GDALDriverH drv, OGRLayerH dst, const char *layer,
                           OGRFieldDefnH fd);

/* Picks the driver (format, or guessed from dest's extension like ogr2ogr),
 * refuses an existing dest unless overwrite, and creates the dataset under
 * a temporary name with the creation options dsco. Returns 0 after a
 * CPLError; *usage is set for usage errors (unknown format, dest exists). */
int fl_output_open(fl_output *out, const char *dest, const char *format,
                   char **dsco, int overwrite, int *usage);

/* Closes the dataset, replaces dest with it and reopens it read-only.
 * Returns the reopened dataset (the caller's), or NULL after a CPLError,
 * with nothing left behind. */
GDALDatasetH fl_output_commit(fl_output *out);

/* The first failure GDAL reports while one call runs (a COMMIT or a
 * close): the cause, where the later ones are its consequences (an
 * SQLite database that is full rolls its transaction back, and whatever
 * follows fails for want of it). Push before the call, pop after it;
 * the message is f's (fl_first_failure_pop returns "" when there was
 * none) until the next push. */
typedef struct fl_first_failure {
    char msg[512];
    int failed;
} fl_first_failure;
void fl_first_failure_push(fl_first_failure *f);
const char *fl_first_failure_pop(fl_first_failure *f);

/* Closes and deletes what was written so far and frees out's strings.
 * Safe to call twice, and after fl_output_commit. */
void fl_output_abandon(fl_output *out);

#endif /* FL_OUTPUT_H */
