/* rlgd_unwrap.h: a hardware pulse counter of 2 to 32 bits turned into the exact 64-bit count that
 * every rlgdemod object takes.
 *
 * A gyro's up/down counter is a 16- or 32-bit register that wraps. Read it once per sample; the
 * step between two readings is their difference modulo 2^bits, taken into the signed range
 * [-2^(bits-1), 2^(bits-1)) (so the counter must move less than half its range between two
 * readings: at 4 kHz a 16-bit counter allows 131 million pulses/s), and summed into an int64 count.
 * The first reading, sign-extended from `bits`, is the first count (as rlgdemod's Python
 * CounterUnwrapper), so a counter read as two's complement gives the same numbers in both.
 * Integer arithmetic only: exact forever (the int64 count wraps after 2^63 pulses, as a count does).
 *
 * Memory: the caller owns an rlgd_unwrap (24 bytes).
 */
#ifndef RLGD_UNWRAP_H
#define RLGD_UNWRAP_H

#include "rlgd_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int bits;          /* counter width, 2 .. 32 */
    int started;       /* 0 until the first reading */
    uint32_t mask;     /* 2^bits - 1 */
    uint32_t last_raw; /* previous reading, low `bits` bits */
    rlgd_count count;  /* previous count, pulses */
} rlgd_unwrap;

/* Validates (2 <= bits <= 32: RLGD_ERR_RANGE otherwise) and resets. */
rlgd_status rlgd_unwrap_init(rlgd_unwrap *u, int bits);
/* (the checked init, reset, step and process: every object's shape, rlgdemod.h) */
rlgd_status rlgd_unwrap_init_checked(uint64_t build_key, size_t object_size, rlgd_unwrap *u,
                                     int bits);
#ifndef RLGD_BUILDING_CORE
#define rlgd_unwrap_init(u, bits) \
    rlgd_unwrap_init_checked(RLGD_BUILD_KEY, sizeof(rlgd_unwrap), u, bits)
#endif

/* Forgets the previous reading: the next one starts the count again (sign-extended). */
void rlgd_unwrap_reset(rlgd_unwrap *u);

/* Starts the count at `count` on the next reading instead (for a count carried across a restart). */
void rlgd_unwrap_start_at(rlgd_unwrap *u, rlgd_count count);

/* The count for the counter's reading `raw` (only its low `bits` bits are used), pulses. */
rlgd_count rlgd_unwrap_step(rlgd_unwrap *u, uint32_t raw);

/* Block form, a loop of rlgd_unwrap_step: count[i] for raw[i]. */
void rlgd_unwrap_process(rlgd_unwrap *u, const uint32_t *raw, int64_t n, rlgd_count *count);

#ifdef __cplusplus
}
#endif

#endif /* RLGD_UNWRAP_H */
