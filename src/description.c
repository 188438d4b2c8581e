/*
 * description.c: the description of a warped map (<FocusLineDataSource>,
 * docs/driver.rst) and the FOCUSLINE: connection string, turned into the
 * argv of ogrfocusline (options and sources, no destination), so that the
 * driver's options mean exactly what the program's mean.
 */
#include "fl_description.h"
#include "fl_ogr_internal.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_minixml.h>
#include <cpl_string.h>
#include <cpl_vsi.h>

#include <string.h>

#define FL_PREFIX "FOCUSLINE:"
#define FL_ROOT "FocusLineDataSource"

int fl_description_identify(const char *name, const char *header, int header_len)
{
    if (STARTS_WITH_CI(name, FL_PREFIX))
        return 1;
    if (!header || header_len <= 0)
        return 0;
    int i = 0;
    if (header_len >= 3 && (unsigned char)header[0] == 0xEF)
        i = 3; /* a UTF-8 byte order mark */
    /* white space, an XML declaration and comments may come first */
    for (;;) {
        while (i < header_len && strchr(" \t\r\n", header[i]))
            i++;
        const char *close = NULL;
        if (i + 5 <= header_len && strncmp(header + i, "<?xml", 5) == 0)
            close = "?>";
        else if (i + 4 <= header_len && strncmp(header + i, "<!--", 4) == 0)
            close = "-->";
        if (!close)
            break;
        const char *end = NULL;
        for (int k = i; k + (int)strlen(close) <= header_len && !end; k++)
            if (strncmp(header + k, close, strlen(close)) == 0)
                end = header + k;
        if (!end)
            return 0;
        i = (int)(end - header) + (int)strlen(close);
    }
    const size_t n = strlen("<" FL_ROOT);
    return i + (int)n <= header_len && strncmp(header + i, "<" FL_ROOT, n) == 0 &&
           (i + (int)n == header_len || strchr(" \t\r\n>", header[i + (int)n]));
}

/* One element: its option, the attributes it takes (in argv order), and
 * whether its text is a value, a path, or absent. */
typedef enum text_kind { TEXT_NONE, TEXT_VALUE, TEXT_PATH, TEXT_OPTIONAL_PATH } text_kind;

typedef struct element {
    const char *name;
    const char *option;   /* NULL: handled specially */
    const char *attrs[6]; /* required attributes, in order */
    text_kind text;
} element;

static const element elements[] = {
    {"Source", NULL, {NULL}, TEXT_PATH},
    {"Route", NULL, {NULL}, TEXT_OPTIONAL_PATH},
    {"Width", "-width", {"old", "new", NULL}, TEXT_NONE},
    {"Scale", "-scale", {NULL}, TEXT_VALUE},
    {"Damping", "-damping", {NULL}, TEXT_VALUE},
    {"FocusPoint", "-focus_point", {"x", "y", "r_old", "r_new", NULL}, TEXT_NONE},
    {"FocusLine", "-focus_line", {"x1", "y1", "x2", "y2", "w_old", "w_new"}, TEXT_NONE},
    {"Foci", "-foci", {NULL}, TEXT_PATH},
    {"WorkSRS", "-work_srs", {NULL}, TEXT_VALUE},
    {"SourceSRS", "-s_srs", {NULL}, TEXT_VALUE},
    {"TargetSRS", "-t_srs", {NULL}, TEXT_VALUE},
    {"CoordSRS", "-coord_srs", {NULL}, TEXT_VALUE},
    {"Frame", "-frame", {"xmin", "ymin", "xmax", "ymax", NULL}, TEXT_NONE},
    {"Densify", "-densify", {NULL}, TEXT_VALUE},
    {"Blend", "-blend", {NULL}, TEXT_VALUE},
    {"Legs", "-legs", {NULL}, TEXT_VALUE},
    {"SeparateLegs", "-separate_legs", {NULL}, TEXT_NONE},
    {"KeepLegs", "-keep_legs", {NULL}, TEXT_NONE},
    {"Roundabouts", "-roundabouts", {NULL}, TEXT_VALUE},
    {"Turns", "-turns", {NULL}, TEXT_VALUE},
    {"Grid", "-grid", {NULL}, TEXT_VALUE},
};

static const element *find_element(const char *name)
{
    for (size_t i = 0; i < sizeof elements / sizeof elements[0]; i++)
        if (EQUAL(elements[i].name, name))
            return &elements[i];
    return NULL;
}

/* The text of a node (its first text child), or NULL. */
static const char *text_of(const CPLXMLNode *node)
{
    for (const CPLXMLNode *c = node->psChild; c; c = c->psNext)
        if (c->eType == CXT_Text)
            return c->pszValue;
    return NULL;
}

/* Non-zero when s holds only white space. */
static int is_blank(const char *s)
{
    return s[strspn(s, " \t\r\n")] == '\0';
}

static int allowed_attribute(const element *e, const char *attr)
{
    if (EQUAL(e->name, "Route"))
        return EQUAL(attr, "layer") || EQUAL(attr, "where");
    for (int i = 0; i < 6 && e->attrs[i]; i++)
        if (EQUAL(e->attrs[i], attr))
            return 1;
    return 0;
}

/* A path of the description, relative to the description's folder. */
static const char *resolve(const char *dir, const char *path)
{
    if (!CPLIsFilenameRelative(path) || STARTS_WITH(path, "/vsi") || strstr(path, ":"))
        return path;
    return CPLProjectRelativeFilename(dir, path);
}

/* Appends the options of one element to *argv (sources to *sources).
 * Returns 0 after a CPLError; the lists stay the caller's either way. */
