#define RLGD_BUILDING_CORE /* the library's own calls use the unchecked inits (rlgd_build.h) */
#include "rlgd_lms.h"

#include <math.h>

const rlgd_lms_config rlgd_lms_default_config = {
    3e-6,  /* mu, 1/pulses^2: tuned on the band-pass of a 500-pulse dither at 4 kHz */
    0.8958737832166025 /* hp_pole: exp(-2 pi 70 Hz / 4000 Hz) */
};

rlgd_status rlgd_lms_init(rlgd_lms *s, const rlgd_lms_config *config)
{
    if (s == 0 || config == 0) return RLGD_ERR_NULL;
    if (!isfinite(config->mu) || !(config->mu > 0.0)) return RLGD_ERR_RANGE;
    if (config->mu > RLGD_REAL_MAX / 154742504910672534362390528.0 /* 2^87 */) return RLGD_ERR_RANGE;
    if (!rlgd_hp_pole_valid(config->hp_pole)) return RLGD_ERR_RANGE;
    s->config = *config;
    s->mu = (rlgd_real)config->mu;
    s->hp_pole = (rlgd_real)config->hp_pole;
    rlgd_lms_reset(s);
    return RLGD_OK;
}

void rlgd_lms_reset(rlgd_lms *s)
{
    s->w[0] = s->w[1] = 0;
    s->recoveries = 0;
    rlgd_hp_regressor_reset(&s->hp);
}

RLGD_X86_CLONES /* rlgd_types.h */
rlgd_real rlgd_lms_step(rlgd_lms *s, rlgd_real a, rlgd_real dz)
{
    const rlgd_real mu = s->mu;
    const rlgd_real r = s->hp_pole;
    rlgd_real h, u, e, d;
    rlgd_hp_regressor_eval(&s->hp, r, a, dz, &h, &u);
    e = h - (s->w[0] * u + s->w[1] * s->hp.u1);
    s->w[0] += mu * e * u;
    s->w[1] += mu * e * s->hp.u1;
    if (rlgd_hp_regressor_output(&s->hp, s->w, a, dz, h, u, &d)) { /* blown up (or NaN) */
        s->w[0] = s->w[1] = 0;
        ++s->recoveries;
    }
    return d;
}

void rlgd_lms_process(rlgd_lms *s, const double *a, const double *dz, int64_t n, double *d)
{
    int64_t i;
    for (i = 0; i < n; ++i) d[i] = (double)rlgd_lms_step(s, (rlgd_real)a[i], (rlgd_real)dz[i]);
}
