#define RLGD_BUILDING_CORE /* the library's own calls use the unchecked inits (rlgd_build.h) */
#include "rlgd_iqkf.h"

#include <math.h>

static const double RLGD_PI = 3.14159265358979323846;
#define RLGD_PI_R RLGD_R(3.14159265358979323846)

int rlgd_iqkf_num_states(const rlgd_iqkf_config *config)
{
    return config->body_order + 4 + 2 * config->num_tones;
}

static int in_open_band(double w) { return isfinite(w) && w > 0.0 && w < RLGD_PI; }

/* The same in the build's type, for the tracker. */
static int in_open_band_r(rlgd_real w) { return isfinite(w) && w > 0 && w < RLGD_PI_R; }

rlgd_status rlgd_iqkf_init(rlgd_iqkf *kf, const rlgd_iqkf_config *config, const double *gain,
                           int num_gains)
{
    int i;
    if (kf == 0 || config == 0 || gain == 0) return RLGD_ERR_NULL;
    if (config->num_tones < 0) return RLGD_ERR_RANGE;
    if (config->num_tones > RLGD_IQ_MAX_TONES) return RLGD_ERR_CAPACITY;
    if (!in_open_band(config->omega)) return RLGD_ERR_RANGE;
    if (config->body_order < 2 || config->body_order > 4) return RLGD_ERR_RANGE;
    if (!(isfinite(config->track_gain) && config->track_gain >= 0.0 && config->track_gain <= 1.0))
        return RLGD_ERR_RANGE;
    if (config->track_block < 1) return RLGD_ERR_RANGE;
    if (!(isfinite(config->track_limit) && config->track_limit >= 0.0)) return RLGD_ERR_RANGE;
    if (config->num_body_tones < 0 || config->num_body_tones > config->num_tones)
        return RLGD_ERR_RANGE;
    for (i = 0; i < config->num_tones; ++i) {
        const double m = config->tone_mult[i];
        if (!(isfinite(m) && m >= 0.0)) return RLGD_ERR_RANGE;
        if (m == 0.0 && !in_open_band(config->tone_omega[i])) return RLGD_ERR_RANGE;
        if (i >= config->num_tones - config->num_body_tones && m != 0.0) return RLGD_ERR_RANGE;
    }
    if (num_gains != rlgd_iqkf_num_states(config)) return RLGD_ERR_RANGE;
    for (i = 0; i < num_gains; ++i)
        if (!isfinite(gain[i]) || !(fabs(gain[i]) * RLGD_COUNT_SPAN <= RLGD_REAL_MAX / 16))
            return RLGD_ERR_RANGE;
    kf->config = *config;
    kf->n = num_gains;
    kf->itone = config->body_order + 4;
    for (i = 0; i < RLGD_IQ_PADDED_STATES; ++i) kf->gain[i] = (rlgd_real)(i < num_gains ? gain[i] : 0.0);
    kf->n_padded = (num_gains + 3) / 4 * 4;
    kf->agile_on = 0;
    kf->onset2 = kf->prov2 = kf->prov_gain = 0;
    kf->omega_start = (rlgd_real)config->omega;
    kf->track_limit = (rlgd_real)config->track_limit;
    kf->track_gain = (rlgd_real)config->track_gain;
    for (i = 0; i < RLGD_IQ_MAX_TONES; ++i) {
        kf->tone_mult[i] = (rlgd_real)(i < config->num_tones ? config->tone_mult[i] : 0.0);
        kf->tone_omega[i] = (rlgd_real)(i < config->num_tones ? config->tone_omega[i] : 0.0);
    }
    rlgd_iqkf_reset(kf);
    return RLGD_OK;
}

/* Whether H (the angle, the phasor's in-phase part and each tone's) reads state i: the setters'
 * sums of H P H' (the step's own cov_ph walks the same states directly). */
static int observed(const rlgd_iqkf *kf, int i)
{
    return i == 0 || i == kf->config.body_order || (i >= kf->itone && (i - kf->itone) % 2 == 0);
}

/* Whether the zero-lag output (the angle) reads state i: the body's angle and each body tone's
 * in-phase part. */
static int in_output(const rlgd_iqkf *kf, int i)
{
    const int first = kf->itone + 2 * (kf->config.num_tones - kf->config.num_body_tones);
    return i == 0 || (i >= first && (i - first) % 2 == 0);
}

void rlgd_iqkf_agility_off(rlgd_iqkf *kf)
{
    kf->agile = 0;
    kf->agile_len = 0;
    kf->onset2 = kf->prov2 = kf->prov_gain = 0; /* rlgd_iqkf_set_agility_onset after this */
    kf->hold2 = 0;                               /* ... rlgd_iqkf_set_agility_hold */
    kf->refit_ratio = 0;                         /* ... rlgd_iqkf_set_agility_refit */
    kf->quiet_spike2 = 0;                        /* ... rlgd_iqkf_set_agility_quiet_spike */
    kf->refit_after = 1;
    kf->ew2 = kf->eqw2 = 0;
    kf->holding = 0;
    kf->episode_len = 0;                         /* ... and rlgd_iqkf_set_agility_dither */
    kf->prev_ok = 0;
    kf->agile_on = 0;
}

rlgd_status rlgd_iqkf_set_agility(rlgd_iqkf *kf, int enable, const double *p_quiet, int num_p,
                                  const double *q, const double *inflate,
                                  const double *manoeuvre, int n, double r,
                                  double sigma, double tol, int max_len, int holdoff,
                                  int max_triggers, double twin_sigma, int window,
                                  double spike_sigma)
{
    int i, j, h;
    double s, kmax = 0.0;
    if (kf == 0) return RLGD_ERR_NULL;
    rlgd_iqkf_agility_off(kf);
    if (!enable) return RLGD_OK;
    if (p_quiet == 0 || q == 0 || inflate == 0) return RLGD_ERR_NULL;
    if (n != kf->n || num_p != n * n) return RLGD_ERR_RANGE;
    if (!(isfinite(r) && r > 0.0 && isfinite(sigma) && sigma > 0.0 && isfinite(tol) && tol >= 0.0))
        return RLGD_ERR_RANGE;
    if (max_len < 1 || holdoff < 0 || max_triggers < 1) return RLGD_ERR_RANGE;
    if (!(twin_sigma >= 0.0)) return RLGD_ERR_RANGE;
    if (window < 1 || window > RLGD_IQ_MAX_WINDOW) return RLGD_ERR_RANGE;
    if (!(spike_sigma > 0.0)) return RLGD_ERR_RANGE; /* +inf: the window's test alone */
    for (i = 0; i < n; ++i) {
        if (!(isfinite(q[i]) && q[i] >= 0.0 && isfinite(inflate[i]) && inflate[i] >= 0.0))
            return RLGD_ERR_RANGE;
        if (manoeuvre && !(isfinite(manoeuvre[i]) && manoeuvre[i] >= 0.0)) return RLGD_ERR_RANGE;
        if (!(p_quiet[i * n + i] > 0.0)) return RLGD_ERR_RANGE; /* a covariance: positive diagonal */
        for (j = 0; j < n; ++j)
            if (!isfinite(p_quiet[i * n + j]) || p_quiet[i * n + j] != p_quiet[j * n + i])
                return RLGD_ERR_RANGE;
    }
    /* S = H P H' + r, H = 1 at the angle, the phasor's in-phase part and each tone's */
    s = r;
    for (i = 0; i < n; ++i) {
        if (!observed(kf, i)) continue;
        for (h = 0; h < n; ++h)
            if (observed(kf, h)) s += p_quiet[i * n + h];
    }
    for (i = 0; i < n; ++i) {
        kf->q[i] = (rlgd_real)q[i];
        kf->inflate[i] = (rlgd_real)inflate[i];
        kf->manoeuvre[i] = (rlgd_real)(manoeuvre ? manoeuvre[i] : 0.0);
        for (j = 0; j < n; ++j) kf->p_quiet[i * n + j] = (rlgd_real)p_quiet[i * n + j];
        if (fabs((double)kf->gain[i]) > kmax) kmax = fabs((double)kf->gain[i]);
    }
    kf->r = (rlgd_real)r;
    kf->s_quiet = (rlgd_real)s;
    kf->sigma2 = (rlgd_real)(sigma * sigma);
    kf->gain_tol = (rlgd_real)(tol * kmax);
    kf->agile_max = max_len;
    kf->agile_holdoff = holdoff;
    kf->agile_max_triggers = max_triggers;
    kf->twin_limit2 = (rlgd_real)(twin_sigma * twin_sigma * s);
    kf->window = window;
    kf->spike2 = (rlgd_real)(spike_sigma * spike_sigma);
    kf->wpos = 0;
    kf->esum = 0;
    for (i = 0; i < RLGD_IQ_MAX_WINDOW; ++i) kf->ebuf[i] = 0;
    kf->agile_on = 1;
    kf->arm_in = holdoff;
    return RLGD_OK;
}

