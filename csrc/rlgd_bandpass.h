/* rlgd_bandpass.h: the dither reference y(k), a causal IIR band-pass of the counter.
 *
 * The band-pass is a cascade of second-order sections (scipy's `sos` layout, b0 b1 b2 a0 a1 a2 per
 * row). One section must have a zero at z = 1 (every band-pass does: it blocks DC). That zero is
 * taken out of the coefficients and applied exactly, as the integer increment x(k) - x(k-1), so
 *   - the band-pass's gain at DC is exactly zero: a counter at 2^40 leaks nothing into y, and
 *   - the sections only ever see increments, small numbers, in either build.
 *
 * Memory: the caller owns an rlgd_bandpass (under 1 kB).
 */
#ifndef RLGD_BANDPASS_H
#define RLGD_BANDPASS_H

#include "rlgd_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int num_sections;
    int started;
    rlgd_count last;                               /* pulses: previous input, for the increment */
    rlgd_real b[RLGD_SOS_MAX_SECTIONS][3];         /* numerators; one z = 1 zero taken out */
    rlgd_real a[RLGD_SOS_MAX_SECTIONS][2];         /* a1, a2 (a0 normalised to 1) */
    rlgd_real s[RLGD_SOS_MAX_SECTIONS][2];         /* transposed direct form II state */
} rlgd_bandpass;

/* Validates and resets. `sos` holds num_sections rows of 6 doubles (b0 b1 b2 a0 a1 a2), finite;
 * RLGD_ERR_RANGE when a0 = 0, or when the product over the sections of 4 (|b0|+|b1|+|b2|) / |a0|
 * times RLGD_COUNT_SPAN exceeds 1/16 of the largest rlgd_real (a first step on any increment could
 * overflow: float product <= 1.1e18, i.e. coefficients of 1e39 are refused).
 * RLGD_ERR_DESIGN when no section has a zero at z = 1 (|b0+b1+b2| <= 1e-9 * max|b|), or when a
 * section has a pole on or outside the unit circle (unstable: |a2| < 1 and |a1| < 1 + a2 required,
 * after normalising by a0). */
rlgd_status rlgd_bandpass_init(rlgd_bandpass *bp, const double *sos, int num_sections);
/* (the checked init, reset, step and process: every object's shape, rlgdemod.h) */
rlgd_status rlgd_bandpass_init_checked(uint64_t build_key, size_t object_size, rlgd_bandpass *bp,
                                       const double *sos, int num_sections);
#ifndef RLGD_BUILDING_CORE
#define rlgd_bandpass_init(bp, sos, num_sections) \
    rlgd_bandpass_init_checked(RLGD_BUILD_KEY, sizeof(rlgd_bandpass), bp, sos, num_sections)
#endif

void rlgd_bandpass_reset(rlgd_bandpass *bp);

/* Pushes count x(k), returns y(k), pulses. The first sample only sets the origin (y = 0). */
rlgd_real rlgd_bandpass_step(rlgd_bandpass *bp, rlgd_count x);

/* Pushes the increment dx = x(k) - x(k-1) directly (for callers that already have it). */
rlgd_real rlgd_bandpass_step_increment(rlgd_bandpass *bp, rlgd_real dx);

/* Block form, a loop of rlgd_bandpass_step. */
void rlgd_bandpass_process(rlgd_bandpass *bp, const rlgd_count *x, int64_t n, double *y);

#ifdef __cplusplus
}
#endif

#endif /* RLGD_BANDPASS_H */
