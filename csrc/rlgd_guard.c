#define RLGD_BUILDING_CORE /* the library's own calls use the unchecked inits (rlgd_build.h) */
#include "rlgd_guard.h"

#include <math.h>
#include <string.h>

const rlgd_guard_config rlgd_guard_default_config = {0.35, 7.0, 2.4, 4000.0, 400, 40, 1};

/* The running innovation std is kept within [1, SIGMA_CAP] times the design's: a long manoeuvre
 * (or vibration the model does not follow) widens the threshold, but never without bound. */
#define SIGMA_CAP 4.0
/* Innovations enter the running variance clipped at this many current stds. */
#define CLIP_SIGMAS RLGD_R(3.0)
/* A held count's innovation must also exceed this many times the recent mean |innovation| (over
 * about SHORT_SAMPLES samples): a burst of innovations (a drive jump the model follows late, an
 * oscillation at the dither) is the model's trouble, not a bad count. In quiet conditions the mean
 * |innovation| is 0.8 sigma, so this test is below the threshold and does not act. */
#define BURST_FACTOR RLGD_R(6.0)
/* Samples a jump must stay at its new level (each held) before it is followed. 2 was tried: it
 * told a burst of innovations at the dither frequency from a jump better, but the prediction
 * coasting over two samples cost a slip's following more (1.13 instead of 0.97 pulse 5 ms after a
 * slip, slips scenario, seed 3). */
#define JUMP_CONFIRMATIONS 1
#define SHORT_SAMPLES RLGD_R(16.0)
/* The step detector (rlgd_guard.h, STEP). A candidate opens at an innovation beyond
 * STEP_OPEN_SIGMA running RMS (the innovations' own, not floored at the design's std: a tuned loose
 * dither model's innovations are about half its design's std) and at least STEP_OPEN_FLOOR pulses. It
 * is a slip when the samples after the onset show the step at STEP_Z RMS or more and the window's
 * innovations less the step's signature, as means of neighbours, have a mean square of at most
 * STEP_CHI times what white noise gives (half the variance). */
#define STEP_OPEN_SIGMA RLGD_R(3.0)
#define STEP_OPEN_FLOOR RLGD_R(1.5)
#define STEP_Z RLGD_R(4.0)
#define STEP_CHI RLGD_R(1.2)
/* A candidate's onset must be sudden: |e| beyond ONSET_QUIET times the recent mean |innovation|
 * (~16 samples) and |e - e(k-1)| beyond ONSET_JUMP |e|. Slips of 3-5 pulses under strong noise
 * injection: mean |e| 0.11-0.22 of |e|, the jump 0.73-1.27 |e|; the clean candidates that got past
 * the window's two tests (tuning's stiffer candidates on the turntable and the radar scan, whose
 * body could not follow the manoeuvre): 0.39-1.47 and 0.27-0.63. */
#define ONSET_QUIET RLGD_R(3.0)
#define ONSET_JUMP RLGD_R(0.5)
/* The joint fit (step and nuisance) may move the step's size from the plain fit's by at most this
 * many pulses. Set on the clean sweep (section 8.1 of docs/zero_latency_estimator.md): without it
 * the stiff candidates of tuning on the noise-injection and lock-in records found slips of 2-10
 * pulses that were not there, their joint estimates 1.3-9 pulses from the plain ones; a drive
 * change within a slip's window moved it by 0.5 (noise_strong seed 9, slips of +-3, +4). */
#define NUISANCE_MOVE RLGD_R(1.0)
/* The free running variance enters innovations clipped at this many of its stds. */
#define FREE_CLIP_SIGMAS RLGD_R(4.0)
/* A held innovation beyond this many pulses is kept as its whole pulses (held_base, int64) and the
 * rest (rlgd_real): a float resolves 2^-11 pulse below 8192, but a re-sync of 2^30 pulses only to
 * 64, which would size its jump wrong and could even take it for motion. Within it the double
 * build computes as it always did (held_base 0: the same bits). */
#define HELD_EXACT_PULSES 4096
/* A held count's innovation up to this may be motion's onset (rlgd_guard.h) */
#define MOTION_PULSES ((rlgd_real)RLGD_GUARD_MOTION_PULSES)

static void refresh(rlgd_guard *g);

rlgd_status rlgd_guard_init(rlgd_guard *g, const rlgd_guard_config *config)
{
    if (g == 0 || config == 0) return RLGD_ERR_NULL;
    if (!(isfinite(config->sigma) && config->sigma > 0.0)) return RLGD_ERR_RANGE;
    if (!(isfinite(config->k_sigma) && config->k_sigma >= 0.0)) return RLGD_ERR_RANGE;
    if (!(isfinite(config->floor) && config->floor >= 0.0)) return RLGD_ERR_RANGE;
    if (!(isfinite(config->rms_samples) && config->rms_samples >= 1.0)) return RLGD_ERR_RANGE;
    if (config->arm_samples < 1) return RLGD_ERR_RANGE;
    if (config->delay < 0 || config->delay > 4096) return RLGD_ERR_RANGE;
    if (config->enabled != 0 && config->enabled != 1) return RLGD_ERR_RANGE;
    if (config->enabled && config->k_sigma == 0.0 && config->floor == 0.0) return RLGD_ERR_RANGE;
    g->config = *config;
    g->sigma = (rlgd_real)config->sigma;
    g->k_sigma = (rlgd_real)config->k_sigma;
    g->t_floor = (rlgd_real)config->floor;
    g->var_lo = (rlgd_real)(config->sigma * config->sigma);
    g->var_hi = (rlgd_real)((SIGMA_CAP * config->sigma) * (SIGMA_CAP * config->sigma));
    g->own_predictor = 0;
    /* no step detector until rlgd_guard_set_step */
    g->step_window = g->step_mark = g->step_nuis = 0;
    rlgd_guard_reset(g);
    return RLGD_OK;
}

