#define RLGD_BUILDING_CORE /* the library's own calls use the unchecked inits (rlgd_build.h) */
#include "rlgd_notch.h"

#include <math.h>

#define RLGD_PI 3.14159265358979323846

const rlgd_notch_config rlgd_notch_default_config = {
    4000.0, /* fs_hz */
    343.0,  /* dither_hz */
    20.0,   /* bandwidth_hz */
    1e-2,   /* mu */
    20.0    /* track_hz */
};

rlgd_status rlgd_notch_init(rlgd_notch *s, const rlgd_notch_config *config)
{
    double fs, lo, hi, t;
    if (s == 0 || config == 0) return RLGD_ERR_NULL;
    fs = config->fs_hz;
    if (!isfinite(fs) || !(fs > 0.0)) return RLGD_ERR_RANGE;
    if (!isfinite(config->dither_hz) || !(config->dither_hz > 0.0) || !(config->dither_hz < fs / 2))
        return RLGD_ERR_RANGE;
    if (!isfinite(config->bandwidth_hz) || !(config->bandwidth_hz > 0.0) ||
        !(config->bandwidth_hz < fs / 2))
        return RLGD_ERR_RANGE;
    if (!isfinite(config->mu) || config->mu < 0.0 || !(config->mu < 1.0)) return RLGD_ERR_RANGE;
    if (!isfinite(config->track_hz) || config->track_hz < 0.0) return RLGD_ERR_RANGE;
    s->config = *config;
    s->mu = (rlgd_real)config->mu;
    /* the frequencies as fractions of fs first: 2 pi f alone overflows for f near DBL_MAX */
    t = tan(RLGD_PI * (config->bandwidth_hz / fs));
    s->rho = (rlgd_real)((1.0 - t) / (1.0 + t));
    s->c0 = (rlgd_real)(-cos(2.0 * RLGD_PI * (config->dither_hz / fs)));
    lo = fmax(config->dither_hz - config->track_hz, 1e-6 * fs);
    hi = fmin(config->dither_hz + config->track_hz, fs / 2 * (1.0 - 1e-6));
    s->c_lo = (rlgd_real)(-cos(2.0 * RLGD_PI * (lo / fs)));
    s->c_hi = (rlgd_real)(-cos(2.0 * RLGD_PI * (hi / fs)));
    rlgd_notch_reset(s);
    return RLGD_OK;
}

void rlgd_notch_reset(rlgd_notch *s)
{
    s->c = s->c0;
    s->dz1 = 0;
    s->f0_1 = s->f0_2 = s->f0_3 = 0;
    s->b1_1 = 0;
    s->y1 = 0;
    s->psi1 = s->psi2 = 0;
    s->phi1 = 0;
    s->power = 0;
    s->recoveries = 0;
}

RLGD_X86_CLONES /* rlgd_types.h */
rlgd_real rlgd_notch_step(rlgd_notch *s, rlgd_real dz)
{
    const rlgd_real rho = s->rho, c = s->c;
    const rlgd_real half = (1 - rho) / 2;
    const rlgd_real v = dz + s->dz1;
    const rlgd_real f1 = v - rho * s->b1_1;
    const rlgd_real f0 = f1 - c * s->f0_1;
    const rlgd_real b1 = c * f0 + s->f0_1;
    const rlgd_real y = v - half * (f0 - s->f0_2);
    const rlgd_real psi = (s->f0_1 - s->f0_3) - c * (1 + rho) * s->psi1 - rho * s->psi2;
    const rlgd_real phi = (1 - rho * rho) / 2 * psi;
    const rlgd_real ey = y - s->y1, ephi = phi - s->phi1;

    s->power += RLGD_R(0.01) * (ephi * ephi - s->power);
    if (s->mu > 0) {
        rlgd_real cn = c - s->mu * ey * ephi / (s->power + RLGD_R(1e-9));
        if (cn < s->c_lo) cn = s->c_lo;
        if (cn > s->c_hi) cn = s->c_hi;
        s->c = cn;
    }
    s->dz1 = dz;
    s->f0_3 = s->f0_2;
    s->f0_2 = s->f0_1;
    s->f0_1 = f0;
    s->b1_1 = b1;
    s->y1 = y;
    s->psi2 = s->psi1;
    s->psi1 = psi;
    s->phi1 = phi;
    {
        const rlgd_real d = half * f0;
        if (!(RLGD_FABS(d) <= (rlgd_real)RLGD_DITHER_LIMIT) || !isfinite(s->c) || !isfinite(s->power) ||
            !isfinite(b1) || !isfinite(psi)) {
            const int64_t n = s->recoveries; /* blown up (or NaN): start again from here */
            rlgd_notch_reset(s);
            s->dz1 = isfinite(dz) ? dz : 0;
            s->recoveries = n + 1;
            return 0;
        }
        return d;
    }
}

double rlgd_notch_frequency_hz(const rlgd_notch *s)
{
    return acos(-(double)s->c) / (2.0 * RLGD_PI) * s->config.fs_hz; /* no overflow at any fs */
}

void rlgd_notch_process(rlgd_notch *s, const double *dz, int64_t n, double *d)
{
    int64_t i;
    for (i = 0; i < n; ++i) d[i] = (double)rlgd_notch_step(s, (rlgd_real)dz[i]);
}
