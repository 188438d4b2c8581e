/*
 * fl_description.h: descriptions of warped maps and FOCUSLINE: strings
 * (description.c). Not installed.
 */
#ifndef FL_DESCRIPTION_H
#define FL_DESCRIPTION_H

/* Non-zero for a FOCUSLINE: name, or a header starting a description. */
int fl_description_identify(const char *name, const char *header, int header_len);

/* ogrfocusline's argv (options, then the sources; no destination) for a
 * description file or a FOCUSLINE: string. NULL after a CPLError. Release
 * with CSLDestroy. */
char **fl_description_to_argv(const char *name);

#endif /* FL_DESCRIPTION_H */
