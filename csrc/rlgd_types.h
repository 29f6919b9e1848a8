/* rlgd_types.h: the scalar type, the counter type and status codes shared by every rlgdemod object.
 *
 * One scalar type per build: `double` by default, `float` when compiled with -DRLGD_USE_FLOAT.
 * Counts are always 64-bit integers: the unwrapped pulse counter, in pulses.
 */
#ifndef RLGD_TYPES_H
#define RLGD_TYPES_H

#include <float.h>
#include <stdint.h>

#ifdef RLGD_USE_FLOAT
typedef float rlgd_real;
#define RLGD_REAL_MAX FLT_MAX
#else
typedef double rlgd_real;
#define RLGD_REAL_MAX DBL_MAX
#endif

/* What the inits' bounds are derived from (issue 16): a setting is refused when the first steps
 * could overflow rlgd_real for inputs up to these sizes, with a factor 16 to spare:
 *   RLGD_COUNT_SPAN    2^64 pulses, the largest difference of two counts (the FIR, the band-pass's
 *                      increment: non-recursive in the counts, so any input is covered);
 *   RLGD_INPUT_SCALE   2^40 pulses, the increment or reference value the adaptive strippers' first
 *                      steps are sized for (far beyond any dither; a 2^20 glitch is inside it).
 * Each init's header says its bound. */
#define RLGD_COUNT_SPAN 18446744073709551616.0 /* 2^64 */
#define RLGD_INPUT_SCALE 1099511627776.0       /* 2^40 */

/* A dither estimate larger than this is a stripper whose state blew up (non-finite, or far beyond
 * any mechanical dither, which is a few thousand pulses): the adaptive strippers (Kalman, LMS, RLS,
 * notch) then re-initialise themselves from the current sample on, output no dither for that sample,
 * and count the event in their `recoveries` field. */
#define RLGD_DITHER_LIMIT 1073741824.0 /* 2^30 pulses */

/* Where the recoveries happened, for telling one bad sample from settings that are unstable for the
 * data: the samples (counted since init or reset) of the first and last recovery of the latest
 * burst, recoveries less than RLGD_RECOVERY_BURST_GAP samples apart making one burst. A glitch gives
 * a short burst while the reference rings; unstable settings one that does not end. */
#define RLGD_RECOVERY_BURST_GAP 4096
typedef struct {
    int64_t steps;       /* samples seen */
    int64_t seen;        /* the recovery count at the last sample */
    int64_t burst_first; /* sample of the latest burst's first recovery, -1 before any */
    int64_t burst_last;  /* sample of its last recovery, -1 before any */
} rlgd_recovery_log;

static inline void rlgd_recovery_log_reset(rlgd_recovery_log *l)
{
    l->steps = 0;
    l->seen = 0;
    l->burst_first = l->burst_last = -1;
}

/* After each sample, with the part's recovery count. */
static inline void rlgd_recovery_log_step(rlgd_recovery_log *l, int64_t count)
{
    if (count != l->seen) {
        if (l->burst_last < 0 || l->steps - l->burst_last > RLGD_RECOVERY_BURST_GAP)
            l->burst_first = l->steps;
        l->burst_last = l->steps;
        l->seen = count;
    }
    ++l->steps;
}

/* The unwrapped pulse counter, pulses. It wraps modulo 2^64 like a hardware counter: after
 * INT64_MAX comes INT64_MIN. Never subtract or add counts with the signed operators (signed overflow
 * is undefined behaviour in C); use rlgd_count_diff and rlgd_count_add, which wrap. */
typedef int64_t rlgd_count;

/* a - b, pulses, modulo 2^64: the signed difference of two counts (exact whenever the true
 * difference fits in int64, which it does for any two samples of one record; across the
 * INT64_MAX -> INT64_MIN wrap it is the forward distance). The subtraction is done in uint64_t
 * (defined: modular) and converted back; a uint64_t above INT64_MAX converts to int64_t in an
 * implementation-defined way (C99 6.3.1.3), which is the two's-complement wrap on every target
 * this code supports, and is never undefined. For ordinary counts the result is a - b exactly. */
static inline int64_t rlgd_count_diff(rlgd_count a, rlgd_count b)
{
    return (int64_t)((uint64_t)a - (uint64_t)b);
}

/* base + d, modulo 2^64 (the count d pulses after base), by the same wrap as rlgd_count_diff. */
static inline rlgd_count rlgd_count_add(rlgd_count base, int64_t d)
{
    return (rlgd_count)((uint64_t)base + (uint64_t)d);
}

typedef enum {
    RLGD_OK = 0,
    RLGD_ERR_NULL = 1,      /* a required pointer is NULL */
    RLGD_ERR_RANGE = 2,     /* a setting is outside its documented range */
    RLGD_ERR_CAPACITY = 3,  /* more taps or sections than the compiled capacity */
    RLGD_ERR_DESIGN = 4     /* coefficients that break a requirement (a band-pass that passes DC or is unstable) */
} rlgd_status;

/* A short English description of a status code (static storage). */
const char *rlgd_status_string(rlgd_status status);

/* Capacities of the fixed-size state buffers; override at compile time to trade memory for length. */
#ifndef RLGD_FIR_MAX_TAPS
#define RLGD_FIR_MAX_TAPS 255
#endif
#ifndef RLGD_SOS_MAX_SECTIONS
#define RLGD_SOS_MAX_SECTIONS 8
#endif

/* Values held relative to a moving integer origin are re-based once they drift this far from it,
 * so that they stay exact integers in a float (2^24) with room for a window's worth of motion. */
#define RLGD_REBASE_LIMIT 1048576 /* 2^20 pulses */

#endif /* RLGD_TYPES_H */
