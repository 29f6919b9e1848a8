#define RLGD_BUILDING_CORE /* the library's own calls use the unchecked inits (rlgd_build.h) */
#include "rlgd_fir.h"

#include <math.h>

rlgd_status rlgd_fir_init(rlgd_fir *fir, const double *taps, int num_taps)
{
    int j;
    double sum_abs = 0;
    if (fir == 0 || taps == 0) return RLGD_ERR_NULL;
    if (num_taps > RLGD_FIR_MAX_TAPS) return RLGD_ERR_CAPACITY;
    if (num_taps < 3 || num_taps % 2 == 0) return RLGD_ERR_RANGE;
    for (j = 0; j < num_taps; ++j) {
        if (!isfinite(taps[j])) return RLGD_ERR_RANGE;
        sum_abs += fabs(taps[j]);
    }
    if (!(sum_abs * RLGD_COUNT_SPAN <= RLGD_REAL_MAX / 16)) return RLGD_ERR_RANGE;
    for (j = 0; j < num_taps; ++j) {
        fir->taps[j] = (rlgd_real)taps[num_taps - 1 - j];
    }
    fir->num_taps = num_taps;
    fir->delay = (num_taps - 1) / 2;
    /* Linear phase (h_j = h_{N-1-j}, bit for bit, as every design of rlgdemod's) folds the sum in
     * half; any other taps take the general loop. */
    fir->symmetric = 1;
    for (j = 0; j < fir->delay; ++j)
        if (fir->taps[j] != fir->taps[num_taps - 1 - j]) fir->symmetric = 0;
    rlgd_fir_reset(fir);
    return RLGD_OK;
}

void rlgd_fir_reset(rlgd_fir *fir)
{
    fir->pos = 0;
    fir->started = 0;
    fir->base = 0;
}

/* Moves the integer origin to x, shifting the stored history by the same whole number of pulses. */
static void rebase(rlgd_fir *fir, rlgd_count x)
{
    const rlgd_real shift = (rlgd_real)rlgd_count_diff(x, fir->base);
    int j;
    for (j = 0; j < 2 * fir->num_taps; ++j) {
        fir->hist[j] -= shift;
        fir->rhist[j] -= shift;
    }
    fir->base = x;
}

