/* rlgd_kalman: the paper's equations (6)-(14) written out with full 4x4 matrices in long double, on
 * absolute angles, against the core's structured, re-origined form; and convergence of the gains. */
#include "rlgd_test.h"

#define NSAMP 6000

static rlgd_kalman kf;

typedef long double ld;

/* Textbook Kalman step: X = Phi X, P = Phi P Phi' + Q, K = P H'/(H P H' + R), X += K (z - H X),
 * P = (I - K H) P. */
static void reference_step(ld X[4], ld P[4][4], const ld Q[4], ld r, ld y0, ld y1, ld z)
{
    static const ld Phi[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 2, -1}, {0, 0, 1, 0}};
    ld Xp[4], T[4][4], Pp[4][4], H[4], PH[4], S, K[4], e;
    int i, j, m;
    for (i = 0; i < 4; ++i) {
        Xp[i] = 0;
        for (j = 0; j < 4; ++j) Xp[i] += Phi[i][j] * X[j];
    }
    for (i = 0; i < 4; ++i)
        for (j = 0; j < 4; ++j) {
            T[i][j] = 0;
            for (m = 0; m < 4; ++m) T[i][j] += Phi[i][m] * P[m][j];
        }
    for (i = 0; i < 4; ++i)
        for (j = 0; j < 4; ++j) {
            Pp[i][j] = (i == j) ? Q[i] : 0;
            for (m = 0; m < 4; ++m) Pp[i][j] += T[i][m] * Phi[j][m];
        }
    H[0] = y0; H[1] = y1; H[2] = 1; H[3] = 0;
    S = r;
    for (i = 0; i < 4; ++i) {
        PH[i] = 0;
        for (j = 0; j < 4; ++j) PH[i] += Pp[i][j] * H[j];
        S += H[i] * PH[i];
    }
    e = z;
    for (i = 0; i < 4; ++i) e -= H[i] * Xp[i];
    for (i = 0; i < 4; ++i) {
        K[i] = PH[i] / S;
        X[i] = Xp[i] + K[i] * e;
    }
    for (i = 0; i < 4; ++i)
        for (j = 0; j < 4; ++j) {
            ld hp = 0;
            for (m = 0; m < 4; ++m) hp += H[m] * Pp[m][j];
            P[i][j] = Pp[i][j] - K[i] * hp;
        }
}

int main(void)
{
    const double pi = 3.14159265358979323846;
    rlgd_kalman_config cfg = rlgd_kalman_default_config;
    ld X[4] = {0, 0, 0, 0}, P[4][4] = {{0}}, Q[4];
    double worst_d = 0, worst_theta = 0;
    rlgd_count z, z_prev = 0;
    double y0, y1 = 0;
    int k;

    CHECK(rlgd_kalman_init(0, &cfg) == RLGD_ERR_NULL);
    cfg.r = 0;
    CHECK(rlgd_kalman_init(&kf, &cfg) == RLGD_ERR_RANGE);
    cfg.r = NAN;
    CHECK(rlgd_kalman_init(&kf, &cfg) == RLGD_ERR_RANGE);
    cfg = rlgd_kalman_default_config;
    cfg.q1 = 1e200;    /* finite, but its variance is not */
    CHECK(rlgd_kalman_init(&kf, &cfg) == RLGD_ERR_RANGE);
    cfg = rlgd_kalman_default_config;
    cfg.p3 = 1e300;    /* finite in double; not a float */
    CHECK(rlgd_kalman_init(&kf, &cfg) == (sizeof(rlgd_real) == sizeof(float) ? RLGD_ERR_RANGE : RLGD_OK));
    cfg = rlgd_kalman_default_config;
    CHECK(rlgd_kalman_init(&kf, &cfg) == RLGD_OK);

    Q[0] = (ld)cfg.q1 * cfg.q1; Q[1] = (ld)cfg.q2 * cfg.q2; Q[2] = (ld)cfg.q3 * cfg.q3; Q[3] = 0;
    P[0][0] = P[1][1] = cfg.p_gain; P[2][2] = cfg.p3; P[3][3] = cfg.p4;

    /* Counts: a ramp from 2^30 plus 0.8 y(k) + 0.3 y(k-1), y a 343 Hz sine of 400 pulses. */
    for (k = 0; k < NSAMP; ++k) {
        const rlgd_count origin = (rlgd_count)1 << 30;
        double dk;
        y0 = 400.0 * sin(2 * pi * 343.0 * k / 4000.0 + 0.3);
        z = origin + (rlgd_count)floor(50.0 * k + 0.8 * y0 + 0.3 * y1 + rlgd_test_uniform());
        if (k == 0) {
            /* the core starts its angle at the first count: so does the reference */
            X[2] = X[3] = (ld)(z - origin);
        }
        dk = (double)rlgd_kalman_step(&kf, (rlgd_real)y0, (rlgd_real)y1,
                                      k ? (rlgd_real)(z - z_prev) : 0);
        reference_step(X, P, Q, (ld)cfg.r, (ld)y0, (ld)y1, (ld)(z - origin));
        worst_d = fmax(worst_d, fabs(dk - (double)(X[0] * y0 + X[1] * y1)));
        worst_theta = fmax(worst_theta,
                           fabs((double)kf.x[2] + (double)(z - origin) - (double)X[2]));
        z_prev = z;
        y1 = y0;
    }
    printf("vs textbook long double: worst dither %.3g, worst theta %.3g pulses\n", worst_d,
           worst_theta);
    CHECK(worst_d <= (sizeof(rlgd_real) == 4 ? 0.05 : 1e-7));
    CHECK(worst_theta <= (sizeof(rlgd_real) == 4 ? 0.05 : 1e-7));
    printf("gains after %d samples: w1 %.4f, w2 %.4f\n", NSAMP, (double)kf.x[0], (double)kf.x[1]);
    CHECK_NEAR(kf.x[0], 0.8, 0.02);
    CHECK_NEAR(kf.x[1], 0.3, 0.02);
    return rlgd_test_report("test_kalman");
}
