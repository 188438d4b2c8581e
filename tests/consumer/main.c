/* Warps one point with an installed libfocusline; prints the result. */
#include <focusline.h>
#include <stdio.h>

int main(void)
{
    fl_error err;
    fl_model *m = fl_model_new(0.0, 0.0, 100.0, 64.0, &err);
    if (!m || fl_model_add_focus_line(m, 20.0, 32.0, 80.0, 32.0, 32.0, 48.0, 16.0,
                                      &err) != FL_OK) {
        fprintf(stderr, "consumer: %s\n", err.message);
        return 1;
    }
    double x = 50.0, y = 40.0;
    fl_warp_xy(m, &x, sizeof x, &y, sizeof y, 1, NULL, NULL);
    fl_model_free(m);
    printf("%s %.6f %.6f\n", fl_version(), x, y);
    return 0;
}
