/* rlgd_rls: validation, the equations on a hand-checked sample, convergence to the exact gains with
 * a pickoff reference, independence of the counter's absolute value. */
#include "rlgd_test.h"

#define NSAMP 8000

/* The step as rlgd_test_strip_pickoff takes it (test_lms.c has its stripper's twin of this and
 * of the checks below: the two strippers are held to the same record and bounds). */
static rlgd_real rls_step(void *s, rlgd_real a, rlgd_real dz)
{
    return rlgd_rls_step((rlgd_rls *)s, a, dz);
}

int main(void)
{
    rlgd_rls s;
    rlgd_rls_config cfg = rlgd_rls_default_config;
    int i;

    cfg.lambda = 0;
    CHECK(rlgd_rls_init(&s, &cfg) == RLGD_ERR_RANGE);
    cfg.lambda = 1.01;
    CHECK(rlgd_rls_init(&s, &cfg) == RLGD_ERR_RANGE);
    cfg.lambda = 0.99;
    cfg.p0 = -1;
    CHECK(rlgd_rls_init(&s, &cfg) == RLGD_ERR_RANGE);
    cfg.p0 = 1;
    cfg.hp_pole = 1.0;
    CHECK(rlgd_rls_init(&s, &cfg) == RLGD_ERR_RANGE);
    CHECK(rlgd_rls_init(0, &cfg) == RLGD_ERR_NULL);
    cfg = rlgd_rls_default_config;
    CHECK(rlgd_rls_init(&s, &cfg) == RLGD_OK);

    /* First sample by hand: x = (10, 0), P = p0 I, g = P x / (lambda + x'Px), P <- (P - g x'P)/lambda. */
    {
        const double p0 = cfg.p0, lam = cfg.lambda;
        const double g0 = p0 * 10.0 / (lam + p0 * 100.0);
        rlgd_rls_step(&s, 10.0, 0.0); /* h = 0: no gain change, P shrinks along x */
        CHECK(s.w[0] == 0 && s.w[1] == 0);
        CHECK_NEAR(s.P[0], (p0 - g0 * p0 * 10.0) / lam, TOL_REL);
        CHECK_NEAR(s.P[1], 0.0, TOL_REL);
        CHECK_NEAR(s.P[2], p0 / lam, TOL_REL);
    }
    /* Without a reference P is held at trace 2 p0 instead of growing without bound. */
    rlgd_rls_reset(&s);
    for (i = 0; i < 100000; ++i) rlgd_rls_step(&s, 0, 0);
    CHECK(s.P[0] + s.P[2] <= 2 * cfg.p0 * (1 + 1e-6));

    /* The pickoff record: the gains go to (2, 0), the stripped angle to the truth. */
    rlgd_rls_reset(&s);
    rlgd_test_strip_pickoff("rls", rls_step, &s, s.w, NSAMP);
    return rlgd_test_report("test_rls");
}
