/* rlgd_lms: validation, the equations on a hand-checked sample, convergence to the exact gains with
 * a pickoff reference, independence of the counter's absolute value. */
#include "rlgd_test.h"

#define NSAMP 8000

/* hand-checked values: exact but for rounding, relative to the build's type */
#define TOL_REL (sizeof(rlgd_real) == 8 ? 1e-12 : 1e-6)

int main(void)
{
    const double pi = 3.14159265358979323846;
    rlgd_lms s;
    rlgd_lms_config cfg = rlgd_lms_default_config;
    rlgd_count z[NSAMP];
    double a[NSAMP];
    int i;

    cfg.mu = 0;
    CHECK(rlgd_lms_init(&s, &cfg) == RLGD_ERR_RANGE);
    cfg.mu = 1e-6;
    cfg.hp_pole = 1.0;
    CHECK(rlgd_lms_init(&s, &cfg) == RLGD_ERR_RANGE);
    CHECK(rlgd_lms_init(0, &cfg) == RLGD_ERR_NULL);
    cfg = rlgd_lms_default_config;
    CHECK(rlgd_lms_init(&s, &cfg) == RLGD_OK);

    /* First two samples by hand: h = dz - dz1 + R h1, u likewise, e = h - w.x, w += mu e x. */
    {
        const double mu = cfg.mu, r = cfg.hp_pole;
        double h, u, e, w0, w1, u0, d;
        rlgd_lms_step(&s, 10.0, 0.0);            /* h = 0, u = 10, e = 0: nothing learnt */
        CHECK(s.w[0] == 0 && s.w[1] == 0);
        d = (double)rlgd_lms_step(&s, 4.0, 3.0); /* h = 3 + 0, u = (4-10) - (10-0) + r*10 */
        h = 3.0;
        u0 = 10.0;
        u = -16.0 + r * 10.0;
        e = h - 0.0;
        w0 = mu * e * u;
        w1 = mu * e * u0;
        CHECK_NEAR(s.w[0], w0, TOL_REL);
        CHECK_NEAR(s.w[1], w1, TOL_REL);
        CHECK_NEAR(d, w0 * 4.0 + w1 * 10.0, TOL_REL);
    }

    /* A counter at 2^40 turning at 3 pulses/sample, dither 400 sin(); the pickoff 0.5 * dither, so the
     * gains go to (2, 0) and the stripped angle to the truth. */
    for (i = 0; i < NSAMP; ++i) {
        const double dither = 400.0 * sin(2 * pi * 343.0 * i / 4000.0 + 0.3);
        z[i] = ((rlgd_count)1 << 40) + (rlgd_count)floor(3.0 * i + dither + 0.5);
        a[i] = 0.5 * dither;
    }
    rlgd_lms_reset(&s);
    {
        double worst = 0;
        for (i = 0; i < NSAMP; ++i) {
            const rlgd_real dz = i ? (rlgd_real)(z[i] - z[i - 1]) : 0;
            const double d = (double)rlgd_lms_step(&s, (rlgd_real)a[i], dz);
            if (i >= NSAMP / 2) {
                /* stripped - truth */
                const double err = (double)(z[i] - ((rlgd_count)1 << 40)) - d - 3.0 * i;
                worst = fmax(worst, fabs(err));
            }
        }
        printf("lms: gains %.6f %.6f, worst stripped error %.3f pulses\n", (double)s.w[0],
               (double)s.w[1], worst);
        CHECK_NEAR(s.w[0], 2.0, 2e-3);
        CHECK_NEAR(s.w[1], 0.0, 2e-3);
        CHECK(worst < 1.5); /* quantisation: the dither is stripped, the rounding stays */
    }
    return rlgd_test_report("test_lms");
}