/* cos and sin of the fundamental's and every tone's rotation per sample, for dither frequency w. */
static void set_rotations(rlgd_iqkf *kf, rlgd_real w)
{
    int h;
    kf->omega = w;
    kf->rot[0][0] = RLGD_COS(w);
    kf->rot[0][1] = RLGD_SIN(w);
    for (h = 0; h < kf->config.num_tones; ++h) {
        const rlgd_real m = kf->tone_mult[h];
        const rlgd_real wh = m > 0 ? m * w : kf->tone_omega[h];
        kf->rot[1 + h][0] = RLGD_COS(wh);
        kf->rot[1 + h][1] = RLGD_SIN(wh);
    }
}

void rlgd_iqkf_reset(rlgd_iqkf *kf)
{
    int i;
    for (i = 0; i < RLGD_IQ_PADDED_STATES; ++i) kf->x[i] = 0;
    kf->count = 0;
    kf->agile = 0;
    kf->agile_len = 0;
    kf->agile_events = 0;
    kf->agile_samples = 0;
    kf->arm_in = kf->agile_on ? kf->agile_holdoff : 0;
    kf->agile_triggers = 0;
    kf->agile_aborts = 0;
    kf->no_shock_aborts = 0;
    kf->ew2 = kf->eqw2 = 0;
    kf->onset_rate = kf->peak_away = 0;
    kf->wpos = 0;
    kf->esum = 0;
    for (i = 0; i < RLGD_IQ_MAX_WINDOW; ++i) kf->ebuf[i] = 0;
    kf->recoveries = 0;
    kf->prev_ok = 0;
    kf->prev_agile = 0;
    kf->holding = 0;
    kf->e_prev = kf->s_prev = 0;
    kf->drift_step = 0;
    set_rotations(kf, kf->omega_start);
}

rlgd_status rlgd_iqkf_set_agility_hold(rlgd_iqkf *kf, double hold_sigma)
{
    if (kf == 0) return RLGD_ERR_NULL;
    if (!(isfinite(hold_sigma) && hold_sigma >= 0.0)) return RLGD_ERR_RANGE;
    if (hold_sigma > 0.0 && !kf->agile_on) return RLGD_ERR_RANGE; /* nothing to hold */
    kf->hold2 = (rlgd_real)(hold_sigma * hold_sigma);
    kf->holding = 0;
    return RLGD_OK;
}

rlgd_status rlgd_iqkf_set_agility_refit(rlgd_iqkf *kf, double ratio, int after_triggers)
{
    if (kf == 0) return RLGD_ERR_NULL;
    if (!(isfinite(ratio) && (ratio == 0.0 || ratio >= 1.0))) return RLGD_ERR_RANGE;
    if (after_triggers < 1) return RLGD_ERR_RANGE;
    if (ratio > 0.0 && !kf->agile_on) return RLGD_ERR_RANGE; /* nothing to refit */
    kf->refit_ratio = (rlgd_real)ratio;
    kf->refit_after = after_triggers;
    return RLGD_OK;
}

rlgd_status rlgd_iqkf_set_agility_quiet_spike(rlgd_iqkf *kf, double spike_sigma)
{
    if (kf == 0) return RLGD_ERR_NULL;
    if (!(isfinite(spike_sigma) && spike_sigma >= 0.0)) return RLGD_ERR_RANGE;
    if (spike_sigma > 0.0 && !kf->agile_on) return RLGD_ERR_RANGE; /* no episode to test in */
    kf->quiet_spike2 = (rlgd_real)(spike_sigma * spike_sigma);
    return RLGD_OK;
}

rlgd_status rlgd_iqkf_set_agility_onset(rlgd_iqkf *kf, double onset_sigma,
                                        double provisional_sigma)
{
    const int n = kf ? kf->n : 0;
    double hph = 0.0, ph0 = 0.0;
    int i, j;
    if (kf == 0) return RLGD_ERR_NULL;
    if (!(isfinite(onset_sigma) && onset_sigma >= 0.0)) return RLGD_ERR_RANGE;
    if (!(isfinite(provisional_sigma) && provisional_sigma >= 0.0)) return RLGD_ERR_RANGE;
    if (provisional_sigma > 0.0 && !kf->agile_on) return RLGD_ERR_RANGE; /* nothing to give it */
    kf->onset2 = (rlgd_real)(onset_sigma * onset_sigma);
    kf->prov2 = (rlgd_real)(provisional_sigma * provisional_sigma);
    kf->prov_gain = 0;
    kf->prev_ok = 0;
    if (kf->agile_on) { /* the output's gain of P_quiet + inflate (a trigger's), in double */
        double k_out = 0.0;
        for (i = 0; i < n; ++i) {
            double row = 0.0;
            if (!observed(kf, i)) continue;
            for (j = 0; j < n; ++j)
                if (observed(kf, j))
                    row += (double)kf->p_quiet[i * n + j] + (i == j ? (double)kf->inflate[i] : 0.0);
            hph += row;
        }
        for (i = 0; i < n; ++i) { /* the output's row: the angle, and the body tones' */
            if (!in_output(kf, i)) continue;
            k_out += (double)kf->gain[i];
            for (j = 0; j < n; ++j)
                if (observed(kf, j))
                    ph0 += (double)kf->p_quiet[i * n + j] + (j == i ? (double)kf->inflate[i] : 0.0);
        }
        kf->prov_gain = (rlgd_real)(ph0 / (hph + (double)kf->r) - k_out);
    }
    return RLGD_OK;
}

rlgd_status rlgd_iqkf_set_agility_dither(rlgd_iqkf *kf, const double *q_episode, int n, int len)
{
    int i;
    if (kf == 0) return RLGD_ERR_NULL;
    if (len < 0 || (len > 0 && !kf->agile_on)) return RLGD_ERR_RANGE;
    if (len > 0) {
        if (q_episode == 0) return RLGD_ERR_NULL;
        if (n != kf->n) return RLGD_ERR_RANGE;
        for (i = 0; i < n; ++i)
            if (!(isfinite(q_episode[i]) && q_episode[i] >= 0.0)) return RLGD_ERR_RANGE;
        for (i = 0; i < n; ++i) kf->q_episode[i] = (rlgd_real)q_episode[i];
    }
    kf->episode_len = len;
    return RLGD_OK;
}

/* v <- F v for a vector of n values `stride` apart (a column or a row of the covariance): the same
 * Taylor step and rotations as the state's prediction. */
static void apply_f(const rlgd_iqkf *kf, rlgd_real *v, int stride)
{
    const int nb = kf->config.body_order, n = kf->n;
    rlgd_real c, s, a, b;
    int i, h;
#define V(k) v[(k) * stride]
    if (nb == 4) {
        V(0) += V(1) + (rlgd_real)0.5 * V(2) + V(3) * (rlgd_real)(1.0 / 6.0);
        V(1) += V(2) + (rlgd_real)0.5 * V(3);
        V(2) += V(3);
    } else if (nb == 3) {
        V(0) += V(1) + (rlgd_real)0.5 * V(2);
        V(1) += V(2);
    } else {
        V(0) += V(1);
    }
    c = kf->rot[0][0];
    s = kf->rot[0][1];
    a = V(nb) + V(nb + 2);
    b = V(nb + 1) + V(nb + 3);
    V(nb) = c * a - s * b;
    V(nb + 1) = s * a + c * b;
    a = V(nb + 2);
    b = V(nb + 3);
    V(nb + 2) = c * a - s * b;
    V(nb + 3) = s * a + c * b;
    for (h = 0, i = kf->itone; i < n; ++h, i += 2) {
        c = kf->rot[1 + h][0];
        s = kf->rot[1 + h][1];
        a = V(i);
        b = V(i + 1);
        V(i) = c * a - s * b;
        V(i + 1) = s * a + c * b;
    }
#undef V
}

/* v <- F^-1 v (apply_f undone: the Taylor step backwards, each rotation transposed), for the
 * rewind. */
