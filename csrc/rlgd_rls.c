#define RLGD_BUILDING_CORE /* the library's own calls use the unchecked inits (rlgd_build.h) */
#include "rlgd_rls.h"

#include <math.h>

const rlgd_rls_config rlgd_rls_default_config = {
    0.95,   /* lambda: memory ~20 samples (1.7 dither periods at 343 Hz, 4 kHz) */
    1e-2,   /* p0, 1/pulses^2 */
    0.8958737832166025 /* hp_pole: exp(-2 pi 70 Hz / 4000 Hz) */
};

rlgd_status rlgd_rls_init(rlgd_rls *s, const rlgd_rls_config *config)
{
    if (s == 0 || config == 0) return RLGD_ERR_NULL;
    if (!isfinite(config->lambda) || !(config->lambda > 0.0) || config->lambda > 1.0)
        return RLGD_ERR_RANGE;
    if (!isfinite(config->p0) || !(config->p0 > 0.0)) return RLGD_ERR_RANGE;
    if (!((rlgd_real)config->lambda > 0) ||
        2.0 * config->p0 / config->lambda > RLGD_REAL_MAX / 154742504910672534362390528.0 /* 2^87 */)
        return RLGD_ERR_RANGE;
    if (!rlgd_hp_pole_valid(config->hp_pole)) return RLGD_ERR_RANGE;
    s->config = *config;
    s->lambda = (rlgd_real)config->lambda;
    s->inv_lambda = 1 / s->lambda;
    s->hp_pole = (rlgd_real)config->hp_pole;
    s->trace_cap = (rlgd_real)(2 * config->p0);
    s->p_init = (rlgd_real)config->p0;
    rlgd_rls_reset(s);
    return RLGD_OK;
}

void rlgd_rls_reset(rlgd_rls *s)
{
    s->w[0] = s->w[1] = 0;
    s->P[0] = s->P[2] = s->p_init;
    s->P[1] = 0;
    s->recoveries = 0;
    rlgd_hp_regressor_reset(&s->hp);
}

RLGD_X86_CLONES /* rlgd_types.h */
rlgd_real rlgd_rls_step(rlgd_rls *s, rlgd_real a, rlgd_real dz)
{
    const rlgd_real lambda = s->lambda;
    const rlgd_real r = s->hp_pole;
    rlgd_real h, u;
    rlgd_hp_regressor_eval(&s->hp, r, a, dz, &h, &u);
    const rlgd_real x1 = s->hp.u1;
    rlgd_real *P = s->P;
    const rlgd_real px0 = P[0] * u + P[1] * x1; /* P x */
    const rlgd_real px1 = P[1] * u + P[2] * x1;
    const rlgd_real denom = lambda + u * px0 + x1 * px1;
    const rlgd_real g0 = px0 / denom, g1 = px1 / denom;
    const rlgd_real e = h - (s->w[0] * u + s->w[1] * x1);
    const rlgd_real inv_lambda = s->inv_lambda;
    rlgd_real d;
    s->w[0] += g0 * e;
    s->w[1] += g1 * e;
    /* P <- (P - g (P x)^T) / lambda, kept symmetric */
    P[0] = (P[0] - g0 * px0) * inv_lambda;
    P[1] = (P[1] - g0 * px1) * inv_lambda;
    P[2] = (P[2] - g1 * px1) * inv_lambda;
    {
        const rlgd_real trace = P[0] + P[2], cap = s->trace_cap;
        if (trace > cap) {
            const rlgd_real scale = cap / trace;
            P[0] *= scale;
            P[1] *= scale;
            P[2] *= scale;
        }
    }
    if (rlgd_hp_regressor_output(&s->hp, s->w, a, dz, h, u, &d)) { /* blown up (or NaN) */
        s->w[0] = s->w[1] = 0;
        s->P[0] = s->P[2] = s->p_init;
        s->P[1] = 0;
        ++s->recoveries;
    }
    return d;
}

void rlgd_rls_process(rlgd_rls *s, const double *a, const double *dz, int64_t n, double *d)
{
    int64_t i;
    for (i = 0; i < n; ++i) d[i] = (double)rlgd_rls_step(s, (rlgd_real)a[i], (rlgd_real)dz[i]);
}
