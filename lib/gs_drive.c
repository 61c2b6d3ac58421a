/* gs_drive.c -- the floor's motion step by step, without a libm call a step.
 *
 * The floor is at A sin(phi) moving at A w cos(phi), phi = w dt step
 * (doc/model.md "Geometry").  With step = B a + b, b < B, the angle addition
 * formulas give both from the sine and cosine of w dt B a, taken once a
 * block of B steps, and a table of those of w dt b: two products and a sum
 * each, within a few units in the last place of A of the direct sine.  Both
 * the anchor and the table entry depend on the step alone, so a resumed run
 * sees the same bits as one that did not stop.
 */
#include <math.h>

#include "gs_sim.h"
#include "gs_step.h"

void gs_drive_init(gs_sim *s)
{
    for (int b = 0; b < GS_DRIVE_BLOCK; b++) {
        double phi = s->m.w * ((double)b * s->m.dt);
        s->drive_tab[2 * b] = cos(phi);
        s->drive_tab[2 * b + 1] = sin(phi);
    }
    s->drive_block = UINT64_MAX;
}

void gs_drive(gs_sim *s, uint64_t step, double *z, double *vz)
{
    uint64_t a = step / GS_DRIVE_BLOCK, b = step % GS_DRIVE_BLOCK;
    if (a != s->drive_block) {
        double phi = s->m.w * ((double)(a * GS_DRIVE_BLOCK) * s->m.dt);
        s->drive_cos = cos(phi);
        s->drive_sin = sin(phi);
        s->drive_block = a;
    }
    double c = s->drive_tab[2 * b], sn = s->drive_tab[2 * b + 1];
    double A = s->m.amplitude;
    *z = A * (s->drive_sin * c + s->drive_cos * sn);
    *vz = A * s->m.w * (s->drive_cos * c - s->drive_sin * sn);
}
