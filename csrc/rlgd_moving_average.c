#define RLGD_BUILDING_CORE /* the library's own calls use the unchecked inits (rlgd_build.h) */
#include "rlgd_moving_average.h"

#include <math.h>

rlgd_status rlgd_moving_average_init(rlgd_moving_average *m, const rlgd_moving_average_config *config)
{
    double l, f;
    if (m == 0 || config == 0) return RLGD_ERR_NULL;
    l = config->period_samples;
    if (!isfinite(l) || l < 2.0) return RLGD_ERR_RANGE;
    if (l > RLGD_MA_MAX_PERIOD) return RLGD_ERR_CAPACITY;
    m->config = *config;
    m->n = (int)floor(l);
    f = l - m->n;
    m->c1 = (rlgd_real)(0.5 + f - 0.5 * f * f);
    m->c2 = (rlgd_real)(0.5 * f * f);
    m->inv_l = (rlgd_real)(1.0 / l);
    rlgd_moving_average_reset(m);
    return RLGD_OK;
}

void rlgd_moving_average_reset(rlgd_moving_average *m)
{
    m->pos = 0;
    m->started = 0;
    m->wide = 0;
    m->sum = 0;
}

/* Z(k-j) for j = 1 .. n+1, after Z(k-1) was written at pos. */
static rlgd_count back(const rlgd_moving_average *m, int j)
{
    int i = m->pos - (j - 1);
    if (i < 0) i += m->n + 1;
    return m->ring[i];
}

RLGD_X86_CLONES /* rlgd_types.h */
rlgd_real rlgd_moving_average_step(rlgd_moving_average *m, rlgd_count z)
{
    const int n = m->n;
    rlgd_count zn, zn1;
    int64_t inner;
    rlgd_real out;
    int j;

    if (!m->started) {
        for (j = 0; j <= n; ++j) m->ring[j] = z;
        m->pos = n;
        m->sum = (uint64_t)(n - 1) * (uint64_t)z;
        m->started = 1;
    }
    zn = back(m, n);
    zn1 = back(m, n + 1);
    {
        /* |sum_{j<n} (Z(k-j) - Z(k))| <= n^2/2 max|increment|: beyond 2^62 / (n+1)^2 it could wrap */
        const int64_t dz = rlgd_count_diff(z, back(m, 1));
        const uint64_t mag = dz < 0 ? (uint64_t)0 - (uint64_t)dz : (uint64_t)dz;
        /* no 64-bit division per sample (tens of cycles): below 2^21 pulses the bound cannot be
         * passed, as (n+1)^2 <= 2^40 (RLGD_MA_MAX_PERIOD < 2^20, rlgd_types.h) */
        if (mag >= ((uint64_t)1 << 21) &&
            mag > ((uint64_t)1 << 62) / ((uint64_t)(n + 1) * (uint64_t)(n + 1)))
            m->wide = n + 2;
    }
    if (m->wide > 0) {
        rlgd_real acc = 0;
        --m->wide;
        for (j = 1; j < n; ++j) acc += (rlgd_real)rlgd_count_diff(back(m, j), z);
        out = (acc + m->c1 * (rlgd_real)rlgd_count_diff(zn, z) +
               m->c2 * (rlgd_real)rlgd_count_diff(zn1, z)) * m->inv_l;
    } else {
        /* sum_{j=1}^{n-1} (Z(k-j) - Z(k)), exact: a small number computed modulo 2^64 and
         * converted back to int64 as rlgd_count_diff does */
        inner = (int64_t)(m->sum - (uint64_t)(n - 1) * (uint64_t)z);
        out = ((rlgd_real)inner + m->c1 * (rlgd_real)rlgd_count_diff(zn, z) +
               m->c2 * (rlgd_real)rlgd_count_diff(zn1, z)) * m->inv_l;
    }
    /* next window: Z(k) comes in, Z(k-n+1) leaves */
    m->sum += (uint64_t)z - (uint64_t)back(m, n - 1);
    m->pos = (m->pos + 1 == n + 1) ? 0 : m->pos + 1;
    m->ring[m->pos] = z;
    return out;
}

void rlgd_moving_average_process(rlgd_moving_average *m, const rlgd_count *z, int64_t n,
                                 double *out)
{
    int64_t i;
    for (i = 0; i < n; ++i) out[i] = (double)z[i] + (double)rlgd_moving_average_step(m, z[i]);
}
