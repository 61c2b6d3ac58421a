/* gf_naming.c -- the name of a frame: the time the run asked for it.
 *
 * gransim writes frame k at step llround(transient/dt) + k llround(every/dt),
 * a whole number of steps apart, so its stored time (step dt) drifts from
 * the time asked for, transient + k every, by up to k dt/2: 0.14 ms at the
 * 400th frame of --every 0.01 at the paper's dt.  Users and scripts say
 * "--to 4" for the frame the run calls 4 s, so every tool and the Python
 * reader select frames by that name, through this one rule (gframe(5),
 * FRAME NAMES).  A derived stream keeps its frames' steps; a thinned one
 * states its spacing in steps (every-steps), because every/dt need not
 * round to it (0.1/7.1e-7 gives 140845 steps, ten frames of 0.01 s are
 * 140850).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gf_internal.h"

int gf_naming_from_scene(gf_naming *nm, const gf_scene *s)
{
    memset(nm, 0, sizeof *nm);
    double dt, tr, ev;
    if (gf_scene_get_double(s, "dt", &dt) != GF_OK || !(dt > 0)) return GF_END;
    nm->dt = dt;
    if (gf_scene_get_double(s, "transient", &tr) != GF_OK || gf_scene_get_double(s, "every", &ev) != GF_OK ||
        !(tr >= 0) || !(ev >= dt * (1 - 1e-9)) || tr / dt > 9e15 || ev / dt > 9e15)
        return GF_END;
    uint64_t m = (uint64_t)llround(ev / dt);
    const char *es = gf_scene_get(s, "every-steps");
    if (es) {
        char *end;
        double v = strtod(es, &end);
        if (end == es || *end || !(v >= 1) || v > 9e15 || v != floor(v)) return GF_EFORMAT;
        m = (uint64_t)v;
    }
    if (m == 0) return GF_END;
    nm->named = 1;
    nm->origin = tr;
    nm->origin_step = (uint64_t)llround(tr / dt);
    nm->every = ev;
    nm->every_steps = m;
    nm->drift = fabs((double)m * dt - ev) / (double)m;
    return GF_OK;
}

double gf_frame_name(const gf_naming *nm, uint64_t step, double time)
{
    if (!nm->named) return time;
    int neg = step < nm->origin_step;
    uint64_t ad = neg ? nm->origin_step - step : step - nm->origin_step;
    double d = neg ? -(double)ad : (double)ad, name;
    if (ad % nm->every_steps == 0) name = nm->origin + d / (double)nm->every_steps * nm->every;
    else name = nm->origin + d * (nm->every / (double)nm->every_steps);
    /* a step that does not say the time (a stream packed with frame numbers
     * for steps) names nothing: the frame keeps its stored time */
    double tol = fabs(d) * nm->drift + nm->dt + 1e-9 * fmax(1, fabs(time));
    return fabs(name - time) <= tol ? name : time;
}

int gf_naming_thin(gf_scene *s, uint64_t k)
{
    if (k <= 1) return GF_OK;
    gf_naming nm;
    int rc = gf_naming_from_scene(&nm, s);
    if (rc < 0) return rc;
    double ev;
    if (gf_scene_get_double(s, "every", &ev) == GF_OK && (rc = gf_scene_set_double(s, "every", ev * (double)k)))
        return rc;
    if (nm.named) {
        char buf[32];
        snprintf(buf, sizeof buf, "%llu", (unsigned long long)(nm.every_steps * k));
        if ((rc = gf_scene_set(s, "every-steps", buf))) return rc;
    }
    return GF_OK;
}
