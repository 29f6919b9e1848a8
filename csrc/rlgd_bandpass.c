#define RLGD_BUILDING_CORE /* the library's own calls use the unchecked inits (rlgd_build.h) */
#include "rlgd_bandpass.h"

#include <math.h>

rlgd_status rlgd_bandpass_init(rlgd_bandpass *bp, const double *sos, int num_sections)
{
    int i, dc_section;
    double bmax, b0, b1, b2, a0;
    if (bp == 0 || sos == 0) return RLGD_ERR_NULL;
    if (num_sections > RLGD_SOS_MAX_SECTIONS) return RLGD_ERR_CAPACITY;
    if (num_sections < 1) return RLGD_ERR_RANGE;
    for (i = 0; i < 6 * num_sections; ++i)
        if (!isfinite(sos[i])) return RLGD_ERR_RANGE;
    /* The section whose numerator vanishes at z = 1 (largest relative margin first found). */
    dc_section = -1;
    for (i = 0; i < num_sections && dc_section < 0; ++i) {
        const double *row = sos + 6 * i;
        bmax = fmax(fabs(row[0]), fmax(fabs(row[1]), fabs(row[2])));
        if (bmax > 0.0 && fabs(row[0] + row[1] + row[2]) <= 1e-9 * bmax) dc_section = i;
    }
    if (dc_section < 0) return RLGD_ERR_DESIGN;
    {
        /* each section's first step: |out|, |state| <= 4 sum|b| |in| (|a1| < 2, |a2| < 1) */
        double growth = RLGD_COUNT_SPAN;
        for (i = 0; i < num_sections; ++i) {
            const double *row = sos + 6 * i;
            if (row[3] == 0.0) return RLGD_ERR_RANGE;
            growth *= 4.0 * (fabs(row[0]) + fabs(row[1]) + fabs(row[2])) / fabs(row[3]);
        }
        if (!(growth <= RLGD_REAL_MAX / 16)) return RLGD_ERR_RANGE;
    }
    for (i = 0; i < num_sections; ++i) {
        const double *row = sos + 6 * i;
        a0 = row[3];
        if (a0 == 0.0) return RLGD_ERR_RANGE;
        b0 = row[0] / a0; b1 = row[1] / a0; b2 = row[2] / a0;
        if (i == dc_section) {
            /* b0 + b1 z^-1 + b2 z^-2 = (1 - z^-1)(c0 + c1 z^-1) with c0 = b0, c1 = -b2; the
             * (1 - z^-1) factor is applied to the input as its exact increment. */
            bp->b[i][0] = (rlgd_real)b0;
            bp->b[i][1] = (rlgd_real)(-b2);
            bp->b[i][2] = 0;
        } else {
            bp->b[i][0] = (rlgd_real)b0;
            bp->b[i][1] = (rlgd_real)b1;
            bp->b[i][2] = (rlgd_real)b2;
        }
        /* Poles strictly inside the unit circle (the stability triangle of 1 + a1 z^-1 + a2 z^-2):
         * an unstable reference would run away without any input to blame. */
        if (!(fabs(row[5] / a0) < 1.0 && fabs(row[4] / a0) < 1.0 + row[5] / a0))
            return RLGD_ERR_DESIGN;
        bp->a[i][0] = (rlgd_real)(row[4] / a0);
        bp->a[i][1] = (rlgd_real)(row[5] / a0);
    }
    bp->num_sections = num_sections;
    rlgd_bandpass_reset(bp);
    return RLGD_OK;
}

void rlgd_bandpass_reset(rlgd_bandpass *bp)
{
    int i;
    for (i = 0; i < RLGD_SOS_MAX_SECTIONS; ++i) bp->s[i][0] = bp->s[i][1] = 0;
    bp->started = 0;
    bp->last = 0;
}

RLGD_X86_CLONES /* rlgd_types.h */
rlgd_real rlgd_bandpass_step_increment(rlgd_bandpass *bp, rlgd_real dx)
{
    rlgd_real v = dx;
    int i;
    for (i = 0; i < bp->num_sections; ++i) {
        const rlgd_real *b = bp->b[i], *a = bp->a[i];
        rlgd_real *s = bp->s[i];
        const rlgd_real out = b[0] * v + s[0];
        s[0] = b[1] * v - a[0] * out + s[1];
        s[1] = b[2] * v - a[1] * out;
        v = out;
    }
    return v;
}

rlgd_real rlgd_bandpass_step(rlgd_bandpass *bp, rlgd_count x)
{
    rlgd_real dx = 0;
    if (bp->started) dx = (rlgd_real)rlgd_count_diff(x, bp->last);
    bp->started = 1;
    bp->last = x;
    return rlgd_bandpass_step_increment(bp, dx);
}

void rlgd_bandpass_process(rlgd_bandpass *bp, const rlgd_count *x, int64_t n, double *y)
{
    int64_t i;
    for (i = 0; i < n; ++i) y[i] = (double)rlgd_bandpass_step(bp, x[i]);
}
