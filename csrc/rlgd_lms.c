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
    if (!isfinite(config->hp_pole) || config->hp_pole < 0.0 || !(config->hp_pole < 1.0))
        return RLGD_ERR_RANGE;
    s->config = *config;
    rlgd_lms_reset(s);
    return RLGD_OK;
}

void rlgd_lms_reset(rlgd_lms *s)
{
    s->w[0] = s->w[1] = 0;
    s->a1 = s->a2 = 0;
    s->u1 = 0;
    s->dz1 = 0;
    s->h1 = 0;
}

rlgd_real rlgd_lms_step(rlgd_lms *s, rlgd_real a, rlgd_real dz)
{
    const rlgd_real mu = (rlgd_real)s->config.mu;
    const rlgd_real r = (rlgd_real)s->config.hp_pole;
    const rlgd_real h = dz - s->dz1 + r * s->h1;
    const rlgd_real u = (a - s->a1) - (s->a1 - s->a2) + r * s->u1;
    const rlgd_real e = h - (s->w[0] * u + s->w[1] * s->u1);
    rlgd_real d;
    s->w[0] += mu * e * u;
    s->w[1] += mu * e * s->u1;
    d = s->w[0] * a + s->w[1] * s->a1;
    s->a2 = s->a1;
    s->a1 = a;
    s->u1 = u;
    s->dz1 = dz;
    s->h1 = h;
    return d;
}
