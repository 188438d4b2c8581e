/*
 * test_flow_repair.c: the flow model's fold repair (src/flow_repair.c)
 * looks for folded cells again only in the tiles that its last round's
 * windows reached; repaired again looking at every tile in every round,
 * the same model gives the same repair, bit for bit.
 */
#include "fl_test.h"

#include "fl_flow.h"
#include "fl_internal.h"
/* after fl_internal.h: its helper looks into the model */
#include "fl_helsinki_b_piece.h"

#include <stdlib.h>

/* Every node's repair state: k and the reference. */
typedef struct repair_state {
    double *v;
    size_t n;
} repair_state;

static repair_state state_of(const fl_flow *f)
{
    repair_state s = {NULL, 0};
    for (long t = 0; t < f->ti * f->tj; t++)
        s.n += f->tiles[t] ? 3 * FL_TILE * FL_TILE : 0;
    s.v = malloc(s.n * sizeof *s.v);
    assert_non_null(s.v);
    size_t k = 0;
    for (long t = 0; t < f->ti * f->tj; t++)
        for (long m = 0; f->tiles[t] && m < FL_TILE * FL_TILE; m++) {
            const fl_flow_node *n = &f->tiles[t][m];
            s.v[k++] = n->k;
            s.v[k++] = n->sx;
            s.v[k++] = n->sy;
        }
    return s;
}

/* The route moved by (ox, oy), repaired twice: the rounds' looks at
 * the tiles their windows reached, and at every tile. */
static void repair_twice(double ox, double oy)
{
    fl_error err;
    double x[sizeof helsinki_b_x / sizeof helsinki_b_x[0]], y[sizeof helsinki_b_x / sizeof helsinki_b_x[0]];
    for (size_t i = 0; i < sizeof x / sizeof x[0]; i++) {
        x[i] = helsinki_b_x[i] + ox;
        y[i] = helsinki_b_y[i] + oy;
    }
    /* the route's flow alone, repaired once: no round of the legs' */
    fl_model *m = prepared_route_model(x, y, sizeof x / sizeof x[0]);
    fl_flow *f = m->flow;
    assert_non_null(f);
    const int rounds = f->repair_rounds;
    const long left = f->folds_left;
    /* more than one round: the later looks are the partial ones */
    assert_true(rounds >= 3);
    repair_state before = state_of(f);

    /* the repair again from its start (k = 0), every tile looked at in
     * every round */
    for (long t = 0; t < f->ti * f->tj; t++)
        for (long q = 0; f->tiles[t] && q < FL_TILE * FL_TILE; q++)
            f->tiles[t][q].k = 0.0;
    f->p.repair_scan_all = 1;
    assert_int_equal(fl_flow_repair(f, 2, &err), FL_OK);
    assert_int_equal(f->repair_rounds, rounds);
    assert_int_equal(f->folds_left, left);
    repair_state after = state_of(f);
    assert_int_equal(after.n, before.n);
    size_t differ = 0;
    for (size_t k = 0; k < before.n; k++)
        differ += memcmp(&before.v[k], &after.v[k], sizeof before.v[k]) != 0;
    assert_int_equal(differ, 0);
    /* and k was not 0 everywhere: the repair did something */
    size_t repaired = 0;
    for (size_t k = 0; k < after.n; k += 3)
        repaired += after.v[k] > 0.0;
    assert_true(repaired > 100);
    free(before.v);
    free(after.v);
    fl_model_free(m);
}

static void test_repair_scanning_every_tile_gives_the_same_map(void **state)
{
    (void)state;
    /* the grid's tiles (64 m) fall elsewhere across the route each time */
    for (int k = 0; k < 3; k++)
        repair_twice(8.0 * k, 5.0 * k);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_repair_scanning_every_tile_gives_the_same_map),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
