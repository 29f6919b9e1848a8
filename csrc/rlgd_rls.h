/* rlgd_rls.h: RLS dither stripper with a forgetting factor.
 *
 * The same two-gain model, reference and error signal as rlgd_lms (see rlgd_lms.h):
 *     h(k) = dZ(k) - dZ(k-1) + R h(k-1),  u(k) = da(k) - da(k-1) + R u(k-1),  x(k) = [u(k), u(k-1)]
 * with the gains found by exponentially weighted recursive least squares:
 *     g(k) = P x / (lambda + x^T P x)
 *     e(k) = h(k) - w^T x(k)                 a priori error
 *     w   <- w + g e
 *     P   <- (P - g x^T P) / lambda,   P(0) = p0 I
 *     (when the reference dies away P would grow by 1/lambda each sample: its trace is held at
 *      2 p0 at most, by scaling P, so that a record without dither does not overflow)
 *     d(k) = w1 a(k) + w2 a(k-1),  s(k) = Z(k) - d(k)
 * which minimises sum_i lambda^(k-i) e_i^2 (memory about 1 / (1 - lambda) samples). padasip's
 * FilterRLS(n=2, mu=lambda, eps=1/p0) is the same recursion.
 */
#ifndef RLGD_RLS_H
#define RLGD_RLS_H

#include "rlgd_hp_regressor.h"
#include "rlgd_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double lambda; /* forgetting factor, 0 < lambda <= 1 (memory ~ 1/(1-lambda) samples) */
    double p0;     /* initial covariance P(0) = p0 I, 1/(reference unit)^2, > 0 */
    double hp_pole; /* R, pole of the high-pass on the increments, 0 <= R < 1 (see rlgd_lms.h) */
} rlgd_rls_config;

extern const rlgd_rls_config rlgd_rls_default_config;

typedef struct {
    rlgd_rls_config config;
    rlgd_real lambda, inv_lambda, hp_pole; /* config's, in the build's type (converted in init) */
    rlgd_real trace_cap;                   /* 2 p0, the largest trace of P */
    rlgd_real p_init;                      /* p0 in the build's type (reset, recovery) */
    rlgd_real w[2];   /* w1, w2 */
    rlgd_real P[3];   /* P00, P01, P11 (symmetric) */
    rlgd_hp_regressor hp; /* h, u and the reference's past (rlgd_hp_regressor.h) */
    int64_t recoveries;   /* times the state blew up and was re-initialised (rlgd_rls_step) */
} rlgd_rls;

/* Validates and resets. RLGD_ERR_RANGE unless 0 < lambda <= 1, 0 < p0, and 2 p0 / lambda * 2^87 <=
 * the largest rlgd_real (x^T P x / lambda at the first steps, |x| <= 8 RLGD_INPUT_SCALE, with 16 to
 * spare: in float p0 <= 1e12 at lambda 1, and lambda = 1e-46, which is 0 in float, is refused). */
rlgd_status rlgd_rls_init(rlgd_rls *s, const rlgd_rls_config *config);
/* (the checked init, reset, step and process: every object's shape, rlgdemod.h) */
rlgd_status rlgd_rls_init_checked(uint64_t build_key, size_t object_size, rlgd_rls *s,
                                  const rlgd_rls_config *config);
#ifndef RLGD_BUILDING_CORE
#define rlgd_rls_init(s, config) \
    rlgd_rls_init_checked(RLGD_BUILD_KEY, sizeof(rlgd_rls), s, config)
#endif
void rlgd_rls_reset(rlgd_rls *s);

/* One sample: a = a(k), dz = Z(k) - Z(k-1) (0 on the first sample). Returns d(k), pulses.
 * A d(k) not finite or beyond RLGD_DITHER_LIMIT re-initialises w and P (the regressor keeps the
 * data's past), returns 0 for this sample and counts one recovery (as rlgd_lms_step). */
rlgd_real rlgd_rls_step(rlgd_rls *s, rlgd_real a, rlgd_real dz);

/* Block form, a loop of rlgd_rls_step: a, dz (n each) in, d (n) out. */
void rlgd_rls_process(rlgd_rls *s, const double *a, const double *dz, int64_t n, double *d);

#ifdef __cplusplus
}
#endif

#endif /* RLGD_RLS_H */