static int parse_element(const char *file, const char *dir, const CPLXMLNode *node,
                         char ***argvp, char ***sources)
{
    char **argv = *argvp;
    const element *e = find_element(node->pszValue);
    if (!e) {
        CPLError(CE_Failure, CPLE_AppDefined, "%s: unknown element <%s>", file,
                 node->pszValue);
        return 0;
    }
    for (const CPLXMLNode *c = node->psChild; c; c = c->psNext) {
        if (c->eType == CXT_Attribute && !allowed_attribute(e, c->pszValue)) {
            CPLError(CE_Failure, CPLE_AppDefined, "%s: <%s> has no attribute '%s'", file,
                     e->name, c->pszValue);
            return 0;
        }
        if (c->eType == CXT_Element) {
            CPLError(CE_Failure, CPLE_AppDefined, "%s: <%s> holds no element <%s>", file,
                     e->name, c->pszValue);
            return 0;
        }
    }
    const char *text = text_of(node);
    if ((e->text == TEXT_VALUE || e->text == TEXT_PATH) && (!text || !text[0])) {
        CPLError(CE_Failure, CPLE_AppDefined, "%s: <%s> needs a value", file, e->name);
        return 0;
    }
    if (e->text == TEXT_NONE && text && text[0] && !is_blank(text)) {
        CPLError(CE_Failure, CPLE_AppDefined, "%s: <%s> takes attributes, not text '%s'",
                 file, e->name, text);
        return 0;
    }
    if (EQUAL(e->name, "Source")) {
        *sources = CSLAddString(*sources, resolve(dir, text));
        *argvp = argv;
        return 1;
    }
    if (EQUAL(e->name, "Route")) {
        const char *layer = CPLGetXMLValue(node, "layer", NULL);
        const char *where = CPLGetXMLValue(node, "where", NULL);
        if (text && text[0])
            argv = CSLAddString(CSLAddString(argv, "-route"), resolve(dir, text));
        if (layer)
            argv = CSLAddString(CSLAddString(argv, "-route_layer"), layer);
        else if (!text || !text[0]) {
            CPLError(CE_Failure, CPLE_AppDefined,
                     "%s: <Route> needs a datasource, a layer attribute, or both", file);
            return 0;
        }
        if (where)
            argv = CSLAddString(CSLAddString(argv, "-route_where"), where);
        *argvp = argv;
        return 1;
    }
    argv = CSLAddString(argv, e->option);
    for (int i = 0; i < 6 && e->attrs[i]; i++) {
        const char *v = CPLGetXMLValue(node, e->attrs[i], NULL);
        if (!v) {
            CPLError(CE_Failure, CPLE_AppDefined, "%s: <%s> needs the attribute '%s'", file,
                     e->name, e->attrs[i]);
            *argvp = argv;
            return 0;
        }
        argv = CSLAddString(argv, v);
    }
    if (e->text == TEXT_VALUE)
        argv = CSLAddString(argv, text);
    else if (e->text == TEXT_PATH)
        argv = CSLAddString(argv, resolve(dir, text));
    *argvp = argv;
    return 1;
}

static char **from_file(const char *file)
{
    /* the parser's reason in one message with the file's name */
    fl_captured cap;
    fl_capture_push(&cap);
    CPLXMLNode *root = CPLParseXMLFile(file);
    fl_capture_pop(&cap);
    if (!root) {
        CPLError(CE_Failure, CPLE_AppDefined, "%s: not a valid XML file: %s", file,
                 cap.failure ? cap.failure : "unreadable");
        fl_capture_clear(&cap);
        return NULL;
    }
    fl_capture_clear(&cap);
    const CPLXMLNode *top = CPLGetXMLNode(root, "=" FL_ROOT);
    char **argv = NULL, **sources = NULL;
    int ok = top != NULL;
    if (!top)
        CPLError(CE_Failure, CPLE_AppDefined, "%s: the root element is not <%s>", file, FL_ROOT);
    char *dir = CPLStrdup(CPLGetPath(file));
    for (const CPLXMLNode *n = top ? top->psChild : NULL; ok && n; n = n->psNext) {
        if (n->eType == CXT_Attribute) {
            CPLError(CE_Failure, CPLE_AppDefined, "%s: <%s> has no attribute '%s'", file,
                     FL_ROOT, n->pszValue);
            ok = 0;
        } else if (n->eType == CXT_Element) {
            ok = parse_element(file, dir, n, &argv, &sources);
        } else if (n->eType == CXT_Text && !is_blank(n->pszValue)) {
            CPLError(CE_Failure, CPLE_AppDefined, "%s: unexpected text '%s'", file,
                     n->pszValue);
            ok = 0;
        }
    }
    CPLFree(dir);
    CPLDestroyXMLNode(root);
    if (ok && !sources) {
        CPLError(CE_Failure, CPLE_AppDefined, "%s: no <Source>", file);
        ok = 0;
    }
    if (!ok) {
        CSLDestroy(argv);
        CSLDestroy(sources);
        return NULL;
    }
    for (char **s = sources; *s; s++)
        argv = CSLAddString(argv, *s);
    CSLDestroy(sources);
    return argv;
}

char **fl_description_to_argv(const char *name)
{
    if (STARTS_WITH_CI(name, FL_PREFIX)) {
        char **argv = CSLTokenizeString2(name + strlen(FL_PREFIX), " \t",
                                         CSLT_HONOURSTRINGS);
        if (!argv) {
            CPLError(CE_Failure, CPLE_AppDefined,
                     "%s: empty connection string (FOCUSLINE:<options> <source>...)", name);
        }
        return argv;
    }
    return from_file(name);
}