rlgd_status rlgd_guard_init_predictor(rlgd_guard *g, const rlgd_guard_config *config,
                                      const rlgd_iqkf_config *predictor, const double *gain,
                                      int num_gains)
{
    rlgd_status st;
    if (g == 0) return RLGD_ERR_NULL;
    if ((st = rlgd_iqkf_init(&g->kf.predictor, predictor, gain, num_gains)) != RLGD_OK) return st;
    if ((st = rlgd_guard_init(g, config)) != RLGD_OK) return st;
    g->own_predictor = 1;
    return RLGD_OK;
}

/* The checked inits: the caller's build key and sizeof against the library's (rlgd_build.h). */
rlgd_status rlgd_guard_init_checked(uint64_t build_key, size_t object_size, rlgd_guard *g,
                                    const rlgd_guard_config *config)
{
    if (build_key != RLGD_BUILD_KEY || object_size != sizeof(rlgd_guard)) return RLGD_ERR_BUILD;
    return rlgd_guard_init(g, config);
}

rlgd_status rlgd_guard_init_predictor_checked(uint64_t build_key, size_t object_size,
                                              rlgd_guard *g, const rlgd_guard_config *config,
                                              const rlgd_iqkf_config *predictor,
                                              const double *gain, int num_gains)
{
    if (build_key != RLGD_BUILD_KEY || object_size != sizeof(rlgd_guard)) return RLGD_ERR_BUILD;
    return rlgd_guard_init_predictor(g, config, predictor, gain, num_gains);
}

void rlgd_guard_reset(rlgd_guard *g)
{
    g->started = 0;
    g->held = 0;
    g->after_gap = 0;
    g->quiet = 0;
    g->armed = 0;
    g->last_fed = 0;
    g->offset = 0;
    g->held_base = 0;
    g->held_e = RLGD_R(0.0);
    g->held_sum = RLGD_R(0.0);
    g->last_e = RLGD_R(0.0);
    g->mean_abs = g->sigma;
    g->offset_step = 0;
    g->var = g->var_lo;
    g->free_var = g->var; /* from the design's std; the innovations' own within ~1 s */
    g->var_alpha = (rlgd_real)(1.0 / g->config.rms_samples);
    g->tick = 0;
    refresh(g);
    g->sample = 0;
    g->rejected = g->read_errors = g->jumps = g->released = g->bridged = 0;
    g->npend = 0;
    g->delayed_offset = 0;
    g->provisional = 0;
    g->step_open = 0;
    if (g->own_predictor) rlgd_iqkf_reset(&g->kf.predictor);
}

rlgd_status rlgd_guard_set_step(rlgd_guard *g, const double *signature, int window,
                                int mark_window)
{
    int j;
    double g2 = 0.0;
    if (g == 0) return RLGD_ERR_NULL;
    if (window == 0) {
        g->step_window = 0;
        g->step_open = 0;
        g->step_nuis = 0;
        return RLGD_OK;
    }
    if (signature == 0) return RLGD_ERR_NULL;
    if (g->own_predictor || window < 2 || window > RLGD_GUARD_MAX_STEP_WINDOW) return RLGD_ERR_RANGE;
    if (signature[0] != 1.0 || (mark_window != 0 && mark_window != 1)) return RLGD_ERR_RANGE;
    for (j = 0; j < window; ++j) {
        if (!(isfinite(signature[j]) && fabs(signature[j]) <= 10.0)) return RLGD_ERR_RANGE;
        g2 += signature[j] * signature[j];
    }
    if (!(g2 > 1.0 + 1e-6)) return RLGD_ERR_RANGE; /* the samples after the onset must show it */
    for (j = 0; j < window; ++j) g->step_sig[j] = (rlgd_real)signature[j];
    g->step_g2 = (rlgd_real)g2;
    g->step_window = window;
    g->step_mark = mark_window;
    g->step_open = 0;
    g->step_nuis = 0;
    return RLGD_OK;
}

/* Inverts the n x n matrix a (n <= RLGD_GUARD_MAX_STEP_NUISANCE + 1, row-major, overwritten) into
 * inv by Gauss-Jordan with partial pivoting; 0 when a pivot falls below 1e-9 of the diagonal's
 * largest (the columns are near-dependent: the fit cannot tell them apart). */
#define SMALL_N (RLGD_GUARD_MAX_STEP_NUISANCE + 1)
static int invert_small(double a[SMALL_N][SMALL_N], double inv[SMALL_N][SMALL_N], int n)
{
    int i, j, k;
    double scale = 0.0;
    for (i = 0; i < n; ++i) {
        for (j = 0; j < n; ++j) inv[i][j] = i == j ? 1.0 : 0.0;
        if (fabs(a[i][i]) > scale) scale = fabs(a[i][i]);
    }
    for (k = 0; k < n; ++k) {
        int p = k;
        for (i = k + 1; i < n; ++i)
            if (fabs(a[i][k]) > fabs(a[p][k])) p = i;
        if (!(fabs(a[p][k]) > 1e-9 * scale)) return 0;
        for (j = 0; j < n; ++j) {
            double t = a[k][j];
            a[k][j] = a[p][j];
            a[p][j] = t;
            t = inv[k][j];
            inv[k][j] = inv[p][j];
            inv[p][j] = t;
        }
        {
            const double d = 1.0 / a[k][k];
            for (j = 0; j < n; ++j) {
                a[k][j] *= d;
                inv[k][j] *= d;
            }
        }
        for (i = 0; i < n; ++i) {
            const double f = a[i][k];
            if (i == k || f == 0.0) continue;
            for (j = 0; j < n; ++j) {
                a[i][j] -= f * a[k][j];
                inv[i][j] -= f * inv[k][j];
            }
        }
    }
    return 1;
}

/* The normal matrix of the columns (s, u_1 .. u_num) over the window's samples from `first` on,
 * in double: s as stored (the signature the per-sample sums use), the u_i as given. */