static void apply_finv(const rlgd_iqkf *kf, rlgd_real *v, int stride)
{
    const int nb = kf->config.body_order, n = kf->n;
    rlgd_real c, s, a, b;
    int i, h;
#define V(k) v[(k) * stride]
    if (nb == 4) { /* ascending: each line reads only higher, not yet changed, derivatives */
        V(0) += -V(1) + (rlgd_real)0.5 * V(2) - V(3) * (rlgd_real)(1.0 / 6.0);
        V(1) += -V(2) + (rlgd_real)0.5 * V(3);
        V(2) -= V(3);
    } else if (nb == 3) {
        V(0) += -V(1) + (rlgd_real)0.5 * V(2);
        V(1) -= V(2);
    } else {
        V(0) -= V(1);
    }
    c = kf->rot[0][0];
    s = kf->rot[0][1];
    a = V(nb + 2); /* p' = R^T p'(k+1) */
    b = V(nb + 3);
    V(nb + 2) = c * a + s * b;
    V(nb + 3) = -s * a + c * b;
    a = V(nb); /* p = R^T p(k+1) - p' */
    b = V(nb + 1);
    V(nb) = c * a + s * b - V(nb + 2);
    V(nb + 1) = -s * a + c * b - V(nb + 3);
    for (h = 0, i = kf->itone; i < n; ++h, i += 2) {
        c = kf->rot[1 + h][0];
        s = kf->rot[1 + h][1];
        a = V(i);
        b = V(i + 1);
        V(i) = c * a + s * b;
        V(i + 1) = -s * a + c * b;
    }
#undef V
}

/* ph = P H' (H: 1 at the angle, the phasor's in-phase part and each tone's); returns H P H'. */
static rlgd_real cov_ph(rlgd_iqkf *kf)
{
    const int nb = kf->config.body_order, n = kf->n;
    const rlgd_real *p = kf->p;
    rlgd_real hph = 0;
    int i, j;
    for (i = 0; i < n; ++i) {
        rlgd_real t = p[i * n] + p[i * n + nb];
        for (j = kf->itone; j < n; j += 2) t += p[i * n + j];
        kf->ph[i] = t;
    }
    hph = kf->ph[0] + kf->ph[nb];
    for (j = kf->itone; j < n; j += 2) hph += kf->ph[j];
    return hph;
}

/* The agile step's update: x += K e with K = P H' / S, P <- P - P H' H P / S; returns whether the
 * gain is back within tolerance of the fixed one. */
static int agile_update(rlgd_iqkf *kf, rlgd_real s, rlgd_real e)
{
    const int n = kf->n;
    rlgd_real *p = kf->p, *x = kf->x;
    const rlgd_real inv = (rlgd_real)1 / s;
    int i, j, near = 1;
    for (i = 0; i < n; ++i) {
        const rlgd_real k = kf->ph[i] * inv;
        const rlgd_real d = k - kf->gain[i];
        x[i] += k * e;
        if (d > kf->gain_tol || -d > kf->gain_tol) near = 0;
    }
    for (i = 0; i < n; ++i) { /* the upper triangle, mirrored: P stays exactly symmetric */
        const rlgd_real a = kf->ph[i] * inv;
        for (j = i; j < n; ++j) p[j * n + i] = p[i * n + j] -= a * kf->ph[j];
    }
    return near;
}

/* Whether the running gain (P H' / s, this sample's) moved by no more than gain_tol times
 * RLGD_IQ_SETTLED_FRACTION from the sample before's (ph_prev / s_prev, an agile sample's): the
 * covariance has settled. An episode also ends so: where the dither has drifted from the design's
 * frequency the covariance settles to the moved rotation's gain, not within gain_tol of K_q, and
 * the episode ran to agile_max (16384 samples after its last trigger) at the agile step's cost
 * (docs/zero_latency_estimator.md, section 3). */
static int gains_settled(const rlgd_iqkf *kf, rlgd_real s)
{
    const rlgd_real inv = (rlgd_real)1 / s, inv_prev = (rlgd_real)1 / kf->s_prev;
    const rlgd_real limit = kf->gain_tol * (rlgd_real)RLGD_IQ_SETTLED_FRACTION;
    int i;
    for (i = 0; i < kf->n; ++i) {
        const rlgd_real d = kf->ph[i] * inv - kf->ph_prev[i] * inv_prev;
        if (d > limit || -d > limit) return 0;
    }
    return 1;
}

/* The innovation the state x (kf->x, or the fixed-gain twin's xq) would leave against the newest
 * count (0 relative to itself): -(H x). */
static rlgd_real innovation_of(const rlgd_iqkf *kf, const rlgd_real *x)
{
    rlgd_real e = -(x[0] + x[kf->config.body_order]);
    int i;
    for (i = kf->itone; i < kf->n; i += 2) e -= x[i];
    return e;
}

/* The manoeuvre noise on state i's variance at a prediction that added `level` of it
 * (predict_episode_cov's return: 0 none, 1 the body's only, 2 all): one rule for the prediction
 * and for the rewind, which takes off exactly what the prediction added. */
static rlgd_real manoeuvre_at(const rlgd_iqkf *kf, int i, int level)
{
    return level == 2 || (level == 1 && i < kf->config.body_order) ? kf->manoeuvre[i] : 0;
}

/* Past a trigger's window, whether the manoeuvre noise is held (rlgd_iqkf_set_agility_hold): the
 * body still on an edge, an estimated derivative from the acceleration up beyond hold_sigma of its
 * manoeuvre noise; once none is, not again before the next trigger. */
static int hold_manoeuvre(rlgd_iqkf *kf)
{
    int b, on = 0;
    if (!kf->holding) return 0;
    for (b = 2; b < kf->config.body_order; ++b)
        on |= kf->manoeuvre[b] > 0 && kf->x[b] * kf->x[b] > kf->hold2 * kf->manoeuvre[b];
    kf->holding = on;
    return on;
}

/* An episode's covariance prediction, P <- F P F' + Q made symmetric again: Q the episode's
 * dither model (q_episode) for its first episode_len samples, else the quiet one, plus the
 * manoeuvre noise within a window of a trigger (and, the body's only, past it while held) while
 * the fixed-gain twin lags behind. The step and the rewind predict alike. Returns whether the
 * manoeuvre noise was added (2: all of it, 1: the body's only); *episode_q (when not null) says
 * whether the episode's Q was. */
static int predict_episode_cov(rlgd_iqkf *kf, int *episode_q)
{
    const int n = kf->n;
    rlgd_real *p = kf->p;
    const int in_window = kf->agile_len < kf->window;
    const int held = !in_window && hold_manoeuvre(kf);
    const int manoeuvring =
        (in_window || held) && kf->eq2 > kf->twin_limit2 * (rlgd_real)kf->eq_count;
    const int use_episode_q = kf->agile_len < kf->episode_len;
    const rlgd_real *q = use_episode_q ? kf->q_episode : kf->q;
    /* the manoeuvre noise beyond the body's (a tuned design's envelope rate) only in the window
     * of the episode's first trigger: where a drive jump met the onset; at later triggers (a fall
     * edge) it let the edge's end into the envelope */
    const int level = !manoeuvring ? 0 : (kf->agile_triggers > 1 || !in_window) ? 1 : 2;
    int i, j;
    for (i = 0; i < n; ++i) apply_f(kf, p + i, n);     /* P <- F P */
    for (i = 0; i < n; ++i) apply_f(kf, p + i * n, 1); /* P <- P F' */
    for (i = 0; i < n; ++i) {                          /* symmetric again, + Q */
        for (j = i + 1; j < n; ++j)
            p[j * n + i] = p[i * n + j] = (rlgd_real)0.5 * (p[i * n + j] + p[j * n + i]);
        p[i * n + i] += q[i] + manoeuvre_at(kf, i, level);
    }
    if (episode_q) *episode_q = use_episode_q;
    return level;
}

/* The rewind at a trigger: x and p hold this sample's prior (p not yet inflated; when the episode
 * starts here, p = P_quiet), `manoeuvred` what this sample's prediction added of the manoeuvre
 * noise. The sample before is recovered (its posterior backwards through F, its prior from the
 * stored gain), re-done with the inflation, and predicted to this sample again: x and p are then
 * this sample's prior as if the trigger had fired one sample earlier. Returns the new innovation. */
