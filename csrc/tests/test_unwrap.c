/* rlgd_unwrap: a 64-bit count wrapped to 16 and 32 bits (and 2, 8, 31) comes back exactly, through
 * every wrap, at a counter start of 2^40, with steps up to just under half the range. */
#include "rlgd_test.h"

#define NSAMP 200000

static rlgd_count truth[NSAMP], back[NSAMP];
static uint32_t raw[NSAMP];

static void check_width(int bits, rlgd_count start)
{
    const int64_t half = (int64_t)1 << (bits - 1);
    const uint32_t mask = bits == 32 ? 0xFFFFFFFFu : (((uint32_t)1 << bits) - 1u);
    rlgd_unwrap u;
    int i, ok = 1, wraps = 0;
    truth[0] = start;
    for (i = 1; i < NSAMP; ++i) {
        /* steps up to +-(half - 1), biased upwards so the count runs through many wraps */
        const double r = rlgd_test_uniform();
        int64_t step = (int64_t)((2 * r - 0.8) * (double)(half - 1));
        if (step >= half) step = half - 1;
        if (step <= -half) step = -half + 1;
        truth[i] = rlgd_count_add(truth[i - 1], step);
    }
    for (i = 0; i < NSAMP; ++i) raw[i] = (uint32_t)((uint64_t)truth[i] & mask);
    for (i = 1; i < NSAMP; ++i) wraps += raw[i] < raw[i - 1] && truth[i] > truth[i - 1];
    CHECK(rlgd_unwrap_init(&u, bits) == RLGD_OK);
    rlgd_unwrap_process(&u, raw, NSAMP, back);
    for (i = 0; i < NSAMP; ++i)
        ok &= rlgd_count_diff(back[i], back[0]) == rlgd_count_diff(truth[i], truth[0]);
    CHECK(ok);
    CHECK(wraps > 10);
    /* start_at: the same counts, from the true start */
    rlgd_unwrap_reset(&u);
    rlgd_unwrap_start_at(&u, start);
    ok = 1;
    for (i = 0; i < NSAMP; ++i) ok &= rlgd_unwrap_step(&u, raw[i]) == truth[i];
    CHECK(ok);
}

int main(void)
{
    rlgd_unwrap u;
    const rlgd_count start = (rlgd_count)1 << 40;
    CHECK(rlgd_unwrap_init(0, 16) == RLGD_ERR_NULL);
    CHECK(rlgd_unwrap_init(&u, 1) == RLGD_ERR_RANGE);
    CHECK(rlgd_unwrap_init(&u, 33) == RLGD_ERR_RANGE);
    /* the Python CounterUnwrapper's doctest: 16 bits, 32766, 32767, -32768, -32767 */
    CHECK(rlgd_unwrap_init(&u, 16) == RLGD_OK);
    CHECK(rlgd_unwrap_step(&u, 32766u) == 32766);
    CHECK(rlgd_unwrap_step(&u, 32767u) == 32767);
    CHECK(rlgd_unwrap_step(&u, (uint32_t)-32768) == 32768);
    CHECK(rlgd_unwrap_step(&u, (uint32_t)-32767) == 32769);
    /* a negative first reading is sign-extended; bits above the width are ignored */
    rlgd_unwrap_reset(&u);
    CHECK(rlgd_unwrap_step(&u, 0xFFFFu) == -1);
    CHECK(rlgd_unwrap_step(&u, 0x12340001u) == 1);
    /* 32 bits: a step of -1 across 0 and a wrap at the top */
    CHECK(rlgd_unwrap_init(&u, 32) == RLGD_OK);
    CHECK(rlgd_unwrap_step(&u, 0x7FFFFFFFu) == INT64_C(0x7FFFFFFF));
    CHECK(rlgd_unwrap_step(&u, 0x80000001u) == INT64_C(0x80000001));
    check_width(2, start);
    check_width(8, -start);
    check_width(16, start);
    check_width(31, start);
    check_width(32, start);
    /* a count at the very top of int64 keeps wrapping as a count does */
    check_width(16, INT64_MAX - 1000);
    return rlgd_test_report("test_unwrap");
}