static void normal_matrix(const rlgd_guard *g, const double *columns, int num, int first,
                          double a[SMALL_N][SMALL_N])
{
    const int w = g->step_window;
    double sig[RLGD_GUARD_MAX_STEP_WINDOW];
    int i, j, k;
    for (k = 0; k < w; ++k) sig[k] = (double)g->step_sig[k];
    for (i = 0; i <= num; ++i) {
        const double *ci = i == 0 ? sig : columns + (i - 1) * w;
        for (j = 0; j <= num; ++j) {
            const double *cj = j == 0 ? sig : columns + (j - 1) * w;
            double sum = 0.0;
            for (k = first; k < w; ++k) sum += ci[k] * cj[k];
            a[i][j] = sum;
        }
    }
}

rlgd_status rlgd_guard_set_step_nuisance(rlgd_guard *g, const double *columns, int num)
{
    double a[SMALL_N][SMALL_N], inv[SMALL_N][SMALL_N], u[SMALL_N][SMALL_N], uinv[SMALL_N][SMALL_N];
    int i, j;
    if (g == 0) return RLGD_ERR_NULL;
    g->step_nuis = 0; /* off until it is valid (an error leaves it off) */
    g->step_open = 0;
    if (num == 0) return RLGD_OK;
    if (columns == 0) return RLGD_ERR_NULL;
    if (g->step_window == 0 || num < 0 || num > RLGD_GUARD_MAX_STEP_NUISANCE) return RLGD_ERR_RANGE;
    for (i = 0; i < num * g->step_window; ++i)
        if (!(isfinite(columns[i]) && fabs(columns[i]) <= 1e6)) return RLGD_ERR_RANGE;
    /* the fits with the onset and without it must tell the step from the nuisance */
    normal_matrix(g, columns, num, 0, a);
    for (i = 0; i < num; ++i) {
        for (j = 0; j < num; ++j) u[i][j] = a[i + 1][j + 1];
        g->step_gs[i] = (rlgd_real)a[i + 1][0];
    }
    if (!invert_small(a, inv, num + 1) || !invert_small(u, uinv, num)) return RLGD_ERR_RANGE;
    for (j = 0; j <= num; ++j) g->step_ginv[j] = (rlgd_real)inv[0][j];
    normal_matrix(g, columns, num, 1, a);
    if (!invert_small(a, inv, num + 1) || !(inv[0][0] > 0.0)) return RLGD_ERR_RANGE;
    for (j = 0; j <= num; ++j) g->step_g1inv[j] = (rlgd_real)inv[0][j];
    for (i = 0; i < num; ++i) {
        for (j = 0; j < num; ++j) g->step_uinv[i][j] = (rlgd_real)uinv[i][j];
        for (j = 0; j < g->step_window; ++j)
            g->step_u[i][j] = (rlgd_real)columns[i * g->step_window + j];
    }
    g->step_nuis = num;
    return RLGD_OK;
}

/* The threshold and the clip from the running variance (kept within its bounds). Refreshed every
 * REFRESH_SAMPLES samples, not every sample: the variance moves with a time constant of ~1 s, and
 * a square root per sample was a fifth of the guard's cost. */
#define REFRESH_SAMPLES 16
static void refresh(rlgd_guard *g)
{
    rlgd_real sd, t;
    if (g->var < g->var_lo) g->var = g->var_lo;
    if (g->var > g->var_hi) g->var = g->var_hi;
    sd = RLGD_SQRT(g->var);
    t = g->k_sigma * sd;
    g->t = t > g->t_floor ? t : g->t_floor;
    g->clip = CLIP_SIGMAS * sd;
    sd = RLGD_SQRT(g->free_var);
    g->free_clip = FREE_CLIP_SIGMAS * sd;
    g->free_sd = sd;
    g->step_open_t = STEP_OPEN_SIGMA * sd > STEP_OPEN_FLOOR ? STEP_OPEN_SIGMA * sd : STEP_OPEN_FLOOR;
}

/* The jumps older than D samples move into the delayed offset. */
static void age_jumps(rlgd_guard *g)
{
    const int64_t oldest = g->sample - 1 - g->config.delay; /* the delayed output's sample */
    int i, j = 0;
    for (i = 0; i < g->npend; ++i) {
        if (g->pend_at[i] <= oldest) {
            g->delayed_offset += g->pend_amount[i];
        } else {
            g->pend_at[j] = g->pend_at[i];
            g->pend_amount[j] = g->pend_amount[i];
            ++j;
        }
    }
    g->npend = j;
}

static void push_jump(rlgd_guard *g, int64_t at, int64_t amount)
{
    int i;
    if (g->npend == RLGD_GUARD_MAX_PENDING) { /* full: the oldest counts as D samples old */
        g->delayed_offset += g->pend_amount[0];
        for (i = 1; i < g->npend; ++i) {
            g->pend_at[i - 1] = g->pend_at[i];
            g->pend_amount[i - 1] = g->pend_amount[i];
        }
        --g->npend;
    }
    g->pend_at[g->npend] = at;
    g->pend_amount[g->npend] = amount;
    ++g->npend;
}

/* Running variance and arming from the innovation of a sample that was fed as read. */
static void learn(rlgd_guard *g, rlgd_real e)
{
    const rlgd_real a = RLGD_FABS(e), c = a > g->clip ? g->clip : a;
    const rlgd_real f = a > g->free_clip ? g->free_clip : a;
    g->var += g->var_alpha * (c * c - g->var);
    g->free_var += g->var_alpha * (f * f - g->free_var);
    g->mean_abs += ((a < g->t ? a : g->t) - g->mean_abs) * (RLGD_R(1.0) / SHORT_SAMPLES);
    if (a <= g->t) {
        if (g->quiet < g->config.arm_samples) ++g->quiet;
        if (g->quiet >= g->config.arm_samples) g->armed = 1;
    } else {
        g->quiet = 0;
    }
    if (++g->tick >= REFRESH_SAMPLES) {
        g->tick = 0;
        refresh(g);
    }
}