static rlgd_real rewind_one(rlgd_iqkf *kf, rlgd_real dz, int manoeuvred, int episode_q, int first)
{
    const int n = kf->n;
    rlgd_real *p = kf->p, *x = kf->x, s;
    int i, j;
    /* the state: x_post(k-1) = F^-1 x_prior(k) + dz (the re-origin), minus the gain times e */
    apply_finv(kf, x, 1);
    x[0] += dz;
    if (kf->prev_agile) {
        const rlgd_real inv = (rlgd_real)1 / kf->s_prev;
        for (i = 0; i < n; ++i) x[i] -= kf->ph_prev[i] * inv * kf->e_prev;
    } else {
        for (i = 0; i < n; ++i) x[i] -= kf->gain[i] * kf->e_prev;
    }
    /* the covariance: P_quiet before an episode; in one, P_post(k-1) = F^-1 (P - Q) F^-T, and the
     * prior P_post + ph ph' / S */
    if (!first && kf->prev_agile) {
        for (i = 0; i < n; ++i)
            p[i * n + i] -= (episode_q ? kf->q_episode[i] : kf->q[i]) +
                            manoeuvre_at(kf, i, manoeuvred);
        for (i = 0; i < n; ++i) apply_finv(kf, p + i, n);
        for (i = 0; i < n; ++i) apply_finv(kf, p + i * n, 1);
        for (i = 0; i < n; ++i) {
            const rlgd_real a = kf->ph_prev[i] / kf->s_prev;
            for (j = i; j < n; ++j)
                p[j * n + i] = p[i * n + j] =
                    (rlgd_real)0.5 * (p[i * n + j] + p[j * n + i]) + a * kf->ph_prev[j];
        }
    } else {
        for (i = 0; i < n * n; ++i) p[i] = kf->p_quiet[i];
    }
    /* re-done with the inflation, as a trigger there would have */
    for (i = 0; i < n; ++i) p[i * n + i] += kf->inflate[i];
    s = cov_ph(kf) + kf->r;
    (void)agile_update(kf, s, kf->e_prev);
    ++kf->agile_len;
    /* and predicted to this sample: x <- F (x - dz), P <- F P F' + Q (+ the manoeuvre noise as the
     * step's own rule: a window after the trigger while the twin lags) */
    x[0] -= dz;
    apply_f(kf, x, 1);
    (void)predict_episode_cov(kf, 0);
    return innovation_of(kf, x);
}

/* An abandoned episode (the twin_sigma test, or the refit): the fixed-gain twin's state back,
 * the episode over and counted, agility armed again `arm_in` samples on. */
static void abandon_episode(rlgd_iqkf *kf, int arm_in)
{
    int i;
    for (i = 0; i < kf->n; ++i) kf->x[i] = kf->xq[i];
    kf->agile = 0;
    kf->prev_ok = 0;
    ++kf->agile_aborts;
    kf->arm_in = arm_in;
}

/* The frequency tracker: the envelope rate p' holds the phase slope of the dither against the
 * model's rotation, Im(conj(p) p') / |p|^2 rad/sample; a share of it moves omega, and the same share
 * is taken out of p' (so that the slope is not counted twice). That move changes no prediction
 * (R(w + s)(p + p' - i s p) = R(w)(p + p') to first order), so alone it leaves the filter's
 * (p, p') loop as it is: a loop that follows a constant frequency offset but lags a frequency ramp
 * (a drifting dither) by a constant phase, 1.3 mrad (0.63 pulse of 500) at 0.5 Hz/s with the stiff
 * dither model. So the tracker also learns omega's drift per update (drift_step += b step) and
 * moves omega on by it at every update: a prediction that turns with the ramp. b is a quarter of
 * the gain (with the step's own gain a critically damped second-order loop: both roots at
 * 1 - gain/2, the filter's response taken as immediate), and no more than track_block over
 * RLGD_IQ_DRIFT_SAMPLES (learning no faster than that many samples), so that the filter's own
 * (p, p') response (some 80 samples for the stiff dither model) is immediate beside it: a gain of
 * 0.5 every 4 samples learnt in 32 samples and diverged (docs/zero_latency_estimator.md, 3). */
static void track(rlgd_iqkf *kf)
{
    const int nb = kf->config.body_order;
    rlgd_real *x = kf->x;
    const rlgd_real pI = x[nb], pQ = x[nb + 1];
    const rlgd_real dI = x[nb + 2], dQ = x[nb + 3];
    const rlgd_real mag2 = pI * pI + pQ * pQ;
    const rlgd_real lo = kf->omega_start - kf->track_limit, hi = kf->omega_start + kf->track_limit;
    /* the drift's learning per update: a quarter of the gain, at most block / DRIFT_SAMPLES */
    const rlgd_real quarter = RLGD_R(0.25) * kf->track_gain;
    const rlgd_real slowest = (rlgd_real)kf->config.track_block / (rlgd_real)RLGD_IQ_DRIFT_SAMPLES;
    rlgd_real step, w, ahead;
    if (!(mag2 > RLGD_R(1e-6))) return; /* no dither to lock to */
    step = kf->track_gain * (pI * dQ - pQ * dI) / mag2;
    w = kf->omega + step;
    if (w > hi) w = hi;
    if (w < lo) w = lo;
    if (!in_open_band_r(w)) return;
    step = w - kf->omega; /* the step taken, after rounding: the rest stays in p' */
    x[nb + 2] = dI + step * pQ;
    x[nb + 3] = dQ - step * pI;
    kf->drift_step += (quarter < slowest ? quarter : slowest) * step;
    ahead = w + kf->drift_step;
    if (ahead > hi || ahead < lo || !in_open_band_r(ahead))
        kf->drift_step = 0; /* at the tracking range's edge: no drift learned beyond it */
    else
        w = ahead;
    set_rotations(kf, w);
}

/* The per-sample step's turn of the tracker: every track_block samples (agile or not). */
static void track_when_due(rlgd_iqkf *kf)
{
    if (kf->track_gain > 0 && ++kf->count >= kf->config.track_block) {
        kf->count = 0;
        track(kf);
    }
}

/* RLGD_SPECIALISE: always inlined, so that its sizes are the caller's constants (the size
 * heuristics would otherwise keep one generic copy, a call with loops, for many callers).
 * RLGD_UNLIKELY: the rare branch (without it the compiler may take the calls there for frequent
 * and keep the state in memory around them: no register survives a call). */
#if defined(__GNUC__) || defined(__clang__)
#define RLGD_SPECIALISE static inline __attribute__((always_inline))
#define RLGD_UNLIKELY(c) __builtin_expect(!!(c), 0)
#else
#define RLGD_SPECIALISE static inline
#define RLGD_UNLIKELY(c) (c)
#endif

/* The prediction x <- F x after re-origining the angle to the new count (dz), and the innovation
 * it leaves, e = Z(k) - Z(k) - H x = -H x. One function for the per-sample step and the block form
 * (the same operations in the same order: the same bits); the block form calls it with constant
 * nb and nt, so that the compiler unrolls it and keeps the state in registers. */
RLGD_SPECIALISE rlgd_real predict(rlgd_real *x, const rlgd_real (*rot)[2], int nb, int nt,
                                rlgd_real dz)
{
    rlgd_real c, s, a, b, e;
    int h;
    /* Re-origin the angle to the new count, then predict the body: theta_i += sum_{j>i} theta_j/(j-i)!
     * (ascending i reads only not-yet-updated higher derivatives). */
    x[0] -= dz;
    if (nb == 4) {
        x[0] += x[1] + RLGD_R(0.5) * x[2] + x[3] * (RLGD_R(1.0) / RLGD_R(6.0));
        x[1] += x[2] + RLGD_R(0.5) * x[3];
        x[2] += x[3];
    } else if (nb == 3) {
        x[0] += x[1] + RLGD_R(0.5) * x[2];
        x[1] += x[2];
    } else {
        x[0] += x[1];
    }
    /* The dither: p <- R (p + p'), p' <- R p'. */
    c = rot[0][0];
    s = rot[0][1];
    a = x[nb] + x[nb + 2];
    b = x[nb + 1] + x[nb + 3];
    x[nb] = c * a - s * b;
    x[nb + 1] = s * a + c * b;
    a = x[nb + 2];
    b = x[nb + 3];
    x[nb + 2] = c * a - s * b;
    x[nb + 3] = s * a + c * b;
    /* The tones. */
    e = -(x[0] + x[nb]);
    for (h = 0; h < nt; ++h) {
        rlgd_real *t = &x[nb + 4 + 2 * h];
        c = rot[1 + h][0];
        s = rot[1 + h][1];
        a = t[0];
        b = t[1];
        t[0] = c * a - s * b;
        t[1] = s * a + c * b;
        e -= t[0];
    }
    return e;
}

/* The fixed-gain update with the measurement Z(k) - Z(k) = 0, four states at a time (the gains
 * past n are 0 and the states past n never read, so the padding changes nothing): the compiler
 * vectorises a loop whose length it can split into fours. */
RLGD_SPECIALISE void update(rlgd_real *x, const rlgd_real *K, int n_padded, rlgd_real e)
{
    int i;
    for (i = 0; i < n_padded; i += 4) {
        x[i] += K[i] * e;
        x[i + 1] += K[i + 1] * e;
        x[i + 2] += K[i + 2] * e;
        x[i + 3] += K[i + 3] * e;
    }
}

