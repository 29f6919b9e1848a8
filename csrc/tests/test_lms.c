/* rlgd_lms: validation, the equations on a hand-checked sample, convergence to the exact gains with
 * a pickoff reference, independence of the counter's absolute value. */
#include "rlgd_test.h"

#define NSAMP 8000

/* The step as rlgd_test_strip_pickoff takes it (test_rls.c has its stripper's twin of this and
 * of the checks below: the two strippers are held to the same record and bounds). */
static rlgd_real lms_step(void *s, rlgd_real a, rlgd_real dz)
{
    return rlgd_lms_step((rlgd_lms *)s, a, dz);
}

int main(void)
{
    rlgd_lms s;
    rlgd_lms_config cfg = rlgd_lms_default_config;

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

    /* The pickoff record: the gains go to (2, 0), the stripped angle to the truth. */
    rlgd_lms_reset(&s);
    rlgd_test_strip_pickoff("lms", lms_step, &s, s.w, NSAMP);
    return rlgd_test_report("test_lms");
}