/* x to the nearest whole pulse, halves away from zero (llround). */
#ifdef RLGD_USE_FLOAT
/* Without a float-to-int64 conversion: on a single-precision FPU libgcc converts a float to int64
 * through double (llroundf too). Within 2^31 through int32, one instruction; beyond it x is a
 * whole number, taken from its bits (saturated beyond 2^63: no dither or body gives such a
 * prediction). */
static int64_t round_pulses(rlgd_real x)
{
    if (x > -2147483648.0f && x < 2147483648.0f) {
        int32_t i = (int32_t)x;       /* toward zero */
        const float r = x - (float)i; /* exact: the fraction */
        if (r >= 0.5f) ++i;
        else if (r <= -0.5f) --i;
        return i;
    }
    {
        uint32_t bits;
        int64_t v;
        int shift;
        memcpy(&bits, &x, sizeof bits);
        shift = (int)((bits >> 23) & 0xffu) - 150; /* |x| = (2^23 + mantissa) 2^shift, >= 8 */
        v = shift >= 40 ? INT64_MAX : (int64_t)((bits & 0x7fffffu) | 0x800000u) << shift;
        return (bits >> 31) ? -v : v;
    }
}
#else
static int64_t round_pulses(rlgd_real x) { return (int64_t)llround(x); }
#endif

/* The closed window's slip, pulses (0: none). First the step alone (the plain GLR test): m =
 * round(sum s e / sum s^2), the later samples' statistic sum_{j>=1} s e / sqrt(sum_{j>=1} s^2),
 * the residue with m s taken out. Failing that, the step fitted jointly with the nuisance (a drive
 * change inside the window, whose misfit failed the plain test), where two conditions hold that
 * keep the joint fit to what it is for: the innovations' running RMS is within the design's std
 * (a model whose innovations stray beyond it, a stiff dither model under noise injection, has
 * structure everywhere that a nuisance would fit, and a step with it), and the joint estimate is
 * within NUISANCE_MOVE of the plain one (the nuisance corrects a step's size, it does not make a
 * step). */
static rlgd_real smooth_residue(const rlgd_guard *g, rlgd_real m, const rlgd_real *cu)
{
    /* what is left once m s (and the nuisance cu) is taken out, as the mean of neighbours: the
     * top of the band, where no event a step could be taken for has its energy, left out (a drive
     * change's misfit is at the dither, a manoeuvre's below it; noise_strong seed 11 had a burst
     * near 1.6 kHz in a slip's window: 1.31 variances as it was, 0.31 so). White noise: the sum
     * over the W - 1 neighbour pairs is (W - 1) / 2 variances. */
    const int w = g->step_window;
    rlgd_real sum = RLGD_R(0.0), prev = RLGD_R(0.0);
    int i, j;
    for (j = 0; j < w; ++j) {
        rlgd_real r = g->step_e[j] - m * g->step_sig[j];
        for (i = 0; cu && i < g->step_nuis; ++i) r -= cu[i] * g->step_u[i][j];
        if (j > 0) sum += RLGD_R(0.25) * (r + prev) * (r + prev);
        prev = r;
    }
    return sum;
}

static rlgd_real step_size(const rlgd_guard *g)
{
    const int w = g->step_window, q = g->step_nuis;
    const rlgd_real sd2 = g->step_sd * g->step_sd, g2 = g->step_g2, plain = g->step_sum / g2;
    rlgd_real m = (rlgd_real)round_pulses(plain), after = g->step_sum - g->step_e0, c, rest;
    rlgd_real cu[RLGD_GUARD_MAX_STEP_NUISANCE];
    int i, j;
    if (m != RLGD_R(0.0) && after * m > RLGD_R(0.0) &&
        after * after >= STEP_Z * STEP_Z * (g2 - RLGD_R(1.0)) * sd2 &&
        smooth_residue(g, m, 0) <= STEP_CHI * RLGD_R(0.5) * (rlgd_real)(w - 1) * sd2)
        return m;
    if (q == 0 || g->step_sd > g->sigma) return RLGD_R(0.0);
    c = g->step_ginv[0] * g->step_sum;
    after = g->step_g1inv[0] * (g->step_sum - g->step_e0);
    for (i = 0; i < q; ++i) {
        c += g->step_ginv[i + 1] * g->step_usum[i];
        after += g->step_g1inv[i + 1] * (g->step_usum[i] - g->step_u[i][0] * g->step_e0);
    }
    if (RLGD_FABS(c - plain) > NUISANCE_MOVE) return RLGD_R(0.0);
    m = (rlgd_real)round_pulses(c);
    if (m == RLGD_R(0.0) || after * m <= RLGD_R(0.0)) return RLGD_R(0.0);
    /* the later samples: their joint estimate beyond STEP_Z of its std, sd sqrt(g1inv_0) */
    if (after * after < STEP_Z * STEP_Z * g->step_g1inv[0] * sd2) return RLGD_R(0.0);
    /* the residue with the step at its whole size, the nuisance fitted to what is left */
    for (i = 0; i < q; ++i) {
        cu[i] = RLGD_R(0.0);
        for (j = 0; j < q; ++j) cu[i] += g->step_uinv[i][j] * (g->step_usum[j] - m * g->step_gs[j]);
    }
    rest = smooth_residue(g, m, cu);
    return rest <= STEP_CHI * RLGD_R(0.5) * (rlgd_real)(w - 1 - q) * sd2 ? m : RLGD_R(0.0);
}

/* The step detector on a sample fed as read (fed: Z - O), innovation e. Returns the count to feed
 * (Z - O with the step once found) and adds its flags. */