/* update()'s length for 10 or 12 states: in the float build with AVX2 clones (rlgd_types.h) 16
 * where the arrays hold it (the gains past n are 0), two whole vectors of eight floats; 12 would
 * leave four to scalar code, which cost more than the vector work (three vectors of four doubles in
 * the double build). Without SIMD (a Cortex-M4F) 16 would only add four multiply-adds. */
#if defined(RLGD_USE_FLOAT) && defined(RLGD_HAS_X86_CLONES) && RLGD_IQ_PADDED_STATES >= 16
#define UPDATE_12 16
#else
#define UPDATE_12 12
#endif

/* The dither estimate of state x: the phasor's in-phase part plus the first nt tones'
 * (rlgd_iqkf_dither; nt: the tones that are dither, num_tones - num_body_tones). */
RLGD_SPECIALISE rlgd_real dither_of(const rlgd_real *x, int nb, int nt)
{
    rlgd_real d = x[nb];
    int h;
    for (h = 0; h < nt; ++h) d += x[nb + 4 + 2 * h];
    return d;
}

/* The zero-lag output of state x: the angle, plus the body tones' in-phase parts (the tones from
 * nd, the dither's, to nt). */
RLGD_SPECIALISE rlgd_real angle_of(const rlgd_real *x, int nb, int nd, int nt)
{
    rlgd_real a = x[0];
    int h;
    for (h = nd; h < nt; ++h) a += x[nb + 4 + 2 * h];
    return a;
}

/* The state blew up (or is NaN): the angle or the dither beyond RLGD_DITHER_LIMIT. */
static inline int blown_up(const rlgd_real *x, rlgd_real dither)
{
    return !(RLGD_FABS(x[0]) <= (rlgd_real)RLGD_DITHER_LIMIT) ||
           !(RLGD_FABS(dither) <= (rlgd_real)RLGD_DITHER_LIMIT) || !isfinite(x[1]);
}

/* After a blow-up: start again from here, the recovery counted. */
static void recover(rlgd_iqkf *kf)
{
    const int64_t m = kf->recoveries;
    rlgd_iqkf_reset(kf);
    kf->recoveries = m + 1;
}

/* The shapes of design rlgdemod makes, each (NT tones, the last NBT of them the body's) with a
 * jerk body: DO(NT, NBT) for every one, for the code that runs each with constant sizes
 * (unrolled, in registers). The tones: the dither's odd harmonics below fs/2 (2 at 343 Hz and
 * 4 kHz, 1 at 560 Hz), a coupled gyro's dither, and up to 2 vibration modes (the body's) after
 * them. Each shape is a copy of the step: any other runs the same code on run-time sizes, the
 * same numbers, slower. Firmware that runs one design may list only its shape (e.g.
 * -DRLGD_IQ_SHAPES(DO)=DO(2,0), the 343 Hz default; rlgdemod export-c writes the exported
 * designs' into <name>_capacity.h), for less code (docs/firmware.md). SHAPE numbers them,
 * shape_of gives a filter's (-1: not listed). */
#ifndef RLGD_IQ_SHAPES /* those the capacity holds (RLGD_IQ_MAX_TONES) */
#if RLGD_IQ_MAX_TONES >= 4
#define RLGD_IQ_SHAPES(DO)                                                                         \
    DO(0, 0) DO(1, 0) DO(2, 0) DO(3, 0) DO(4, 0) DO(2, 1) DO(3, 1) DO(4, 1) DO(3, 2) DO(4, 2)
#elif RLGD_IQ_MAX_TONES == 3
#define RLGD_IQ_SHAPES(DO) DO(0, 0) DO(1, 0) DO(2, 0) DO(3, 0) DO(2, 1) DO(3, 1) DO(3, 2)
#elif RLGD_IQ_MAX_TONES == 2
#define RLGD_IQ_SHAPES(DO) DO(0, 0) DO(1, 0) DO(2, 0) DO(2, 1)
#elif RLGD_IQ_MAX_TONES == 1
#define RLGD_IQ_SHAPES(DO) DO(0, 0) DO(1, 0)
#else
#define RLGD_IQ_SHAPES(DO) DO(0, 0)
#endif
#endif
#define SHAPE(NT, NBT) (8 * (NT) + (NBT)) /* one to one: NBT <= NT <= 4 < 8 */

static inline int shape_of(const rlgd_iqkf *kf)
{
    const int nt = kf->config.num_tones;
    return kf->config.body_order == 4 && nt <= 4 ? SHAPE(nt, kf->config.num_body_tones) : -1;
}

/* The dither estimate of the filter's state (rlgd_iqkf_dither), with constant sizes. */
static inline rlgd_real dither_now(const rlgd_iqkf *kf)
{
    const int nb = kf->config.body_order, nt = kf->config.num_tones;
    switch (shape_of(kf)) {
#define RLGD_IQ_DITHER(NT, NBT)                                                                    \
    case SHAPE(NT, NBT): return dither_of(kf->x, 4, (NT) - (NBT));
        RLGD_IQ_SHAPES(RLGD_IQ_DITHER)
#undef RLGD_IQ_DITHER
    default: return dither_of(kf->x, nb, nt - kf->config.num_body_tones);
    }
}

/* rlgd_iqkf_step's body, inlined into rlgd_iqpipe_step too (no call per sample there); the
 * dither estimate after the step in *dither (rlgd_iqkf_dither's, without its second pass). */
