/* rlgd_types.h: the scalar type, the counter type and status codes shared by every rlgdemod object.
 *
 * One scalar type per build: `double` by default, `float` when compiled with -DRLGD_USE_FLOAT.
 * Counts are always 64-bit integers: the unwrapped pulse counter, in pulses.
 */
#ifndef RLGD_TYPES_H
#define RLGD_TYPES_H

#include <stdint.h>

#ifdef RLGD_USE_FLOAT
typedef float rlgd_real;
#else
typedef double rlgd_real;
#endif

/* The unwrapped pulse counter, pulses. */
typedef int64_t rlgd_count;

typedef enum {
    RLGD_OK = 0,
    RLGD_ERR_NULL = 1,      /* a required pointer is NULL */
    RLGD_ERR_RANGE = 2,     /* a setting is outside its documented range */
    RLGD_ERR_CAPACITY = 3,  /* more taps or sections than the compiled capacity */
    RLGD_ERR_DESIGN = 4     /* coefficients that break a requirement (e.g. a band-pass that passes DC) */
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
