#define RLGD_BUILDING_CORE /* the library's own calls use the unchecked inits (rlgd_build.h) */
#include "rlgd_kalman.h"

#include <math.h>

const rlgd_kalman_config rlgd_kalman_default_config = {
    3e-4,  /* q1 */
    3e-4,  /* q2 */
    0.05,  /* q3, pulses */
    0.1,   /* r, pulses^2 */
    1.0,   /* p_gain */
    1e4,   /* p3, pulses^2 */
    1e4    /* p4, pulses^2 */
};

static int positive(double v) { return isfinite(v) && v > 0.0; }

/* The bounds of rlgd_kalman.h: a variance at most `share` of the largest rlgd_real. */
#define RLGD_KF_ANGLE_SHARE (1.0 / 1024.0)                    /* 2^-10 */
#define RLGD_KF_GAIN_SHARE (1.0 / 1237940039285380274899124224.0) /* 2^-90 */

/* A noise std whose variance is within `share` of the type's range (1e200 squares to inf). */
static int std_ok(double v, double share) { return positive(v) && v * v <= share * RLGD_REAL_MAX; }

/* A variance within `share` of the type's range (float, angle: 4 * 1e38 overflows). */
static int var_ok(double v, double share) { return positive(v) && v <= share * RLGD_REAL_MAX; }

rlgd_status rlgd_kalman_init(rlgd_kalman *kf, const rlgd_kalman_config *config)
{
    if (kf == 0 || config == 0) return RLGD_ERR_NULL;
    if (!std_ok(config->q1, RLGD_KF_GAIN_SHARE) || !std_ok(config->q2, RLGD_KF_GAIN_SHARE) ||
        !std_ok(config->q3, RLGD_KF_ANGLE_SHARE) || !var_ok(config->r, RLGD_KF_ANGLE_SHARE) ||
        !var_ok(config->p_gain, RLGD_KF_GAIN_SHARE) || !var_ok(config->p3, RLGD_KF_ANGLE_SHARE) ||
        !var_ok(config->p4, RLGD_KF_ANGLE_SHARE))
        return RLGD_ERR_RANGE;
    kf->config = *config;
    kf->qq[0] = (rlgd_real)(config->q1 * config->q1);
    kf->qq[1] = (rlgd_real)(config->q2 * config->q2);
    kf->qq[2] = (rlgd_real)(config->q3 * config->q3);
    kf->r = (rlgd_real)config->r;
    kf->p_init[0] = (rlgd_real)config->p_gain;
    kf->p_init[1] = (rlgd_real)config->p3;
    kf->p_init[2] = (rlgd_real)config->p4;
    rlgd_kalman_reset(kf);
    return RLGD_OK;
}

/* Index of P(i, j), i <= j, in the packed upper triangle. */
enum { P00, P01, P02, P03, P11, P12, P13, P22, P23, P33 };

void rlgd_kalman_reset(rlgd_kalman *kf)
{
    int i;
    for (i = 0; i < 4; ++i) kf->x[i] = 0;
    for (i = 0; i < 10; ++i) kf->P[i] = 0;
    kf->P[P00] = kf->p_init[0];
    kf->P[P11] = kf->p_init[0];
    kf->P[P22] = kf->p_init[1];
    kf->P[P33] = kf->p_init[2];
    kf->recoveries = 0;
}

RLGD_X86_CLONES /* rlgd_types.h */
rlgd_real rlgd_kalman_step(rlgd_kalman *kf, rlgd_real y0, rlgd_real y1, rlgd_real dz)
{
    rlgd_real *P = kf->P;
    rlgd_real *x = kf->x;
    rlgd_real t2, t3, p02, p12, p22, p23, ph0, ph1, ph2, ph3, s, inv_s, e;

    /* Re-origin the angle states to the new count, then predict: theta_k = 2 theta_k-1 - theta_k-2. */
    t2 = x[2] - dz;
    t3 = x[3] - dz;
    x[2] = 2 * t2 - t3;
    x[3] = t2;

    /* P <- Phi P Phi^T + Q, written out: Phi only mixes the angle indices 2 and 3. */
    p02 = P[P02];
    p12 = P[P12];
    p22 = P[P22];
    p23 = P[P23];
    P[P02] = 2 * p02 - P[P03];
    P[P03] = p02;
    P[P12] = 2 * p12 - P[P13];
    P[P13] = p12;
    P[P22] = 4 * p22 - 4 * p23 + P[P33] + kf->qq[2];
    P[P23] = 2 * p22 - p23;
    P[P33] = p22;
    P[P00] += kf->qq[0];
    P[P11] += kf->qq[1];

    /* Update with H = [y0, y1, 1, 0] and the measurement Z(k) - Z(k) = 0: ph = P H^T. */
    ph0 = P[P00] * y0 + P[P01] * y1 + P[P02];
    ph1 = P[P01] * y0 + P[P11] * y1 + P[P12];
    ph2 = P[P02] * y0 + P[P12] * y1 + P[P22];
    ph3 = P[P03] * y0 + P[P13] * y1 + P[P23];
    s = y0 * ph0 + y1 * ph1 + ph2 + kf->r;
    inv_s = 1 / s;
    e = -(x[0] * y0 + x[1] * y1 + x[2]) * inv_s;
    x[0] += ph0 * e;
    x[1] += ph1 * e;
    x[2] += ph2 * e;
    x[3] += ph3 * e;
    {
        /* P <- P - ph ph^T / s */
        const rlgd_real k0 = ph0 * inv_s, k1 = ph1 * inv_s, k2 = ph2 * inv_s, k3 = ph3 * inv_s;
        P[P00] -= k0 * ph0;
        P[P01] -= k0 * ph1;
        P[P02] -= k0 * ph2;
        P[P03] -= k0 * ph3;
        P[P11] -= k1 * ph1;
        P[P12] -= k1 * ph2;
        P[P13] -= k1 * ph3;
        P[P22] -= k2 * ph2;
        P[P23] -= k2 * ph3;
        P[P33] -= k3 * ph3;
    }
    {
        const rlgd_real d = x[0] * y0 + x[1] * y1;
        if (!(RLGD_FABS(d) <= (rlgd_real)RLGD_DITHER_LIMIT) || !isfinite(x[2]) || !isfinite(P[P22])) {
            const int64_t n = kf->recoveries; /* blown up (or NaN): start again from here */
            rlgd_kalman_reset(kf);
            kf->recoveries = n + 1;
            return 0;
        }
        return d;
    }
}

void rlgd_kalman_process(rlgd_kalman *kf, const double *y0, const double *y1, const double *dz,
                         int64_t n, double *d)
{
    int64_t i;
    for (i = 0; i < n; ++i)
        d[i] = (double)rlgd_kalman_step(kf, (rlgd_real)y0[i], (rlgd_real)y1[i], (rlgd_real)dz[i]);
}