#if defined(__GNUC__) || defined(__clang__)
__attribute__((always_inline))
#endif
static inline rlgd_real iqkf_step(rlgd_iqkf *kf, rlgd_real dz, rlgd_real *dither)
{
    rlgd_real *x = kf->x;
    const rlgd_real *K = kf->gain;
    const int nb = kf->config.body_order, n = kf->n;
    const rlgd_real(*rot)[2] = (const rlgd_real(*)[2])kf->rot;
    const int nt = kf->config.num_tones;
    const int nd = nt - kf->config.num_body_tones; /* the tones that are dither */
    const int shape = shape_of(kf);
    rlgd_real e, d, zl, provisional = 0; /* a provisional output's correction */
    int i;

    /* the designs rlgdemod makes (a jerk body, 0 to 4 tones) with constant sizes: unrolled */
    switch (shape) {
#define RLGD_IQ_PREDICT(NT, NBT) case SHAPE(NT, NBT): e = predict(x, rot, 4, NT, dz); break;
        RLGD_IQ_SHAPES(RLGD_IQ_PREDICT)
#undef RLGD_IQ_PREDICT
    default: e = predict(x, rot, nb, nt, dz); break;
    }
    if (kf->agile_on) {
        /* Agility: the innovation against the variance the filter predicts for it. */
        rlgd_real sv = kf->s_quiet;
        int manoeuvred = 0; /* this sample's prediction added the manoeuvre noise */
        int episode_q = 0;  /* ... and used the episode's process noise (q_episode) */
        int armed;          /* the trigger is tested at this sample */
        rlgd_real spike2;   /* the one-sample test's threshold, in variances */
        int quiet_part = 0; /* an episode's quiet part: its own spike (set_agility_quiet_spike) */
        if (kf->agile) {
            rlgd_real *xq = kf->xq, eq;
            /* the manoeuvre noise within a window of a trigger while the body really moves (the
             * fixed-gain filter beside left behind: what the twin test of an abandoned episode
             * asks, below) */
            manoeuvred = predict_episode_cov(kf, &episode_q);
            if (kf->quiet_spike2 > 0) {
                /* the quiet part: past the window and the hold, the body still away from its
                 * rate at the onset by half the most it went (a shock's hold, not its aftermath) */
                const rlgd_real away = RLGD_FABS(x[1] - kf->onset_rate);
                if (away > kf->peak_away) kf->peak_away = away;
                quiet_part =
                    kf->agile_len >= kf->window && !kf->holding && 2 * away > kf->peak_away;
            }
            sv = cov_ph(kf) + kf->r;
            /* the fixed-gain filter beside it */
            xq[0] -= dz;
            apply_f(kf, xq, 1);
            eq = innovation_of(kf, xq);
            for (i = 0; i < n; ++i) xq[i] += K[i] * eq;
            kf->eq2 += eq * eq;
            ++kf->eq_count;
            kf->eqw2 += eq * eq; /* since the last trigger: the refit's test */
            kf->ew2 += e * e;
        }
        /* the innovations' sum over the window (summed afresh once a window: no drift) */
        kf->esum += e - kf->ebuf[kf->wpos];
        kf->ebuf[kf->wpos] = e;
        if (++kf->wpos >= kf->window) {
            kf->wpos = 0;
            kf->esum = 0;
            for (i = 0; i < kf->window; ++i) kf->esum += kf->ebuf[i];
        }
        armed = kf->arm_in == 0;
        /* an episode's quiet part (past the window and the hold: the body's jerk frozen) has its
         * own spike (rlgd_iqkf_set_agility_quiet_spike) */
        spike2 = quiet_part ? kf->quiet_spike2 : kf->spike2;
        if (kf->arm_in > 0) {
            --kf->arm_in;
        } else if (kf->esum * kf->esum > kf->sigma2 * (rlgd_real)kf->window * sv ||
                   e * e > spike2 * sv) {
            /* the sample before already beyond onset_sigma: a shock's first sample, re-done */
            const int rewind = kf->prev_ok && kf->onset2 > 0 &&
                               kf->e_prev * kf->e_prev > kf->onset2 * kf->s_prev;
            const int first = !kf->agile;
            if (first) {
                kf->onset_rate = x[1];
                kf->peak_away = 0;
                for (i = 0; i < n * n; ++i) kf->p[i] = kf->p_quiet[i];
                for (i = 0; i < n; ++i) kf->xq[i] = x[i] + K[i] * e; /* its update of this sample */
                kf->agile = 1;
                kf->agile_triggers = 0;
                kf->eq2 = 0;
                kf->eq_count = 0;
                ++kf->agile_events;
            }
            kf->agile_len = 0;
            kf->holding = kf->hold2 > 0;
            /* the window restarts: only what the filter does after this trigger counts next */
            for (i = 0; i < kf->window; ++i) kf->ebuf[i] = 0;
            kf->esum = 0;
            if (!first && kf->refit_ratio > 0 && kf->agile_triggers >= kf->refit_after &&
                kf->ew2 > kf->refit_ratio * kf->eqw2) {
                /* the episode explains the samples since its last trigger worse than the twin:
                 * its trigger is its own doing; the twin's state back, armed a window later */
                abandon_episode(kf, kf->window);
                *dither = dither_now(kf);
                return angle_of(x, nb, nd, nt);
            }
            kf->ew2 = kf->eqw2 = 0;
            if (++kf->agile_triggers > kf->agile_max_triggers &&
                kf->eq2 <= kf->twin_limit2 * (rlgd_real)kf->eq_count) {
                /* no shock: the fixed-gain filter beside explains the data (a body that moved would
                 * leave it far behind): its state back, agility waits as after a reset, twice as
                 * long after each such episode */
                ++kf->no_shock_aborts;
                abandon_episode(kf, kf->agile_holdoff
                                        << (kf->no_shock_aborts < 6 ? kf->no_shock_aborts : 6));
                *dither = dither_now(kf);
                return angle_of(x, nb, nd, nt);
            }
            if (kf->agile_triggers > kf->agile_max_triggers) { /* real motion: count afresh */
                kf->agile_triggers = 1;
                kf->eq2 = 0;
                kf->eq_count = 0;
            }
            if (rewind) {
                e = rewind_one(kf, dz, manoeuvred, episode_q, first);
            } else {
                for (i = 0; i < n; ++i) kf->p[i * n + i] += kf->inflate[i];
            }
            sv = cov_ph(kf) + kf->r;
        }
        if (kf->agile) {
            int end, settled;
            ++kf->agile_samples;
            settled = kf->prev_agile && gains_settled(kf, sv); /* against the sample before's */
            /* what a rewind at the next sample needs: this innovation, its variance, P H' */
            kf->e_prev = e;
            kf->s_prev = sv;
            for (i = 0; i < n; ++i) kf->ph_prev[i] = kf->ph[i];
            end = agile_update(kf, sv, e) || ++kf->agile_len >= kf->agile_max ||
                  (settled && kf->agile_len > kf->window);
            if (end) kf->agile = 0;
            kf->prev_agile = 1;
            kf->prev_ok = !end; /* the episode's last sample is not re-done from the quiet one's */
            /* the tracker runs while agile too: its step changes no prediction (so p' taking
             * part of a shock moves omega, not the output), and a drifting dither goes on
             * drifting (held, it outran the episode: docs/zero_latency_estimator.md, section 3) */
            track_when_due(kf);
            *dither = dither_now(kf);
            return angle_of(x, nb, nd, nt);
        }
        kf->e_prev = e;
        kf->s_prev = kf->s_quiet;
        kf->prev_agile = 0;
        kf->prev_ok = 1;
        /* beyond the provisional threshold, no trigger: the output a trigger would have given */
        if (armed && kf->prov2 > 0 && e * e > kf->prov2 * sv) provisional = kf->prov_gain * e;
    }
    /* the update, the dither estimate and the output, with constant sizes for the designs
     * rlgdemod makes (a jerk body, 0 to 4 tones, the last NBT of them the body's) */
    switch (shape) {
#define RLGD_IQ_UPDATE(NT, NBT)                                                                    \
    case SHAPE(NT, NBT):                                                                           \
        update(x, K, (NT) == 0 ? 8 : (NT) <= 2 ? UPDATE_12 : 16, e);                                \
        d = dither_of(x, 4, (NT) - (NBT));                                                         \
        zl = angle_of(x, 4, (NT) - (NBT), NT);                                                     \
        break;
        RLGD_IQ_SHAPES(RLGD_IQ_UPDATE)
#undef RLGD_IQ_UPDATE
    default:
        update(x, K, kf->n_padded, e);
        d = dither_of(x, nb, nd);
        zl = angle_of(x, nb, nd, nt);
        break;
    }
    if (blown_up(x, d)) {
        recover(kf);
        *dither = dither_now(kf);
        return 0;
    }
    *dither = d;

    track_when_due(kf); /* moves omega and p' only: d and zl stand */
    return zl + provisional;
}

/* iqkf_step's one copy outside rlgd_iqpipe_step (which inlines its own). */
RLGD_X86_CLONES rlgd_real rlgd_iqkf_step_dither(rlgd_iqkf *kf, rlgd_real dz, rlgd_real *dither)
{
    return iqkf_step(kf, dz, dither);
}

rlgd_real rlgd_iqkf_step(rlgd_iqkf *kf, rlgd_real dz)
{
    rlgd_real d;
    return rlgd_iqkf_step_dither(kf, dz, &d);
}

rlgd_real rlgd_iqkf_dither(const rlgd_iqkf *kf) { return dither_now(kf); }

/* rlgd_iqkf_process_counts for body order nb and nt tones, with the state, gains and rotations
 * in local copies (in registers when nb and nt are constants), written back at the end and around
 * the rare calls that work on the object (the frequency tracker, a recovery). */
static inline void run_counts(rlgd_iqkf *kf, const rlgd_count *z, int64_t n, rlgd_count *last,
                              int *started, double *zero_lag, double *stripped, double *phasor,
                              int nb, int nt)
{
    const int np = (nb + 4 + 2 * nt + 3) / 4 * 4; /* kf->n_padded */
    const int nd = nt - kf->config.num_body_tones; /* the tones that are dither */
    const int track_on = kf->track_gain > 0, block = kf->config.track_block;
    rlgd_real x[RLGD_IQ_PADDED_STATES], K[RLGD_IQ_PADDED_STATES], rot[1 + RLGD_IQ_MAX_TONES][2];
    rlgd_count prev = *last;
    int st = *started, count = kf->count, i;
    int64_t k;
    for (i = 0; i < np; ++i) {
        x[i] = kf->x[i];
        K[i] = kf->gain[i];
    }
    for (i = 0; i <= nt; ++i) rot[i][0] = kf->rot[i][0], rot[i][1] = kf->rot[i][1];
    for (k = 0; k < n; ++k) {
        const double origin = (double)z[k];
        const rlgd_real dz = st ? (rlgd_real)rlgd_count_diff(z[k], prev) : 0;
        rlgd_real e, d, zl;
        prev = z[k];
        st = 1;
        e = predict(x, (const rlgd_real(*)[2])rot, nb, nt, dz);
        update(x, K, np, e);
        d = dither_of(x, nb, nd);
        zl = angle_of(x, nb, nd, nt);
        if (blown_up(x, d) || (track_on && ++count >= block)) {
            /* rare: on the object, as rlgd_iqkf_step, then the copies again */
            for (i = 0; i < np; ++i) kf->x[i] = x[i];
            if (blown_up(x, d)) {
                recover(kf);
                zl = d = 0;
            } else {
                track(kf);
            }
            count = kf->count = 0;
            for (i = 0; i < np; ++i) x[i] = kf->x[i];
            for (i = 0; i <= nt; ++i) rot[i][0] = kf->rot[i][0], rot[i][1] = kf->rot[i][1];
        }
        if (zero_lag) zero_lag[k] = origin + (double)zl;
        if (stripped) stripped[k] = origin - (double)d;
        if (phasor) {
            phasor[2 * k] = (double)x[nb];
            phasor[2 * k + 1] = (double)x[nb + 1];
        }
    }
    for (i = 0; i < np; ++i) kf->x[i] = x[i];
    kf->count = count;
    *last = prev;
    *started = st;
}