static rlgd_count step_watch(rlgd_guard *g, rlgd_count fed, rlgd_real e, int *fl)
{
    const int w = g->step_window;
    if (g->step_open == 0) { /* idle: a compare (the threshold is refresh()'s) */
        const rlgd_real a = RLGD_FABS(e);
        /* ... and a sudden innovation out of quiet ones (as the hold asks of a read error): a
         * model that does not follow a manoeuvre has a train of innovations growing instead,
         * which over the window can look like a step's signature. Beyond T too: a slip just
         * above T that the hold's |e - e(k-1)| > T missed fell between the two (noise_strong
         * seed 12, +6 pulses, q_p = 0.5 with T = 5.96: neither held nor opened) */
        if (a > g->step_open_t && g->armed && a > ONSET_QUIET * g->mean_abs &&
            RLGD_FABS(e - g->last_e) > ONSET_JUMP * a) {
            int i;
            g->step_open = 1;
            for (i = 0; i < g->step_nuis; ++i) g->step_usum[i] = g->step_u[i][0] * e;
            g->step_sum = e; /* step_sig[0] = 1 */
            g->step_sum2 = e * e;
            g->step_e0 = g->step_e[0] = e;
            g->step_sd = g->free_sd;
            g->step_fed[0] = fed;
            g->step_twin = 0; /* until the block form sets the twin */
            *fl |= RLGD_GUARD_STEP_OPEN;
        }
        return fed;
    }
    {
        const int j = g->step_open++;
        int i;
        if (g->step_twin) { /* the quiet filter's innovation (agility would have changed it) */
            const rlgd_real dz = (rlgd_real)rlgd_count_diff(fed, g->last_fed);
            e = dz - rlgd_iqkf_predict_dz(&g->kf.step_kf);
            rlgd_iqkf_step(&g->kf.step_kf, dz);
        }
        for (i = 0; i < g->step_nuis; ++i) g->step_usum[i] += g->step_u[i][j] * e;
        g->step_sum += g->step_sig[j] * e;
        g->step_sum2 += e * e;
        g->step_e[j] = e;
        g->step_fed[j] = fed;
        if (g->step_open < w) return fed;
    }
    g->step_open = 0;
    {
        const rlgd_real m = step_size(g);
        int j;
        if (m == RLGD_R(0.0)) return fed;
        {
            const int64_t jump = round_pulses(m); /* m is whole */
            g->offset += jump;
            g->offset_step = jump;
            push_jump(g, g->sample - w, jump); /* the onset: W - 1 samples before this one */
            ++g->jumps;
            for (j = 0; j < w; ++j) g->step_fed[j] = rlgd_count_add(g->step_fed[j], -jump);
            *fl |= RLGD_GUARD_STEP_FOUND;
            return g->step_fed[w - 1];
        }
    }
}

rlgd_count rlgd_guard_screen(rlgd_guard *g, rlgd_count z, rlgd_real predicted_dz, int *flags)
{
    int fl = 0;
    rlgd_count fed;
    int64_t dz;          /* Z - O - the last fed count, pulses (exact) */
    rlgd_real e, t, left; /* left: the innovation this sample leaves (below) */
    ++g->sample;
    if (!g->started) {
        g->started = 1;
        g->last_fed = rlgd_count_add(z, -g->offset);
        if (flags) *flags = 0;
        return g->last_fed;
    }
    fed = rlgd_count_add(z, -g->offset);
    dz = rlgd_count_diff(fed, g->last_fed);
    /* e = (Z - O - last fed) - prediction: the integer part exact, then real */
    e = (rlgd_real)dz - predicted_dz;
    left = e;
    t = g->t;
    if (!g->config.enabled) {
        learn(g, e);
    } else if (g->held) {
        const int held = g->held;
        /* this innovation less the held ones' whole pulses (the difference of two int64s first:
         * a counter that stayed 2^30 pulses up leaves a few pulses and the prediction) */
        const rlgd_real eb = (rlgd_real)rlgd_count_diff(dz, g->held_base) - predicted_dz;
        g->step_open = 0;
        g->held = 0;
        const int provisional = g->provisional;
        g->provisional = 0;
        /* within T of both (a jump of less than 2 T): the nearer; "back" first took a slip just
         * above T for a read error, and the slip then went into the method (noise_strong seeds
         * 7 and 16, -6 pulses: |e| 6.43 and 5.98 against T = 5.96, |e'| below T) */
        const int stayed = RLGD_FABS(eb - g->held_e) <= t;
        const int back =
            RLGD_FABS(e) <= t && !(stayed && RLGD_FABS(eb - g->held_e) < RLGD_FABS(e));
        if (back) { /* the counter came back: the held samples were read errors */
            g->read_errors += held;
            fl |= RLGD_GUARD_READ_ERROR;
            learn(g, e);
        } else if (stayed && held < JUMP_CONFIRMATIONS) {
            /* it stayed: hold once more, a jump must stay for JUMP_CONFIRMATIONS samples */
            g->held = held + 1;
            g->held_sum += eb;
            ++g->rejected;
            g->provisional = provisional;
            fl |= RLGD_GUARD_HELD | (provisional ? RLGD_GUARD_PROVISIONAL : 0);
            fed = rlgd_count_add(g->last_fed, round_pulses(predicted_dz));
        } else if (stayed) { /* it stayed: a jump, followed from here */
            const int64_t rest = round_pulses((g->held_sum + eb) / (rlgd_real)(held + 1));
            const int64_t jump = rlgd_count_add(g->held_base, rest);
            g->offset = rlgd_count_add(g->offset, jump);
            g->offset_step = jump;
            push_jump(g, g->sample - 1 - held, jump); /* it began at the first held sample */
            ++g->jumps;
            fl |= RLGD_GUARD_JUMP;
            fed = rlgd_count_add(z, -g->offset);
            left = eb - (rlgd_real)rest; /* e - jump */
            learn(g, left);
        } else { /* neither: motion the model did not expect; stand down until quiet again */
            ++g->released;
            fl |= RLGD_GUARD_RELEASED | (provisional ? RLGD_GUARD_REPLAY : 0);
            g->armed = 0;
            learn(g, e);
            g->quiet = 0;
        }
    } else if (g->after_gap) { /* the prediction bridged a gap: no test on its first sample */
        g->after_gap = 0;
        g->step_open = 0;
        learn(g, e);
    } else if (g->armed && RLGD_FABS(e) > t && RLGD_FABS(e - g->last_e) > t &&
               RLGD_FABS(e) > BURST_FACTOR * g->mean_abs) {
        /* a count the model cannot have produced, and a sudden one (the innovation did not build
         * up over the last samples, as it does when motion outruns the model): hold it */
        const int64_t fed_dz = round_pulses(predicted_dz);     /* the prediction, rounded */
        const int64_t whole = rlgd_count_diff(dz, fed_dz);      /* Z - O - the count fed */
        g->held = 1;
        g->step_open = 0; /* a candidate's window ends unfound (the spare is the hold's now) */
        g->held_base = whole > HELD_EXACT_PULSES || whole < -HELD_EXACT_PULSES ? whole : 0;
        g->held_e = (rlgd_real)rlgd_count_diff(dz, g->held_base) - predicted_dz; /* base 0: e */
        g->held_sum = g->held_e;
        ++g->rejected;
        fl |= RLGD_GUARD_HELD;
        /* within what a body can do in one sample: maybe motion's onset, decided next sample */
        if (RLGD_FABS(e) <= MOTION_PULSES) {
            g->provisional = 1;
            fl |= RLGD_GUARD_PROVISIONAL;
        }
        fed = rlgd_count_add(g->last_fed, fed_dz);
    } else {
        learn(g, e);
        if (g->step_window) fed = step_watch(g, fed, e, &fl);
    }
    /* the innovation this sample leaves (a held one: none, the state moved on the prediction) */
    g->last_e = (fl & RLGD_GUARD_HELD) ? RLGD_R(0.0) : (fl & RLGD_GUARD_JUMP) ? left
              : (fl & RLGD_GUARD_STEP_FOUND)
                  ? e - (rlgd_real)g->offset_step * g->step_sig[g->step_window - 1]
                  : e;
    g->last_fed = fed;
    age_jumps(g);
    if (flags) *flags = fl;
    return fed;
}

