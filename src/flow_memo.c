/*
 * flow_memo.c: a bounded memo of the flow's exact integrations, keyed by
 * the point's coordinates bit for bit.
 *
 * Near the route a point's displacement is integrated on the exact d_s
 * (64 velocities, each a pass over the terms near it), which is most of
 * the warp's cost. The same point is often warped more than once: OSM
 * relations repeat their member ways (a street in the lines layer comes
 * back in every bus or walking route along it), ways share their nodes,
 * neighbouring polygons share their edges, and the quality report warps
 * the features' samples again. A warped point depends on nothing but its
 * coordinates, so an entry gives the same bits the integration would.
 *
 * The table is direct-mapped with a number of slots fixed when it is made
 * (from the size of the flow's grid): a new entry replaces whatever held
 * its slot, so memory stays the same whatever the data. Slots are guarded by a few striped mutexes; with two to a few
 * threads they are almost never contended, and a lock costs tens of
 * nanoseconds against tens of microseconds for an integration.
 */
#include "fl_flow.h"

#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* Slots of 32 bytes, a power of two between these. */
#define FL_MEMO_MIN_SLOTS ((size_t)1 << 12)
#define FL_MEMO_MAX_SLOTS ((size_t)1 << 22)
#define FL_MEMO_STRIPES 64

/* The key's bits; a slot no point has taken yet holds a NaN's bits, which
 * no finite point has. */
#define FL_MEMO_EMPTY UINT64_C(0xFFFFFFFFFFFFFFFF)

typedef struct memo_slot {
    uint64_t kx, ky; /* the point's coordinates, bit for bit */
    double dx, dy;   /* its displacement */
} memo_slot;

struct fl_flow_memo {
    pthread_mutex_t stripe[FL_MEMO_STRIPES];
    int n_stripes; /* initialised, for the free */
    size_t mask;   /* slots - 1 */
    memo_slot *slot;
};

static uint64_t bits_of(double v)
{
    uint64_t b;
    memcpy(&b, &v, sizeof b);
    return b;
}

/* A mix of both coordinates' bits (the low bits of projected metres
 * differ most), folded to a slot. */
static size_t slot_of(const fl_flow_memo *m, uint64_t kx, uint64_t ky)
{
    uint64_t h = kx * UINT64_C(0x9E3779B97F4A7C15);
    h ^= (ky + UINT64_C(0x632BE59BD9B4E019)) * UINT64_C(0xC2B2AE3D27D4EB4F);
    h ^= h >> 29;
    h *= UINT64_C(0xBF58476D1CE4E5B9);
    h ^= h >> 32;
    return (size_t)h & m->mask;
}

fl_flow_memo *fl_flow_memo_new(size_t n_slots)
{
    size_t n = FL_MEMO_MIN_SLOTS;
    while (n < n_slots && n < FL_MEMO_MAX_SLOTS)
        n *= 2;
    fl_flow_memo *m = calloc(1, sizeof *m);
    if (!m)
        return NULL;
    m->mask = n - 1;
    m->slot = malloc(n * sizeof *m->slot);
    if (!m->slot) {
        free(m);
        return NULL;
    }
    for (size_t k = 0; k < n; k++)
        m->slot[k] = (memo_slot){FL_MEMO_EMPTY, FL_MEMO_EMPTY, 0.0, 0.0};
    for (; m->n_stripes < FL_MEMO_STRIPES; m->n_stripes++)
        if (pthread_mutex_init(&m->stripe[m->n_stripes], NULL) != 0) {
            fl_flow_memo_free(m);
            return NULL;
        }
    return m;
}

void fl_flow_memo_free(fl_flow_memo *m)
{
    if (!m)
        return;
    for (int k = 0; k < m->n_stripes; k++)
        pthread_mutex_destroy(&m->stripe[k]);
    free(m->slot);
    free(m);
}

int fl_flow_memo_get(fl_flow_memo *m, double x, double y, double *dx,
                     double *dy)
{
    const uint64_t kx = bits_of(x), ky = bits_of(y);
    const size_t k = slot_of(m, kx, ky);
    pthread_mutex_t *lock = &m->stripe[k % FL_MEMO_STRIPES];
    pthread_mutex_lock(lock);
    const memo_slot s = m->slot[k];
    pthread_mutex_unlock(lock);
    if (s.kx != kx || s.ky != ky)
        return 0;
    *dx = s.dx;
    *dy = s.dy;
    return 1;
}

void fl_flow_memo_put(fl_flow_memo *m, double x, double y, double dx,
                      double dy)
{
    const uint64_t kx = bits_of(x), ky = bits_of(y);
    const size_t k = slot_of(m, kx, ky);
    pthread_mutex_t *lock = &m->stripe[k % FL_MEMO_STRIPES];
    pthread_mutex_lock(lock);
    m->slot[k] = (memo_slot){kx, ky, dx, dy};
    pthread_mutex_unlock(lock);
}