/* The largest finite rlgd_real: |v| <= it is isfinite(v). */
#ifdef RLGD_USE_FLOAT
#define RLGD_REAL_LARGEST FLT_MAX
#else
#define RLGD_REAL_LARGEST DBL_MAX
#endif

/* u + i v <- (c + i s)(u + i v): predict()'s rotation, on two variables. */
static inline void rotate(rlgd_real *u, rlgd_real *v, rlgd_real c, rlgd_real s)
{
    const rlgd_real a = *u, b = *v;
    *u = c * a - s * b;
    *v = s * a + c * b;
}

/* run_counts for body order 4 and NT = 0 .. 4 tones, the last NBT of them the body's (vibration
 * modes: in the output, not in the dither), with every state in a variable of its own,
 * so that the state stays in registers from sample to sample (an array of them goes through memory
 * whatever the compiler's unrolling, and a 16-byte store read back as two 8-byte halves stalls):
 * predict(), update(), dither_of() and angle_of() written out, the same operations in the same
 * order (the C test checks the bits against rlgd_iqkf_step). Tone h's variables are indexed by constants only
 * (TONES below), which the compiler turns into registers too. */
RLGD_SPECIALISE void run_jerk(rlgd_iqkf *kf, const rlgd_count *z, int64_t n, rlgd_count *last,
                              int *started, double *zero_lag, double *stripped, double *phasor,
                              const int NT, const int NBT)
{
    const int track_on = kf->track_gain > 0, block = kf->config.track_block;
    const rlgd_real *K = kf->gain;
    const rlgd_real k0 = K[0], k1 = K[1], k2 = K[2], k3 = K[3], k4 = K[4], k5 = K[5], k6 = K[6],
                    k7 = K[7];
    rlgd_real kI[4] = {0, 0, 0, 0}, kQ[4] = {0, 0, 0, 0}, c[4] = {0, 0, 0, 0}, s[4] = {0, 0, 0, 0};
    rlgd_real tI[4] = {0, 0, 0, 0}, tQ[4] = {0, 0, 0, 0};
    rlgd_real x0, x1, x2, x3, pI, pQ, dI, dQ, c0, s0;
    rlgd_count prev = *last;
    int st = *started, count = kf->count;
    int64_t k;
#define TONES(DO) do { if (NT > 0) DO(0); if (NT > 1) DO(1); if (NT > 2) DO(2); if (NT > 3) DO(3); } while (0)
#define GAIN(h) (kI[h] = K[8 + 2 * (h)], kQ[h] = K[9 + 2 * (h)])
#define LOAD_TONE(h) (tI[h] = kf->x[8 + 2 * (h)], tQ[h] = kf->x[9 + 2 * (h)], \
                      c[h] = kf->rot[1 + (h)][0], s[h] = kf->rot[1 + (h)][1])
#define STORE_TONE(h) (kf->x[8 + 2 * (h)] = tI[h], kf->x[9 + 2 * (h)] = tQ[h])
#define LOAD() do { x0 = kf->x[0]; x1 = kf->x[1]; x2 = kf->x[2]; x3 = kf->x[3]; pI = kf->x[4];  \
                    pQ = kf->x[5]; dI = kf->x[6]; dQ = kf->x[7]; c0 = kf->rot[0][0];         \
                    s0 = kf->rot[0][1]; TONES(LOAD_TONE); } while (0)
#define STORE() do { kf->x[0] = x0; kf->x[1] = x1; kf->x[2] = x2; kf->x[3] = x3; kf->x[4] = pI; \
                     kf->x[5] = pQ; kf->x[6] = dI; kf->x[7] = dQ; TONES(STORE_TONE); } while (0)
#define PREDICT_TONE(h) (rotate(&tI[h], &tQ[h], c[h], s[h]), e -= tI[h])
#define UPDATE_TONE(h) (tI[h] += kI[h] * e, tQ[h] += kQ[h] * e)
#define DITHER_TONE(h) ((h) < NT - NBT ? (void)(d += tI[h]) : (void)0)
#define BODY_TONE(h) ((h) >= NT - NBT ? (void)(zl += tI[h]) : (void)0)
    TONES(GAIN);
    LOAD();
    for (k = 0; k < n; ++k) {
        const double origin = (double)z[k];
        const rlgd_real dz = st ? (rlgd_real)rlgd_count_diff(z[k], prev) : 0;
        rlgd_real e, d, zl, a, b;
        int sane;
        prev = z[k];
        st = 1;
        /* predict() */
        x0 -= dz;
        x0 += x1 + RLGD_R(0.5) * x2 + x3 * (RLGD_R(1.0) / RLGD_R(6.0));
        x1 += x2 + RLGD_R(0.5) * x3;
        x2 += x3;
        a = pI + dI;
        b = pQ + dQ;
        pI = c0 * a - s0 * b;
        pQ = s0 * a + c0 * b;
        rotate(&dI, &dQ, c0, s0);
        e = -(x0 + pI);
        TONES(PREDICT_TONE);
        /* update() */
        x0 += k0 * e;
        x1 += k1 * e;
        x2 += k2 * e;
        x3 += k3 * e;
        pI += k4 * e;
        pQ += k5 * e;
        dI += k6 * e;
        dQ += k7 * e;
        TONES(UPDATE_TONE);
        /* dither_of() and angle_of() (the last NBT tones the body's) */
        d = pI;
        TONES(DITHER_TONE);
        zl = x0;
        TONES(BODY_TONE);
        /* blown_up() and the tracker's turn, in one branch (& not &&: comparisons, no jumps) */
        sane = (RLGD_FABS(x0) <= (rlgd_real)RLGD_DITHER_LIMIT) &
               (RLGD_FABS(d) <= (rlgd_real)RLGD_DITHER_LIMIT) & (RLGD_FABS(x1) <= RLGD_REAL_LARGEST);
        if (RLGD_UNLIKELY((sane == 0) | (track_on & (++count >= block)))) {
            /* rare: on the object, as rlgd_iqkf_step, then back */
            STORE();
            if (!sane) {
                recover(kf);
                zl = d = 0;
            } else {
                track(kf);
            }
            count = kf->count = 0;
            LOAD();
        }
        if (zero_lag) zero_lag[k] = origin + (double)zl;
        if (stripped) stripped[k] = origin - (double)d;
        if (phasor) {
            phasor[2 * k] = (double)pI;
            phasor[2 * k + 1] = (double)pQ;
        }
    }
    STORE();
#undef TONES
#undef GAIN
#undef LOAD_TONE
#undef STORE_TONE
#undef LOAD
#undef STORE
#undef PREDICT_TONE
#undef UPDATE_TONE
#undef DITHER_TONE
#undef BODY_TONE
    kf->count = count;
    *last = prev;
    *started = st;
}

RLGD_X86_CLONES /* rlgd_types.h */
void rlgd_iqkf_process_counts(rlgd_iqkf *kf, const rlgd_count *z, int64_t n, rlgd_count *last,
                              int *started, double *zero_lag, double *stripped, double *phasor)
{
    const int nb = kf->config.body_order, nt = kf->config.num_tones;
    int64_t k;
    if (kf->agile_on) { /* the agile step's bookkeeping: the per-sample step */
        for (k = 0; k < n; ++k) {
            const double origin = (double)z[k];
            const rlgd_real dz = *started ? (rlgd_real)rlgd_count_diff(z[k], *last) : 0;
            rlgd_real d;
            const rlgd_real zl = rlgd_iqkf_step_dither(kf, dz, &d);
            *last = z[k];
            *started = 1;
            if (zero_lag) zero_lag[k] = origin + (double)zl;
            if (stripped) stripped[k] = origin - (double)d;
            if (phasor) {
                phasor[2 * k] = (double)kf->x[nb];
                phasor[2 * k + 1] = (double)kf->x[nb + 1];
            }
        }
        return;
    }
    /* the configurations rlgdemod designs (a jerk body; the 3rd and 5th harmonics, other gyros'
     * dither) specialised; any other with the same code on run-time sizes */
    switch (shape_of(kf)) {
#define RLGD_IQ_RUN(NT, NBT)                                                                       \
    case SHAPE(NT, NBT):                                                                           \
        run_jerk(kf, z, n, last, started, zero_lag, stripped, phasor, NT, NBT);                    \
        break;
        RLGD_IQ_SHAPES(RLGD_IQ_RUN)
#undef RLGD_IQ_RUN
    default: run_counts(kf, z, n, last, started, zero_lag, stripped, phasor, nb, nt); break;
    }
}

