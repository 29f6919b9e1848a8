/* rlgd_lms.h: LMS dither stripper (Widrow's adaptive noise canceller, as in Honeywell's US 7440109).
 *
 * Two gains w = [w1, w2] on a dither reference a(k), a(k-1) (the band-pass of the counter, or an
 * external dither pickoff). The angle itself is stripped; the gains are adapted on the high-passed
 * count increment, where the body motion is gone:
 *     h(k)  = dZ(k) - dZ(k-1) + R h(k-1)      high-passed count increment, dZ(k) = Z(k) - Z(k-1)
 *     u(k)  = da(k) - da(k-1) + R u(k-1)      the same high-pass of the reference's increment
 *     x(k)  = [u(k), u(k-1)]
 *     e(k)  = h(k) - w^T x(k)                 a priori error (the stripped output's h, gains frozen)
 *     w    <- w + mu e(k) x(k)                (Honeywell writes 2 mu; padasip's FilterLMS is this)
 *     d(k)  = w1 a(k) + w2 a(k-1)             dither estimate with the updated gains
 *     s(k)  = Z(k) - d(k)                     stripped angle, zero lag
 * The high-pass (1 - z^-1) / (1 - R z^-1) on the increment has a double zero at DC (a constant rate
 * leaves nothing, a constant acceleration a constant) and is about flat above its corner, so the
 * counter's quantisation noise is not emphasised over the dither as by a plain second difference.
 * With frozen gains h - w^T x is exactly the high-passed increment of s, so this is the LMS that
 * minimises that error's power: the regressor is filtered the way the error is ("filtered-x").
 * Everything is a difference of counts or a band-limited reference: no absolute counter value.
 */
#ifndef RLGD_LMS_H
#define RLGD_LMS_H

#include "rlgd_hp_regressor.h"
#include "rlgd_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double mu;      /* step size, 1/(reference unit)^2, > 0; stable for mu * 2 E[u^2] < 2 */
    double hp_pole; /* R, pole of the high-pass on the increments, 0 <= R < 1 (0: the plain second
                       difference; rlgdemod's default exp(-2 pi 70 Hz / fs)) */
} rlgd_lms_config;

/* The defaults rlgdemod documents (docs/methods.md says what they were tuned on). */
extern const rlgd_lms_config rlgd_lms_default_config;

typedef struct {
    rlgd_lms_config config;
    rlgd_real mu, hp_pole; /* config's, in the build's type (converted once in init) */
    rlgd_real w[2];   /* w1, w2, dimensionless (reference units to pulses) */
    rlgd_hp_regressor hp; /* h, u and the reference's past (rlgd_hp_regressor.h) */
    int64_t recoveries;   /* times the gains blew up and were re-initialised (rlgd_lms_step) */
} rlgd_lms;

/* Validates and resets. RLGD_ERR_RANGE unless 0 < mu and mu * 2^87 <= the largest rlgd_real (the
 * first update mu e u, |e|, |u| <= 8 RLGD_INPUT_SCALE, with 16 to spare: float mu <= 2.2e12), and
 * the pole is valid. */
rlgd_status rlgd_lms_init(rlgd_lms *s, const rlgd_lms_config *config);
/* (the checked init, reset, step and process: every object's shape, rlgdemod.h) */
rlgd_status rlgd_lms_init_checked(uint64_t build_key, size_t object_size, rlgd_lms *s,
                                  const rlgd_lms_config *config);
#ifndef RLGD_BUILDING_CORE
#define rlgd_lms_init(s, config) \
    rlgd_lms_init_checked(RLGD_BUILD_KEY, sizeof(rlgd_lms), s, config)
#endif

/* Gains 0, recoveries 0; the record is taken as static with no reference before its first sample. */
void rlgd_lms_reset(rlgd_lms *s);

/* One sample: a = a(k), dz = Z(k) - Z(k-1) (0 on the first sample). Returns d(k), pulses.
 * A d(k) that is not finite or beyond RLGD_DITHER_LIMIT (a step size too large for the data, or one
 * absurd sample) re-initialises the gains to 0 (the regressor keeps the data's past), returns 0 for
 * this sample and counts one recovery: one bad sample does not end the stripping. */
rlgd_real rlgd_lms_step(rlgd_lms *s, rlgd_real a, rlgd_real dz);

/* Block form, a loop of rlgd_lms_step: a, dz (n each) in, d (n) out. */
void rlgd_lms_process(rlgd_lms *s, const double *a, const double *dz, int64_t n, double *d);

#ifdef __cplusplus
}
#endif

#endif /* RLGD_LMS_H */
