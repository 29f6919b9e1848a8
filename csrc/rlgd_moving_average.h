/* rlgd_moving_average.h: the classical integer-period demodulator, a moving average over exactly one
 * dither period of L = fs / f_dither samples (L need not be a whole number).
 *
 * The average is that of the angle interpolated linearly between samples, over [k - L, k]; with
 * L = n + f (n whole, 0 <= f < 1):
 *     y(k) = ( Z(k)/2 + sum_{j=1}^{n-1} Z(k-j) + (1/2 + f - f^2/2) Z(k-n) + (f^2/2) Z(k-n-1) ) / L
 * For a whole L this is the average of two plain L-sample boxes one sample apart, which nulls the
 * period exactly; for a fractional L the dither is nulled to about -70 dB. It keeps the noise
 * above the dither (no low-pass beyond the box) and is late by L/2 samples.
 *
 * The sum runs in exact unsigned 64-bit arithmetic, and every difference of counts is taken modulo
 * 2^64 (rlgd_count_diff), so a counter anywhere in the int64 range is fine, including one that
 * wraps from INT64_MAX to INT64_MIN inside the window; only differences from Z(k) meet the
 * rlgd_real arithmetic. At absurd rates (an increment beyond 2^62 / (n+1)^2 pulses per sample, some
 * 4e12 for a 12-sample period) the window's sum of differences could pass 2^63 and wrap; while such
 * an increment is in the window, the sum is taken difference by difference in rlgd_real instead
 * (exact differences, each below 2^63, so the output is right to the type's precision).
 */
#ifndef RLGD_MOVING_AVERAGE_H
#define RLGD_MOVING_AVERAGE_H

#include "rlgd_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* RLGD_MA_MAX_PERIOD, the longest period (samples), is set in rlgd_types.h. */

typedef struct {
    double period_samples; /* L, samples, 2 <= L <= RLGD_MA_MAX_PERIOD */
} rlgd_moving_average_config;

typedef struct {
    rlgd_moving_average_config config;
    int n;                  /* floor(L) */
    rlgd_real c1, c2;       /* weights of Z(k-n) and Z(k-n-1) */
    rlgd_real inv_l;        /* 1 / L */
    int pos;                /* ring index of Z(k-1) after a step */
    int started;
    int wide;               /* samples for which the window holds an increment too large for `sum` */
    uint64_t sum;           /* sum_{j=1}^{n-1} Z(k-j), modulo 2^64, for the next sample */
    rlgd_count ring[RLGD_MA_MAX_PERIOD + 2]; /* the last n + 1 counts */
} rlgd_moving_average;

rlgd_status rlgd_moving_average_init(rlgd_moving_average *m, const rlgd_moving_average_config *config);
/* (the checked init, reset, step and process: every object's shape, rlgdemod.h) */
rlgd_status rlgd_moving_average_init_checked(uint64_t build_key, size_t object_size,
                                             rlgd_moving_average *m,
                                             const rlgd_moving_average_config *config);
#ifndef RLGD_BUILDING_CORE
#define rlgd_moving_average_init(m, config) \
    rlgd_moving_average_init_checked(RLGD_BUILD_KEY, sizeof(rlgd_moving_average), m, config)
#endif
void rlgd_moving_average_reset(rlgd_moving_average *m);

/* Pushes Z(k); returns y(k) - Z(k), pulses (the history before the record is taken as Z(0)). */
rlgd_real rlgd_moving_average_step(rlgd_moving_average *m, rlgd_count z);

/* Block form, a loop of rlgd_moving_average_step: out[i] = y(k) as double, absolute pulses. */
void rlgd_moving_average_process(rlgd_moving_average *m, const rlgd_count *z, int64_t n,
                                 double *out);

#ifdef __cplusplus
}
#endif

#endif /* RLGD_MOVING_AVERAGE_H */