rlgd_count rlgd_guard_bridge(rlgd_guard *g, rlgd_real predicted_dz)
{
    ++g->sample;
    ++g->bridged;
    g->last_fed = rlgd_count_add(g->last_fed, round_pulses(predicted_dz));
    /* what the prediction missed over the gap comes in with the next counts: stand down until
     * the innovations are back within the threshold */
    g->after_gap = 1;
    g->provisional = 0; /* a held run across a gap goes on as held (the spare missed the gap) */
    g->step_open = 0;
    g->armed = 0;
    g->quiet = 0;
    age_jumps(g);
    return g->last_fed;
}

void rlgd_guard_stats(const rlgd_guard *g, int64_t *rejected, int64_t *read_errors, int64_t *jumps,
                      int64_t *released, int64_t *bridged)
{
    if (rejected) *rejected = g->rejected;
    if (read_errors) *read_errors = g->read_errors;
    if (jumps) *jumps = g->jumps;
    if (released) *released = g->released;
    if (bridged) *bridged = g->bridged;
}

double rlgd_guard_threshold(const rlgd_guard *g) { return (double)g->t; }

int64_t rlgd_guard_offset(const rlgd_guard *g) { return g->offset; }

int64_t rlgd_guard_delayed_offset(const rlgd_guard *g) { return g->delayed_offset; }

/* ---------------------------------------------------------------------------------------------
 * The block forms: one loop (guarded_run), each method giving it a step callback that steps the
 * method with one count and, when asked, writes that sample's outputs. The loop is static inline
 * and every call passes a constant callback, so the compiler specialises it per method (no
 * indirect call per sample). */

enum { STEP_BRIDGE, STEP_QUIET, STEP_WRITE }; /* a missing sample; no outputs; this sample's */

/* Steps `method` with count `fed`; with STEP_WRITE writes the outputs of sample i, `origin` being
 * the count as read (fed with the offset now) and `late_shift` the offset at k - D less the offset
 * now (what a delayed output's origin differs by). Counts, not doubles: the per-sample form writes
 * them in rlgd_real (no double in the float build's interrupt), the block forms in double. */
typedef void (*guarded_step)(const void *io, void *method, rlgd_count fed, int64_t i, int mode,
                             rlgd_count origin, int64_t late_shift);

/* One sample behind the guard: `gaps` missing samples bridged before z (0 when none, or before the
 * first), then z screened and the method stepped (with STEP_WRITE for sample i). Returns the
 * RLGD_GUARD_* flags of z. Every block form's loop and the per-sample form are this. */
#if defined(__GNUC__) || defined(__clang__)
__attribute__((always_inline))
#endif
static inline int guarded_sample(rlgd_guard *g, void *method, size_t size, const int *started,
                                 rlgd_iqkf *predictor, rlgd_count z, int64_t gaps, int64_t i,
                                 guarded_step step, const void *io)
{
    void *spare = &g->spare;
    const int own = predictor == &g->kf.predictor; /* else the method's own, moved by its step */
    int64_t m;
    int fl;
    rlgd_count fed, before;
    if (*started) {
        for (m = 0; m < gaps; ++m) {
            before = g->last_fed;
            fed = rlgd_guard_bridge(g, rlgd_iqkf_predict_dz(predictor));
            if (own) rlgd_iqkf_step(predictor, (rlgd_real)rlgd_count_diff(fed, before));
            step(io, method, fed, i, STEP_BRIDGE, 0, 0);
        }
    }
    const int was_started = *started;
    before = g->last_fed;
    fed = rlgd_guard_screen(g, z, was_started ? rlgd_iqkf_predict_dz(predictor) : 0, &fl);
    if (fl & RLGD_GUARD_STEP_OPEN) {
        /* the quiet twin: the predictor before this sample, agility off, this sample's count */
        memcpy(&g->kf.step_kf, predictor, sizeof *predictor);
        rlgd_iqkf_agility_off(&g->kf.step_kf);
        rlgd_iqkf_step(&g->kf.step_kf, (rlgd_real)rlgd_count_diff(fed, before));
        g->step_twin = 1;
    }
    if (own) rlgd_iqkf_step(predictor, was_started ? (rlgd_real)rlgd_count_diff(fed, before) : 0);
    if (fl & RLGD_GUARD_REPLAY) memcpy(method, spare, size); /* the held samples were motion */
    if (fl & RLGD_GUARD_STEP_OPEN) memcpy(spare, method, size); /* before this sample */
    if (fl & RLGD_GUARD_STEP_FOUND) {
        /* a slip: the copy steps through the window with the counts less the slip, as if the
         * counter had not slipped, and the method continues from it */
        for (m = 0; m < g->step_window - 1; ++m) step(io, spare, g->step_fed[m], i, STEP_QUIET, 0, 0);
        memcpy(method, spare, size);
    }
    if (fl & RLGD_GUARD_PROVISIONAL) {
        /* the spare goes on with the count as read (from the method as it was before the run)
         * and gives this sample's outputs; the method takes the prediction */
        const rlgd_count read = rlgd_count_add(z, -g->offset);
        if (g->held == 1) memcpy(spare, method, size);
        step(io, spare, read, i, STEP_WRITE, rlgd_count_add(read, g->offset),
             g->delayed_offset - g->offset);
        step(io, method, fed, i, STEP_QUIET, 0, 0);
    } else {
        step(io, method, fed, i, STEP_WRITE, rlgd_count_add(fed, g->offset),
             g->delayed_offset - g->offset);
    }
    return fl;
}

