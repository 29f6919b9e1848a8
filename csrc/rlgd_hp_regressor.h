/* rlgd_hp_regressor.h: the high-passed error and regressor that the LMS and RLS strippers adapt on.
 *
 *     h(k) = dZ(k) - dZ(k-1) + R h(k-1)      high-passed count increment, pulses
 *     u(k) = da(k) - da(k-1) + R u(k-1)      the same high-pass of the reference's increment
 *
 * with the regressor x(k) = [u(k), u(k-1)] and the dither estimate on the reference a(k), a(k-1).
 * One small state shared by both strippers (rlgd_lms.h derives the equations); static inline, since
 * it runs every sample.
 */
#ifndef RLGD_HP_REGRESSOR_H
#define RLGD_HP_REGRESSOR_H

#include <math.h>

#include "rlgd_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    rlgd_real a1, a2; /* a(k-1), a(k-2), reference units */
    rlgd_real u1;     /* u(k-1) */
    rlgd_real h1;     /* h(k-1), pulses */
    rlgd_real dz1;    /* Z(k-1) - Z(k-2), pulses */
} rlgd_hp_regressor;

/* A usable high-pass pole R: finite, 0 <= R < 1. */
static inline int rlgd_hp_pole_valid(double r) { return isfinite(r) && r >= 0.0 && r < 1.0; }

/* Every stored value finite (after a non-finite input it is not, and it is reset). */
static inline int rlgd_hp_regressor_finite(const rlgd_hp_regressor *s)
{
    return isfinite(s->a1) && isfinite(s->a2) && isfinite(s->u1) && isfinite(s->h1) &&
           isfinite(s->dz1);
}

/* The record is taken as static with no reference before its first sample. */
static inline void rlgd_hp_regressor_reset(rlgd_hp_regressor *s)
{
    s->a1 = s->a2 = 0;
    s->u1 = 0;
    s->dz1 = 0;
    s->h1 = 0;
}

/* h(k) and u(k) for a = a(k), dz = Z(k) - Z(k-1), pole r; the state is not moved. */
static inline void rlgd_hp_regressor_eval(const rlgd_hp_regressor *s, rlgd_real r, rlgd_real a,
                                          rlgd_real dz, rlgd_real *h, rlgd_real *u)
{
    *h = dz - s->dz1 + r * s->h1;
    *u = (a - s->a1) - (s->a1 - s->a2) + r * s->u1;
}

/* Moves the state one sample on, after the stripper has used a(k-1) = s->a1. */
static inline void rlgd_hp_regressor_push(rlgd_hp_regressor *s, rlgd_real a, rlgd_real dz,
                                          rlgd_real h, rlgd_real u)
{
    s->a2 = s->a1;
    s->a1 = a;
    s->u1 = u;
    s->dz1 = dz;
    s->h1 = h;
}

/* The end of either stripper's step, shared: the dither estimate d = w0 a(k) + w1 a(k-1), then the
 * state moved on. Returns 1 (and *d = 0, the state reset if no longer finite) when d is beyond
 * RLGD_DITHER_LIMIT or NaN: the weights blew up, and the caller starts them again from here and
 * counts a recovery; 0 otherwise. Inline: it costs nothing per sample over the code written out. */
static inline int rlgd_hp_regressor_output(rlgd_hp_regressor *s, const rlgd_real w[2], rlgd_real a,
                                           rlgd_real dz, rlgd_real h, rlgd_real u, rlgd_real *d)
{
    *d = w[0] * a + w[1] * s->a1;
    rlgd_hp_regressor_push(s, a, dz, h, u);
    if (RLGD_FABS(*d) <= (rlgd_real)RLGD_DITHER_LIMIT) return 0;
    if (!rlgd_hp_regressor_finite(s)) rlgd_hp_regressor_reset(s);
    *d = 0;
    return 1;
}

#ifdef __cplusplus
}
#endif

#endif /* RLGD_HP_REGRESSOR_H */
