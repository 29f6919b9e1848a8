/* rlgdemod.h: umbrella header of the rlgdemod C core.
 *
 * Objects (one .c/.h pair each): rlgd_fir, rlgd_bandpass, rlgd_kalman, rlgd_pipeline (the seed
 * paper's method); the peer methods rlgd_lms, rlgd_rls, rlgd_notch, rlgd_moving_average, and
 * rlgd_demod (every method); rlgd_iqkf with rlgd_iqpipe (the resonator-IQ estimator, the default);
 * rlgd_unwrap (a 16- or 32-bit hardware counter to the 64-bit count); rlgd_guard (the read-error
 * guard in front of any method, and missing samples).
 * Conventions: the caller owns every struct; `*_init` validates and returns an rlgd_status;
 * `*_step` handles one sample and only computes; `*_process` is a loop of `*_step`.
 * So every object's header has the same shape (config, state, init and its checked form, reset,
 * step, process) and every .c the same pattern (init validates then resets, reset zeroes the
 * state, process loops over step), each with its own fields: a repeat by design, one convention.
 * No malloc, no VLA, no stdio. Build with -DRLGD_USE_FLOAT for single precision.
 */
#ifndef RLGDEMOD_H
#define RLGDEMOD_H

#include "rlgd_types.h"
#include "rlgd_fir.h"
#include "rlgd_bandpass.h"
#include "rlgd_kalman.h"
#include "rlgd_pipeline.h"
#include "rlgd_demod.h"
#include "rlgd_iqkf.h"
#include "rlgd_unwrap.h"
#include "rlgd_build.h"
#include "rlgd_guard.h"

/* Every header has its own extern "C" guard: any of them may be included alone from C++. */
#ifdef __cplusplus
extern "C" {
#endif

/* sizeof each object, for callers (such as the Python wrapper) that place them in their own memory. */
int64_t rlgd_sizeof_pipeline(void);
int64_t rlgd_sizeof_demod(void);
int64_t rlgd_sizeof_iqpipe(void);
int64_t rlgd_sizeof_guard(void);
int rlgd_real_size(void); /* 8 for the double build, 4 for float */

#ifdef __cplusplus
}
#endif

#endif /* RLGDEMOD_H */
