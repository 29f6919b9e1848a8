#define RLGD_BUILDING_CORE /* the library's own calls use the unchecked inits (rlgd_build.h) */
#include "rlgd_unwrap.h"

rlgd_status rlgd_unwrap_init(rlgd_unwrap *u, int bits)
{
    if (u == 0) return RLGD_ERR_NULL;
    if (bits < 2 || bits > 32) return RLGD_ERR_RANGE;
    u->bits = bits;
    u->mask = bits == 32 ? 0xFFFFFFFFu : (((uint32_t)1 << bits) - 1u);
    rlgd_unwrap_reset(u);
    return RLGD_OK;
}

void rlgd_unwrap_reset(rlgd_unwrap *u)
{
    u->started = 0;
    u->last_raw = 0;
    u->count = 0;
}

/* The low `bits` bits of v as a signed number in [-2^(bits-1), 2^(bits-1)). */
static int64_t sign_extend(const rlgd_unwrap *u, uint32_t v)
{
    const uint32_t half = (u->mask >> 1) + 1u; /* 2^(bits-1) */
    v &= u->mask;
    return (v & half) ? (int64_t)v - ((int64_t)u->mask + 1) : (int64_t)v;
}

void rlgd_unwrap_start_at(rlgd_unwrap *u, rlgd_count count)
{
    u->started = 2; /* the next reading is `count`, not its own value */
    u->count = count;
}

rlgd_count rlgd_unwrap_step(rlgd_unwrap *u, uint32_t raw)
{
    raw &= u->mask;
    if (u->started == 1) {
        /* (raw - last) modulo 2^bits, in the signed range: unsigned arithmetic, defined */
        u->count = rlgd_count_add(u->count, sign_extend(u, raw - u->last_raw));
    } else if (u->started == 0) {
        u->count = sign_extend(u, raw);
    }
    u->started = 1;
    u->last_raw = raw;
    return u->count;
}

void rlgd_unwrap_process(rlgd_unwrap *u, const uint32_t *raw, int64_t n, rlgd_count *count)
{
    int64_t i;
    for (i = 0; i < n; ++i) count[i] = rlgd_unwrap_step(u, raw[i]);
}
