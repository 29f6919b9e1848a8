/* rlgd_fir.h: linear-phase FIR low-pass on the pulse counter, exact at any counter value.
 *
 * The output is the low-passed angle of sample k - delay, computed as
 *     L(k) = x(k-D) + sum_j h_j * (x(k-j) - x(k-D)),   D = (num_taps - 1) / 2,
 * so a constant input passes exactly whatever the taps' DC gain, and every term is a small
 * difference of counts: the absolute counter value (2^40, or hours at 100 deg/s) never meets the
 * arithmetic. The history is stored relative to an integer base that follows the input.
 *
 * Symmetric taps (h_j = h_{N-1-j}, bit for bit: linear phase, every design of rlgdemod's) are
 * folded: sum_j h_j (x(k-j) + x(k-N+1+j) - 2 x(k-D)), half the multiplies; other taps take the
 * general sum.
 *
 * Memory: the caller owns an rlgd_fir (about 10 kB in double with the default capacity).
 */
#ifndef RLGD_FIR_H
#define RLGD_FIR_H

#include "rlgd_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int num_taps;                             /* odd, 3 .. RLGD_FIR_MAX_TAPS */
    int delay;                                /* (num_taps - 1) / 2, samples */
    int pos;                                  /* write index into hist, 0 .. num_taps-1 */
    int started;                              /* 0 until the first sample has filled the history */
    int symmetric;                            /* 1: h_j = h_{N-1-j} exactly, the sum is folded */
    rlgd_count base;                          /* pulses: integer origin of hist */
    rlgd_real taps[RLGD_FIR_MAX_TAPS];        /* time-reversed taps, taps[j] pairs with hist[pos+1+j] */
    rlgd_real hist[2 * RLGD_FIR_MAX_TAPS];    /* each sample twice, so a window is contiguous */
    rlgd_real rhist[2 * RLGD_FIR_MAX_TAPS];   /* the same newest first (symmetric taps), so that the
                                                 folded sum reads both halves forwards */
} rlgd_fir;

/* Validates (num_taps odd, within capacity, finite taps with sum |h_j| * RLGD_COUNT_SPAN at most 1/16
 * of the largest rlgd_real, so that no difference of counts overflows the sum: float sum |h_j| <=
 * 1.1e18) and resets. `taps` are h_0 .. h_{N-1}. */
rlgd_status rlgd_fir_init(rlgd_fir *fir, const double *taps, int num_taps);
/* (the checked init, reset, step and process: every object's shape, rlgdemod.h) */
rlgd_status rlgd_fir_init_checked(uint64_t build_key, size_t object_size, rlgd_fir *fir,
                                  const double *taps, int num_taps);
#ifndef RLGD_BUILDING_CORE
#define rlgd_fir_init(fir, taps, num_taps) \
    rlgd_fir_init_checked(RLGD_BUILD_KEY, sizeof(rlgd_fir), fir, taps, num_taps)
#endif

/* Forgets the history: the next sample fills it (the record is taken as static before its start). */
void rlgd_fir_reset(rlgd_fir *fir);

/* Pushes count x(k) and returns L(k) - x(k-D), pulses: the low-pass relative to the delayed input. */
rlgd_real rlgd_fir_step(rlgd_fir *fir, rlgd_count x);

/* x(k-D) - x(k) after the last step, pulses (exact): turns rlgd_fir_step's result into L(k) - x(k). */
rlgd_real rlgd_fir_centre_minus_newest(const rlgd_fir *fir);

/* Block form: out[i] = L(k) as double, absolute pulses. A loop of rlgd_fir_step. Every block
 * function of the core has this shape: object, inputs, n, outputs. */
void rlgd_fir_process(rlgd_fir *fir, const rlgd_count *x, int64_t n, double *out);

#ifdef __cplusplus
}
#endif

#endif /* RLGD_FIR_H */
