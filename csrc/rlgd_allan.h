/* The overlapping Allan variance's sums of squared second differences: the report's and the
 * metrics' one kernel that runs per sample and per averaging factor (rlgdemod.metrics.kernels).
 *
 * An analysis kernel, not part of the demodulator: built into the shared libraries that the
 * Python package loads, not into the firmware libraries. Double in every build (a sum of
 * 10^8 squares is not a float's job). */
#ifndef RLGD_ALLAN_H
#define RLGD_ALLAN_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* sum over k < n of ((x2[k] - x1[k]) - (x1[k] - x0[k]))^2, where for an averaging factor m
 * x0, x1, x2 are the angle at k, k + m and k + 2 m (three views of one array, or three chunks):
 * each term is the second difference taken as two m-sample increments first, so that a large
 * angle (a counter's start) does not cancel. Summed in blocks of `block` terms (0: one block),
 * each block's sum added to the total in order: the block boundaries, not the thread or the
 * chunking, decide the rounding. */
double rlgd_allan_sum(const double *x0, const double *x1, const double *x2, size_t n,
                      size_t block);

#ifdef __cplusplus
}
#endif

#endif /* RLGD_ALLAN_H */