static inline void guarded_run(rlgd_guard *g, void *method, size_t size, const int *started,
                               rlgd_iqkf *predictor, const rlgd_count *z, const int64_t *gaps,
                               int64_t n, unsigned char *rejected, guarded_step step,
                               const void *io)
{
    int64_t i, m;
    for (i = 0; i < n; ++i) {
        const int fl = guarded_sample(g, method, size, started, predictor, z[i], gaps ? gaps[i] : 0,
                                      i, step, io);
        if (rejected && (fl & RLGD_GUARD_STEP_FOUND) && g->step_mark)
            /* the window's earlier samples of this block */
            for (m = i - (g->step_window - 1) < 0 ? 0 : i - (g->step_window - 1); m < i; ++m)
                rejected[m] |= 2;
        if (rejected) rejected[i] = (unsigned char)((fl & RLGD_GUARD_HELD) != 0);
    }
}

/* What the block forms write, and for rlgd_demod how. */
typedef struct {
    const double *pickoff;                /* rlgd_demod's reference (n), or NULL */
    double *zero_lag, *fir, *stripped;    /* n each, or NULL */
    double *pairs;                        /* 2n: the phasor (pI, pQ) or the gains, or NULL */
    double *omega;                        /* n (kalman-iq), or NULL */
    int late_zl, has_gains;               /* rlgd_demod: the zero-lag output is delayed; gains */
} block_io;

static void write_row(const block_io *io, int64_t i, double zero_lag, double fir, double stripped,
                      double a, double b)
{
    if (io->zero_lag) io->zero_lag[i] = zero_lag;
    if (io->fir) io->fir[i] = fir;
    if (io->stripped) io->stripped[i] = stripped;
    if (io->pairs) {
        io->pairs[2 * i] = a;
        io->pairs[2 * i + 1] = b;
    }
}

static void iqpipe_step(const void *io_, void *method, rlgd_count fed, int64_t i, int mode,
                        rlgd_count origin_c, int64_t late_shift)
{
    const block_io *io = (const block_io *)io_;
    rlgd_iqpipe_output o;
    rlgd_iqpipe_step((rlgd_iqpipe *)method, fed, &o);
    if (mode != STEP_WRITE) return;
    const double origin = (double)origin_c, late = (double)rlgd_count_add(origin_c, late_shift);
    write_row(io, i, origin + (double)o.zero_lag, late + (double)o.fir,
              origin + (double)o.stripped, (double)o.pI, (double)o.pQ);
    if (io->omega) io->omega[i] = (double)o.omega;
}

void rlgd_guard_iqpipe_process(rlgd_guard *g, rlgd_iqpipe *p, const rlgd_count *z,
                               const int64_t *gaps, int64_t n, double *zero_lag, double *fir,
                               double *stripped, double *phasor, double *omega,
                               unsigned char *rejected)
{
    const block_io io = {0, zero_lag, fir, stripped, phasor, omega, 0, 0};
    /* the prediction is the estimator's own: after a replay, the spare's, copied into p */
    guarded_run(g, p, sizeof *p, &p->started, &p->kf, z, gaps, n, rejected, iqpipe_step, &io);
}

static void pipeline_step(const void *io_, void *method, rlgd_count fed, int64_t i, int mode,
                          rlgd_count origin_c, int64_t late_shift)
{
    const block_io *io = (const block_io *)io_;
    rlgd_pipeline_output o;
    rlgd_pipeline_step((rlgd_pipeline *)method, fed, &o);
    if (mode != STEP_WRITE) return;
    const double origin = (double)origin_c, late = (double)rlgd_count_add(origin_c, late_shift);
    write_row(io, i, origin + (double)o.zero_lag, late + (double)o.fir,
              origin + (double)o.stripped, (double)o.w1, (double)o.w2);
}

void rlgd_guard_pipeline_process(rlgd_guard *g, rlgd_pipeline *p, const rlgd_count *z,
                                 const int64_t *gaps, int64_t n, double *zero_lag, double *fir,
                                 double *stripped, double *gains, unsigned char *rejected)
{
    const block_io io = {0, zero_lag, fir, stripped, gains, 0, 0, 0};
    guarded_run(g, p, sizeof *p, &g->started, &g->kf.predictor, z, gaps, n, rejected, pipeline_step,
                &io);
}

/* Steps rlgd_demod and writes its row; `same` (a constant: each value has its own step callback)
 * is rlgd_demod_same_outputs: the outputs that are one value are converted and offset once. */
