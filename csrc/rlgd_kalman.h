/* rlgd_kalman.h: the seed paper's Kalman dither stripper (Wang et al. 2023, eqs. 6-14).
 *
 * State X = [w1, w2, theta_k, theta_k-1]: the two stripping gains on the dither reference y(k),
 * y(k-1), and the low-frequency angle now and one sample ago. Transition (eq. 10)
 *     Phi = [[1,0,0,0],[0,1,0,0],[0,0,2,-1],[0,0,1,0]]
 * (gains are random walks; theta_k = 2 theta_k-1 - theta_k-2 + noise, i.e. the low-frequency angular
 * acceleration is a random walk), Q = diag(q1^2, q2^2, q3^2, 0), P0 = diag(p_gain, p_gain, p3, p4),
 * measurement Z(k) = w1 y(k) + w2 y(k-1) + theta_k + v, var(v) = r.
 * Dither estimate d(k) = w1 y(k) + w2 y(k-1) with the updated gains; stripped angle Z(k) - d(k).
 *
 * The angle states are held relative to the newest count (re-origined every sample by the exact
 * integer increment), so they stay a few hundred pulses in size at any counter value.
 */
#ifndef RLGD_KALMAN_H
#define RLGD_KALMAN_H

#include "rlgd_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double q1;      /* per-sample random-walk std of w1, dimensionless (> 0) */
    double q2;      /* per-sample random-walk std of w2, dimensionless (> 0) */
    double q3;      /* per-sample random-walk std of the angle's second difference, pulses (> 0) */
    double r;       /* measurement noise variance, pulses^2 (> 0) */
    double p_gain;  /* initial variance of w1 and w2 (the paper: 1), dimensionless (> 0) */
    double p3;      /* initial variance of theta_k, pulses^2 (> 0) */
    double p4;      /* initial variance of theta_k-1, pulses^2 (> 0) */
} rlgd_kalman_config;

/* The defaults rlgdemod documents and tunes (docs/method.md says why). */
extern const rlgd_kalman_config rlgd_kalman_default_config;

typedef struct {
    rlgd_kalman_config config;
    rlgd_real qq[3];       /* q1^2, q2^2, q3^2 in the build's type, converted once in init */
    rlgd_real r;           /* config.r in the build's type, pulses^2 */
    rlgd_real p_init[3];   /* p_gain, p3, p4 in the build's type: reset (also from the step's
                              recovery) converts nothing */
    rlgd_real x[4];        /* w1, w2, theta_k - Z(k), theta_k-1 - Z(k) */
    rlgd_real P[10];       /* state covariance, upper triangle by rows: 00 01 02 03 11 12 13 22 23 33 */
    int64_t recoveries;    /* times the state blew up and was re-initialised (rlgd_kalman_step) */
} rlgd_kalman;

/* Validates and resets: every q, r and p finite and > 0 (RLGD_ERR_RANGE otherwise), and small
 * enough that the first steps stay finite in rlgd_real: q3^2, r, p3 and p4 at most 2^-10 of the
 * largest rlgd_real (the predict forms 4 P22 - 4 P23 + P33 + q3^2; float: p3 <= 3.3e35, double:
 * p3 = 1e308 is refused), q1^2, q2^2 and p_gain at most 2^-90 of it (the update's y^2 P00 with a
 * reference |y| <= RLGD_INPUT_SCALE; float: p_gain <= 2.7e11). */
rlgd_status rlgd_kalman_init(rlgd_kalman *kf, const rlgd_kalman_config *config);
/* (the checked init, reset, step and process: every object's shape, rlgdemod.h) */
rlgd_status rlgd_kalman_init_checked(uint64_t build_key, size_t object_size, rlgd_kalman *kf,
                                     const rlgd_kalman_config *config);
#ifndef RLGD_BUILDING_CORE
#define rlgd_kalman_init(kf, config) \
    rlgd_kalman_init_checked(RLGD_BUILD_KEY, sizeof(rlgd_kalman), kf, config)
#endif

/* Back to the initial state: gains 0, angle at the next count, covariance P0. */
void rlgd_kalman_reset(rlgd_kalman *kf);

/* One predict + update. y0 = y(k), y1 = y(k-1), pulses; dz = Z(k) - Z(k-1), pulses (0 on the first
 * sample). Returns the dither estimate d(k), pulses. A d(k) that is not finite or beyond
 * RLGD_DITHER_LIMIT resets the filter (gains 0, the angle at the newest count, covariance P0), returns
 * 0 for this sample and counts one recovery. */
rlgd_real rlgd_kalman_step(rlgd_kalman *kf, rlgd_real y0, rlgd_real y1, rlgd_real dz);

/* Block form, a loop of rlgd_kalman_step: y0, y1, dz (n each) in, d (n) out, pulses. */
void rlgd_kalman_process(rlgd_kalman *kf, const double *y0, const double *y1, const double *dz,
                         int64_t n, double *d);

#ifdef __cplusplus
}
#endif

#endif /* RLGD_KALMAN_H */