/* RLGD_X86_CLONES (rlgd_types.h): the taps' loop four doubles or eight floats at a time. */
RLGD_X86_CLONES
rlgd_real rlgd_fir_step(rlgd_fir *fir, rlgd_count x)
{
    const int n = fir->num_taps;
    const rlgd_real *w;
    rlgd_real centre, acc0 = 0, acc1 = 0, acc2 = 0, acc3 = 0, v;
    int64_t dx;
    int j;

    if (!fir->started) {
        fir->base = x;
        for (j = 0; j < 2 * n; ++j) fir->hist[j] = fir->rhist[j] = 0;
        fir->started = 1;
    }
    dx = rlgd_count_diff(x, fir->base);
    if (dx > RLGD_REBASE_LIMIT || dx < -RLGD_REBASE_LIMIT) {
        rebase(fir, x);
        dx = 0;
    }
    v = (rlgd_real)dx;
    fir->hist[fir->pos] = v;
    fir->hist[fir->pos + n] = v;
    fir->rhist[n - 1 - fir->pos] = v; /* rhist[n-1-pos+i] = w[n-1-i] */
    fir->rhist[2 * n - 1 - fir->pos] = v;
    w = &fir->hist[fir->pos + 1]; /* the window, oldest first */
    centre = w[fir->delay];
    if (fir->symmetric) {
        /* h_j (w_j - c) + h_j (w_{N-1-j} - c) = h_j (w_j + w_{N-1-j} - 2c): half the multiplies.
         * The history holds whole pulses near the base (within RLGD_REBASE_LIMIT plus a window's
         * motion), so the bracket is exact in float as in double; only the accumulation's
         * rounding differs from the unfolded sum.
         * Eight accumulators (in a fixed order: no reassociation needed) so that the compiler
         * vectorises and the additions do not wait on each other. */
        const rlgd_real c2 = centre + centre;
        const rlgd_real *r = &fir->rhist[n - 1 - fir->pos]; /* r[j] = w[N-1-j] */
        const int d = fir->delay;
        rlgd_real acc4 = 0, acc5 = 0, acc6 = 0, acc7 = 0;
        /* pairs J .. J+7, one to each accumulator; R0 stands for r[J] */
#define RLGD_FOLD8(J, R0)                                                                          \
    do {                                                                                           \
        acc0 += fir->taps[J] * (w[J] + (R0) - c2);                                                 \
        acc1 += fir->taps[(J) + 1] * (w[(J) + 1] + r[(J) + 1] - c2);                               \
        acc2 += fir->taps[(J) + 2] * (w[(J) + 2] + r[(J) + 2] - c2);                               \
        acc3 += fir->taps[(J) + 3] * (w[(J) + 3] + r[(J) + 3] - c2);                               \
        acc4 += fir->taps[(J) + 4] * (w[(J) + 4] + r[(J) + 4] - c2);                               \
        acc5 += fir->taps[(J) + 5] * (w[(J) + 5] + r[(J) + 5] - c2);                               \
        acc6 += fir->taps[(J) + 6] * (w[(J) + 6] + r[(J) + 6] - c2);                               \
        acc7 += fir->taps[(J) + 7] * (w[(J) + 7] + r[(J) + 7] - c2);                               \
    } while (0)
        /* r[0] is the sample just stored, v: taken from the register, not read back (a vector
         * load of r[0..7] would wait for that store to reach the cache: a narrow store read back
         * by a wider load is not forwarded, about 10 ns a step, a third of the FIR's time). */
#ifdef RLGD_HAS_X86_CLONES
        /* With vectors (rlgd_types.h): j = 0 alone, then j = 1 .. d eight at a time, one AVX
         * vector of floats or two of doubles: the j = d term is the centre's,
         * w[d] + r[d] - 2c = 0 exactly, so it adds nothing, and it makes the 81 taps' 40 pairs
         * five whole groups, none left over to scalar code. */
        acc0 = fir->taps[0] * (w[0] + v - c2);
        for (j = 1; j + 7 <= d; j += 8) RLGD_FOLD8(j, r[j]);
#else
        /* Scalar (a Cortex-M4F): the pairs 0 .. d-1, the first eight on their own */
        j = 0;
        if (d >= 8) {
            RLGD_FOLD8(0, v);
            j = 8;
        }
        for (; j + 7 < d; j += 8) RLGD_FOLD8(j, r[j]);
#endif
#undef RLGD_FOLD8
        for (; j < d; ++j) acc0 += fir->taps[j] * (w[j] + r[j] - c2);
        fir->pos = (fir->pos + 1 == n) ? 0 : fir->pos + 1;
        return ((acc0 + acc1) + (acc2 + acc3)) + ((acc4 + acc5) + (acc6 + acc7));
    }
    /* Four accumulators so the compiler can vectorise without reassociating. */
    for (j = 0; j + 3 < n; j += 4) {
        acc0 += fir->taps[j] * (w[j] - centre);
        acc1 += fir->taps[j + 1] * (w[j + 1] - centre);
        acc2 += fir->taps[j + 2] * (w[j + 2] - centre);
        acc3 += fir->taps[j + 3] * (w[j + 3] - centre);
    }
    for (; j < n; ++j) acc0 += fir->taps[j] * (w[j] - centre);
    fir->pos = (fir->pos + 1 == n) ? 0 : fir->pos + 1;
    return (acc0 + acc1) + (acc2 + acc3);
}

rlgd_real rlgd_fir_centre_minus_newest(const rlgd_fir *fir)
{
    /* After a step, the newest sample sits at hist[pos - 1 + n] and the window starts at hist[pos]. */
    const int n = fir->num_taps;
    const rlgd_real *w = &fir->hist[fir->pos == 0 ? n : fir->pos];
    return w[fir->delay] - w[n - 1];
}

void rlgd_fir_process(rlgd_fir *fir, const rlgd_count *x, int64_t n, double *out)
{
    int64_t i;
    for (i = 0; i < n; ++i) {
        const rlgd_real low = rlgd_fir_step(fir, x[i]);
        out[i] = (double)x[i] + (double)rlgd_fir_centre_minus_newest(fir) + (double)low;
    }
}
