/* rlgd_types.h: the scalar type, the counter type and status codes shared by every rlgdemod object.
 *
 * One scalar type per build: `double` by default, `float` when compiled with -DRLGD_USE_FLOAT.
 * Counts are always 64-bit integers: the unwrapped pulse counter, in pulses.
 */
#ifndef RLGD_TYPES_H
#define RLGD_TYPES_H

#include <float.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#ifdef RLGD_USE_FLOAT
typedef float rlgd_real;
/* A literal of the build's type: RLGD_R(0.5) is 0.5f in the float build, so no per-sample
 * arithmetic is promoted to double (on a single-precision FPU each such step is a library call). */
#define RLGD_R(x) x##f
#define RLGD_REAL_MAX ((double)FLT_MAX) /* a double: bounds are checked in double */
/* The math functions of the build's type (C99 <math.h>). */
#define RLGD_COS cosf
#define RLGD_SIN sinf
#define RLGD_SQRT sqrtf
#define RLGD_FABS fabsf
#else
typedef double rlgd_real;
#define RLGD_R(x) x
#define RLGD_REAL_MAX DBL_MAX
#define RLGD_COS cos
#define RLGD_SIN sin
#define RLGD_SQRT sqrt
#define RLGD_FABS fabs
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
    RLGD_ERR_DESIGN = 4,    /* coefficients that break a requirement (a band-pass that passes DC or is unstable) */
    RLGD_ERR_BUILD = 5      /* the caller was compiled with another scalar type, capacities or version
                               than the library (rlgd_build.h): its structs have another layout */
} rlgd_status;

/* A short English description of a status code (static storage). */
const char *rlgd_status_string(rlgd_status status);

/* Capacities of the fixed-size state buffers; override at compile time to trade memory for length
 * (firmware sets them to what its configuration needs: `rlgdemod export-c` writes them), with -D
 * flags or in a header named by -DRLGD_CONFIG_HEADER='"my_rlgd_config.h"'. The library and every
 * caller must see the same values: RLGD_BUILD_KEY below catches a difference at init. */
#ifdef RLGD_CONFIG_HEADER
#include RLGD_CONFIG_HEADER
#endif
#ifndef RLGD_FIR_MAX_TAPS
#define RLGD_FIR_MAX_TAPS 255
#endif
#ifndef RLGD_SOS_MAX_SECTIONS
#define RLGD_SOS_MAX_SECTIONS 8
#endif
#ifndef RLGD_MA_MAX_PERIOD
#define RLGD_MA_MAX_PERIOD 1024 /* longest moving-average period, samples (40 Hz dither at 40 kHz) */
#endif
#ifndef RLGD_IQ_MAX_TONES
#define RLGD_IQ_MAX_TONES 8     /* extra tones of the kalman-iq model */
#endif

/* The core's version, and the key of everything that changes a struct's layout: a caller compiled
 * with other settings than the library gets RLGD_ERR_BUILD from every *_init (rlgd_build.h), not
 * corrupted memory. Bits: 63..56 ABI version, 55..52 sizeof(rlgd_real), 51..36 FIR taps,
 * 35..28 band-pass sections, 27..8 moving-average period, 7..0 tones. */
#define RLGD_VERSION_MAJOR 0
#define RLGD_VERSION_MINOR 1
#define RLGD_VERSION_PATCH 0
#define RLGD_VERSION (RLGD_VERSION_MAJOR * 10000 + RLGD_VERSION_MINOR * 100 + RLGD_VERSION_PATCH)
#define RLGD_ABI_VERSION 11 /* bumped with every change of a public struct */
#define RLGD_BUILD_KEY                                                                            \
    (((uint64_t)RLGD_ABI_VERSION << 56) | ((uint64_t)sizeof(rlgd_real) << 52) |                   \
     ((uint64_t)RLGD_FIR_MAX_TAPS << 36) | ((uint64_t)RLGD_SOS_MAX_SECTIONS << 28) |              \
     ((uint64_t)RLGD_MA_MAX_PERIOD << 8) | (uint64_t)RLGD_IQ_MAX_TONES)
/* Each capacity fits its field of the key (a compile error otherwise). */
typedef char rlgd_capacities_fit_the_build_key
    [(RLGD_FIR_MAX_TAPS > 0 && RLGD_FIR_MAX_TAPS < 65536 && RLGD_SOS_MAX_SECTIONS > 0 &&
      RLGD_SOS_MAX_SECTIONS < 256 && RLGD_MA_MAX_PERIOD > 0 && RLGD_MA_MAX_PERIOD < 1048576 &&
      RLGD_IQ_MAX_TONES >= 0 && RLGD_IQ_MAX_TONES < 256) ? 1 : -1];

#ifdef RLGD_BUILDING_CORE
/* The core's own (not for callers): a per-sample function also compiled for AVX2, chosen at load
 * time on a CPU that has it (GCC's target_clones, x86-64 ELF). AVX2's three-operand instructions
 * spare SSE2's register copies and its loops run twice as wide; no FMA, so the results are the
 * same bits. Not with clang (14 leaves such a symbol undefined in a static library); off with
 * -DRLGD_NO_MULTIVERSION. */
#if defined(__x86_64__) && defined(__ELF__) && !defined(RLGD_NO_MULTIVERSION) &&                 \
    defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 6
#define RLGD_X86_CLONES __attribute__((target_clones("avx2", "default")))
#define RLGD_HAS_X86_CLONES 1 /* loops may be sized for AVX2's eight floats */
#else
#define RLGD_X86_CLONES
#endif
#endif

/* Values held relative to a moving integer origin are re-based once they drift this far from it,
 * so that they stay exact integers in a float (2^24) with room for a window's worth of motion. */
#define RLGD_REBASE_LIMIT 1048576 /* 2^20 pulses */

#ifdef __cplusplus
}
#endif

#endif /* RLGD_TYPES_H */
