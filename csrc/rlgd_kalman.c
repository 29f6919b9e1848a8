#include "rlgd_kalman.h"

#include <math.h>

const rlgd_kalman_config rlgd_kalman_default_config = {
    1e-4,  /* q1 */
    1e-4,  /* q2 */
    0.05,  /* q3, pulses */
    0.1,   /* r, pulses^2 */
    1.0,   /* p_gain */
    1e4,   /* p3, pulses^2 */
    1e4    /* p4, pulses^2 */
};

static int positive(double v) { return isfinite(v) && v > 0.0; }

rlgd_status rlgd_kalman_init(rlgd_kalman *kf, const rlgd_kalman_config *config)
{
    if (kf == 0 || config == 0) return RLGD_ERR_NULL;
    if (!positive(config->q1) || !positive(config->q2) || !positive(config->q3) ||
        !positive(config->r) || !positive(config->p_gain) || !positive(config->p3) ||
        !positive(config->p4))
        return RLGD_ERR_RANGE;
    kf->config = *config;
    kf->qq[0] = config->q1 * config->q1;
    kf->qq[1] = config->q2 * config->q2;
    kf->qq[2] = config->q3 * config->q3;
    rlgd_kalman_reset(kf);
    return RLGD_OK;
}

void rlgd_kalman_reset(rlgd_kalman *kf)
{
    int i, j;
    for (i = 0; i < 4; ++i) {
        kf->x[i] = 0;
        for (j = 0; j < 4; ++j) kf->P[i][j] = 0;
    }
    kf->P[0][0] = (rlgd_real)kf->config.p_gain;
    kf->P[1][1] = (rlgd_real)kf->config.p_gain;
    kf->P[2][2] = (rlgd_real)kf->config.p3;
    kf->P[3][3] = (rlgd_real)kf->config.p4;
}

rlgd_real rlgd_kalman_step(rlgd_kalman *kf, rlgd_real y0, rlgd_real y1, rlgd_real dz)
{
    rlgd_real (*P)[4] = kf->P;
    rlgd_real *x = kf->x;
    rlgd_real t2, t3, ph[4], s, inv_s, e;
    int i, j;

    /* Re-origin the angle states to the new count, then predict: theta_k = 2 theta_k-1 - theta_k-2. */
    t2 = x[2] - dz;
    t3 = x[3] - dz;
    x[2] = 2 * t2 - t3;
    x[3] = t2;

    /* P <- Phi P Phi^T + Q; Phi only mixes indices 2 and 3: rows first, then columns. */
    for (j = 0; j < 4; ++j) {
        const rlgd_real r2 = P[2][j], r3 = P[3][j];
        P[2][j] = 2 * r2 - r3;
        P[3][j] = r2;
    }
    for (i = 0; i < 4; ++i) {
        const rlgd_real c2 = P[i][2], c3 = P[i][3];
        P[i][2] = 2 * c2 - c3;
        P[i][3] = c2;
    }
    P[0][0] += (rlgd_real)kf->qq[0];
    P[1][1] += (rlgd_real)kf->qq[1];
    P[2][2] += (rlgd_real)kf->qq[2];

    /* Update with H = [y0, y1, 1, 0] and the measurement Z(k) - Z(k) = 0. */
    for (i = 0; i < 4; ++i) ph[i] = P[i][0] * y0 + P[i][1] * y1 + P[i][2];
    s = y0 * ph[0] + y1 * ph[1] + ph[2] + (rlgd_real)kf->config.r;
    inv_s = 1 / s;
    e = -(x[0] * y0 + x[1] * y1 + x[2]);
    for (i = 0; i < 4; ++i) x[i] += ph[i] * inv_s * e;
    for (i = 0; i < 4; ++i) {
        const rlgd_real ki = ph[i] * inv_s;
        for (j = i; j < 4; ++j) {
            P[i][j] -= ki * ph[j];
            P[j][i] = P[i][j];
        }
    }
    return x[0] * y0 + x[1] * y1;
}