/* H F x for nb body states and nt tones (rlgd_iqkf_predict_dz), inlined with constant sizes. */
static inline rlgd_real predicted_dz(const rlgd_real *x, const rlgd_real (*rot)[2], int nb, int nt)
{
    rlgd_real z, c, s;
    int h;
    /* the body's Taylor step of the angle (relative to the last count), as rlgd_iqkf_step's */
    if (nb == 4)
        z = x[0] + x[1] + (rlgd_real)0.5 * x[2] + x[3] * (rlgd_real)(1.0 / 6.0);
    else if (nb == 3)
        z = x[0] + x[1] + (rlgd_real)0.5 * x[2];
    else
        z = x[0] + x[1];
    c = rot[0][0];
    s = rot[0][1];
    z += c * (x[nb] + x[nb + 2]) - s * (x[nb + 1] + x[nb + 3]); /* Re R (p + p') */
    for (h = 0; h < nt; ++h)
        z += rot[1 + h][0] * x[nb + 4 + 2 * h] - rot[1 + h][1] * x[nb + 5 + 2 * h];
    return z;
}

RLGD_X86_CLONES rlgd_real rlgd_iqkf_predict_dz(const rlgd_iqkf *kf)
{
    const rlgd_real *x = kf->x;
    const rlgd_real(*rot)[2] = (const rlgd_real(*)[2])kf->rot;
    const int nb = kf->config.body_order, nt = kf->config.num_tones;
    switch (nb == 4 ? nt : -1) {
    case 0: return predicted_dz(x, rot, 4, 0);
    case 1: return predicted_dz(x, rot, 4, 1);
    case 2: return predicted_dz(x, rot, 4, 2);
    case 3: return predicted_dz(x, rot, 4, 3);
    case 4: return predicted_dz(x, rot, 4, 4);
    default: return predicted_dz(x, rot, nb, nt);
    }
}

/* --------------------------------------------------------------------------------------------- */

rlgd_status rlgd_iqpipe_init(rlgd_iqpipe *p, const double *fir_taps, int num_taps,
                             const rlgd_iqkf_config *config, const double *gain, int num_gains)
{
    rlgd_status st;
    if (p == 0) return RLGD_ERR_NULL;
    if ((st = rlgd_fir_init(&p->fir, fir_taps, num_taps)) != RLGD_OK) return st;
    if ((st = rlgd_iqkf_init(&p->kf, config, gain, num_gains)) != RLGD_OK) return st;
    p->fir_on = 1;
    rlgd_iqpipe_reset(p);
    return RLGD_OK;
}

rlgd_status rlgd_iqpipe_set_fir(rlgd_iqpipe *p, int on)
{
    if (p == 0) return RLGD_ERR_NULL;
    if (on != 0 && on != 1) return RLGD_ERR_RANGE;
    p->fir_on = on;
    rlgd_fir_reset(&p->fir); /* its history, if on again, starts afresh */
    return RLGD_OK;
}

void rlgd_iqpipe_reset(rlgd_iqpipe *p)
{
    rlgd_fir_reset(&p->fir);
    rlgd_iqkf_reset(&p->kf);
    p->started = 0;
    p->last = 0;
    rlgd_recovery_log_reset(&p->recovery_log);
}

int64_t rlgd_iqpipe_recoveries(const rlgd_iqpipe *p) { return p->kf.recoveries; }

void rlgd_iqpipe_recovery_burst(const rlgd_iqpipe *p, int64_t *first, int64_t *last)
{
    *first = p->recovery_log.burst_first;
    *last = p->recovery_log.burst_last;
}

rlgd_status rlgd_iqpipe_set_agility(rlgd_iqpipe *p, int enable, const double *p_quiet, int num_p,
                                    const double *q, const double *inflate,
                                    const double *manoeuvre, int n, double r,
                                    double sigma, double tol, int max_len, int holdoff,
                                    int max_triggers, double twin_sigma, int window,
                                  double spike_sigma)
{
    if (p == 0) return RLGD_ERR_NULL;
    return rlgd_iqkf_set_agility(&p->kf, enable, p_quiet, num_p, q, inflate, manoeuvre, n, r,
                                 sigma, tol,
                                 max_len, holdoff, max_triggers, twin_sigma, window,
                                 spike_sigma);
}

rlgd_status rlgd_iqpipe_set_agility_onset(rlgd_iqpipe *p, double onset_sigma,
                                         double provisional_sigma)
{
    if (p == 0) return RLGD_ERR_NULL;
    return rlgd_iqkf_set_agility_onset(&p->kf, onset_sigma, provisional_sigma);
}

rlgd_status rlgd_iqpipe_set_agility_hold(rlgd_iqpipe *p, double hold_sigma)
{
    if (p == 0) return RLGD_ERR_NULL;
    return rlgd_iqkf_set_agility_hold(&p->kf, hold_sigma);
}

rlgd_status rlgd_iqpipe_set_agility_refit(rlgd_iqpipe *p, double ratio, int after_triggers)
{
    if (p == 0) return RLGD_ERR_NULL;
    return rlgd_iqkf_set_agility_refit(&p->kf, ratio, after_triggers);
}

rlgd_status rlgd_iqpipe_set_agility_quiet_spike(rlgd_iqpipe *p, double spike_sigma)
{
    if (p == 0) return RLGD_ERR_NULL;
    return rlgd_iqkf_set_agility_quiet_spike(&p->kf, spike_sigma);
}

rlgd_status rlgd_iqpipe_set_agility_dither(rlgd_iqpipe *p, const double *q_episode, int n, int len)
{
    if (p == 0) return RLGD_ERR_NULL;
    return rlgd_iqkf_set_agility_dither(&p->kf, q_episode, n, len);
}

int64_t rlgd_iqpipe_agile_events(const rlgd_iqpipe *p) { return p->kf.agile_events; }
int64_t rlgd_iqpipe_agile_samples(const rlgd_iqpipe *p) { return p->kf.agile_samples; }
int64_t rlgd_iqpipe_agile_aborts(const rlgd_iqpipe *p) { return p->kf.agile_aborts; }

RLGD_X86_CLONES void rlgd_iqpipe_step(rlgd_iqpipe *p, rlgd_count z, rlgd_iqpipe_output *out)
{
    const rlgd_real dz = p->started ? (rlgd_real)rlgd_count_diff(z, p->last) : 0;
    const rlgd_real low = p->fir_on ? rlgd_fir_step(&p->fir, z) : 0; /* L(k) - Z(k-D) */
    rlgd_real d;
    const rlgd_real zl = iqkf_step(&p->kf, dz, &d);
    const int nb = p->kf.config.body_order;
    rlgd_recovery_log_step(&p->recovery_log, p->kf.recoveries);
    p->last = z;
    p->started = 1;
    out->origin = z;
    out->zero_lag = zl;
    out->fir = p->fir_on ? rlgd_fir_centre_minus_newest(&p->fir) + low : 0;
    out->stripped = -d;
    out->pI = p->kf.x[nb];
    out->pQ = p->kf.x[nb + 1];
    out->omega = p->kf.omega;
}

void rlgd_iqpipe_process(rlgd_iqpipe *p, const rlgd_count *z, int64_t n, double *zero_lag,
                         double *fir, double *stripped, double *phasor, double *omega)
{
    rlgd_iqpipe_output o;
    int64_t i;
    for (i = 0; i < n; ++i) {
        const double origin = (double)z[i];
        rlgd_iqpipe_step(p, z[i], &o);
        if (zero_lag) zero_lag[i] = origin + (double)o.zero_lag;
        if (fir) fir[i] = origin + (double)o.fir;
        if (stripped) stripped[i] = origin + (double)o.stripped;
        if (phasor) {
            phasor[2 * i] = (double)o.pI;
            phasor[2 * i + 1] = (double)o.pQ;
        }
        if (omega) omega[i] = (double)o.omega;
    }
}

void rlgd_iqkf_process(rlgd_iqkf *kf, const double *dz, int64_t n, double *theta_rel)
{
    int64_t i;
    for (i = 0; i < n; ++i) theta_rel[i] = (double)rlgd_iqkf_step(kf, (rlgd_real)dz[i]);
}