#if defined(__GNUC__) || defined(__clang__)
__attribute__((always_inline))
#endif
static inline void demod_row(const block_io *io, rlgd_demod *p, rlgd_count fed, int64_t i,
                             int mode, rlgd_count origin_c, int64_t late_shift, const int same)
{
    rlgd_demod_output o;
    double zl, origin, late;
    /* a bridged sample gets a pickoff of 0 */
    rlgd_demod_step(p, fed, io->pickoff && mode != STEP_BRIDGE ? (rlgd_real)io->pickoff[i] : 0, &o);
    if (mode != STEP_WRITE) return;
    origin = (double)origin_c;
    late = (double)rlgd_count_add(origin_c, late_shift);
    zl = (io->late_zl ? late : origin) + (double)o.zero_lag;
    write_row(io, i, zl, same == 2 ? zl : p->use_fir ? late + (double)o.fir : (double)NAN,
              same ? zl : (io->has_gains || !io->late_zl ? origin : late) + (double)o.stripped,
              io->has_gains ? (double)o.g1 : (double)NAN,
              io->has_gains ? (double)o.g2 : (double)NAN);
}

static void demod_step(const void *io_, void *method, rlgd_count fed, int64_t i, int mode,
                       rlgd_count origin, int64_t late_shift)
{
    demod_row((const block_io *)io_, (rlgd_demod *)method, fed, i, mode, origin, late_shift, 0);
}

static void demod_step_same(const void *io_, void *method, rlgd_count fed, int64_t i, int mode,
                            rlgd_count origin, int64_t late_shift)
{
    demod_row((const block_io *)io_, (rlgd_demod *)method, fed, i, mode, origin, late_shift, 1);
}

static void demod_step_fir(const void *io_, void *method, rlgd_count fed, int64_t i, int mode,
                           rlgd_count origin, int64_t late_shift)
{
    demod_row((const block_io *)io_, (rlgd_demod *)method, fed, i, mode, origin, late_shift, 2);
}

/* The prediction rlgd_demod's guard screens with: kalman-iq's own state, when the guard has no
 * predictor of its own (rlgd_guard_init: as rlgd_guard_iqpipe_process does), else the guard's. */
static rlgd_iqkf *demod_predictor(rlgd_guard *g, rlgd_demod *p, const int **started)
{
    if (p->config.method == RLGD_METHOD_KALMAN_IQ && !g->own_predictor) {
        *started = &p->started;
        return &p->part.iqkf;
    }
    *started = &g->started;
    return &g->kf.predictor;
}

/* Which of rlgd_demod's outputs are gains, and whether its zero-lag output is delayed. */
static void demod_shape(const rlgd_demod *p, int *has_gains, int *late_zl)
{
    const int m_ = p->config.method;
    *has_gains = m_ == RLGD_METHOD_KALMAN || m_ == RLGD_METHOD_LMS || m_ == RLGD_METHOD_RLS ||
                 m_ == RLGD_METHOD_NOTCH;
    /* the outputs that are the angle of sample k - D (the FIR; the FIR of the notched counts)
     * get the offset of sample k - D; the others (zero lag, or a period's moving average) O now */
    *late_zl = m_ == RLGD_METHOD_FIR || (m_ == RLGD_METHOD_NOTCH && !p->config.zero_lag);
}

void rlgd_guard_demod_process(rlgd_guard *g, rlgd_demod *p, const rlgd_count *z,
                              const double *pickoff, const int64_t *gaps, int64_t n,
                              double *zero_lag, double *fir, double *stripped, double *gains,
                              unsigned char *rejected)
{
    const int same = rlgd_demod_same_outputs(p);
    const int *started;
    rlgd_iqkf *predictor = demod_predictor(g, p, &started);
    block_io io = {0, 0, 0, 0, 0, 0, 0, 0};
    io.pickoff = pickoff;
    io.zero_lag = zero_lag;
    io.fir = fir;
    io.stripped = stripped;
    io.pairs = gains;
    demod_shape(p, &io.has_gains, &io.late_zl);
    /* one call per callback, each a constant: guarded_run specialised for it */
    if (same == 2)
        guarded_run(g, p, sizeof *p, started, predictor, z, gaps, n, rejected, demod_step_fir,
                    &io);
    else if (same)
        guarded_run(g, p, sizeof *p, started, predictor, z, gaps, n, rejected, demod_step_same,
                    &io);
    else
        guarded_run(g, p, sizeof *p, started, predictor, z, gaps, n, rejected, demod_step, &io);
}

/* What the per-sample form writes: the method's own output struct, in rlgd_real. */
typedef struct {
    int has_gains, late_zl;  /* as block_io's */
    rlgd_real pickoff;
    rlgd_demod_output *out;
} sample_io;

static void demod_sample_step(const void *io_, void *method, rlgd_count fed, int64_t i, int mode,
                              rlgd_count origin, int64_t late_shift)
{
    const sample_io *io = (const sample_io *)io_;
    rlgd_demod_output quiet, *out = mode == STEP_WRITE ? io->out : &quiet; /* only this sample's */
    rlgd_real shift;
    (void)i;
    rlgd_demod_step((rlgd_demod *)method, fed, mode != STEP_BRIDGE ? io->pickoff : 0, out);
    if (mode != STEP_WRITE) return;
    /* relative to the counter as read; a delayed output's origin is late_shift away (0 but in
     * the D samples after a jump) */
    shift = (rlgd_real)late_shift;
    out->origin = origin;
    if (((const rlgd_demod *)method)->use_fir) out->fir += shift;
    if (io->late_zl) out->zero_lag += shift;
    if (io->late_zl && !io->has_gains) out->stripped += shift;
}

int rlgd_guard_demod_step(rlgd_guard *g, rlgd_demod *p, rlgd_count z, rlgd_real pickoff,
                          int64_t missing, rlgd_demod_output *out)
{
    const int *started;
    rlgd_iqkf *predictor = demod_predictor(g, p, &started);
    sample_io io;
    demod_shape(p, &io.has_gains, &io.late_zl);
    io.pickoff = pickoff;
    io.out = out;
    return guarded_sample(g, p, sizeof *p, started, predictor, z, missing, 0, demod_sample_step,
                          &io);
}
