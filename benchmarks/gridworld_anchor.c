/*
 * gridworld_anchor.c -- a plain C99 anchor for the grid-world benchmark.
 *
 * It does the work of priorlab.experiments.gridworld.kernel.run_agent (the compiled numba loop),
 * step for step, so that the benchmark can say how far the numba kernel is from plain C:
 *
 *   for t = 0, 1, ...:
 *     every eval_every steps (t = 0 first): a greedy evaluation run from S (ties broken
 *       uniformly at random, at most eval_cap steps), then the stopping test (every greedy
 *       path from S is shortest, and with STOP_CERTIFIED every greedy value equals V*);
 *     stop after the evaluation at t = budget;
 *     p_0(.|s) of the learner (greedy, epsilon-greedy or Boltzmann on Q(s,.));
 *     p_ECM = (sum_j w_j p_j(.|s)) / sum_j w_j over p_0 and the skills' table rows;
 *     the action by the selection rule (sample from p_ECM by inverse CDF, or epsilon-greedy on
 *       p_ECM: w.p. epsilon a uniform action, else the greedy one, ties uniform);
 *     Eq. (1) on (s, a) from the model arrays; at the episode's end (G entered, or the episode
 *       cap) every step of the episode is replayed by Eq. (1) again, last first, and the
 *       agent restarts at S.
 *
 * Every random choice is one uniform double u = (x >> 11) * 2^-53 of a 64-bit generator,
 * consumed in the kernel's order: one per sample, two for an epsilon-greedy exploration (the
 * test, then the action), one per tie broken (none without a tie). Two generators:
 *
 *   0  xoshiro256** (Blackman & Vigna), the anchor's own fast generator;
 *   1  PCG64 (XSL-RR 128/64), numpy's default bit generator: seeded with the state of the
 *      kernel's np.random.Generator it draws exactly the kernel's numbers, so the run can be
 *      checked against the kernel bit for bit.
 *
 * Build: cc -O2 -o gridworld_anchor gridworld_anchor.c -lm
 * (benchmarks/gridworld_anchor.py adds -std=c99 -ffp-contract=off: numba does not fuse
 * multiply-adds, so neither may C if exact ties of p_ECM are to come out the same.)
 *
 * Usage: gridworld_anchor SETUP SEEDS OUT
 *
 * All files are little-endian binary, written and read by benchmarks/gridworld_anchor.py:
 *
 *   SETUP: "PLGWSET1", then int64 n_states, n_actions, n_skills, start, p0_kind, rule, budget,
 *          eval_every, eval_cap, episode_cap, stop_rule, optimal; float64 alpha, gamma, q0,
 *          p0_parameter, epsilon; float64 weights[n_skills + 1]; int64 next_state[S * A];
 *          float64 reward[S * A]; uint8 terminal[S * A]; int64 dist[S]; float64 v_star[S];
 *          float64 skills[n_skills * S * A] (each skill a table p[s, a]).
 *   SEEDS: "PLGWSED1", int64 n_runs, int64 generator (0 or 1), then per run four uint64:
 *          xoshiro256**'s s[0..3], or PCG64's state (high, low) and increment (high, low).
 *   OUT:   "PLGWOUT1", int64 n_runs, int64 n_states, int64 n_actions; per run: int64
 *          steps_taken, int64 n_evals, float64 seconds, int64 eval_t[n_evals], int64
 *          eval_steps[n_evals], float64 q[S * A] (the final Q-table).
 *
 * "seconds" is the wall time of the run alone (buffers, Q initialisation, learning and
 * evaluations), by the monotonic clock; reading the files and writing the results are outside.
 */

#define _POSIX_C_SOURCE 199309L

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* Codes shared with the kernel (priorlab.experiments.gridworld.kernel); the Python harness
 * writes the kernel's own values into SETUP, these only name them here. */
enum { P0_GREEDY = 0, P0_EPSILON_GREEDY = 1, P0_BOLTZMANN = 2 };
enum { RULE_SAMPLE = 0, RULE_EPSILON_GREEDY = 1 };
enum { STOP_NEVER = 0, STOP_OPTIMAL = 1, STOP_CERTIFIED = 2 };
enum { GEN_XOSHIRO = 0, GEN_PCG64 = 1 };

/* ---------------------------------------------------------------- random generators */

typedef struct {
    int kind;
    uint64_t s[4];                /* xoshiro256** state */
    uint64_t hi, lo, inc_hi, inc_lo; /* PCG64 state and increment (128-bit, two halves) */
} Rng;

static inline uint64_t rotl64(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

static inline uint64_t xoshiro_next(Rng *g) {
    uint64_t *s = g->s;
    const uint64_t result = rotl64(s[1] * 5u, 7) * 9u;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl64(s[3], 45);
    return result;
}

/* numpy's PCG64: state = state * M + inc (mod 2^128), output XSL-RR of the new state. */
#define PCG_MULT_HI UINT64_C(2549297995355413924)
#define PCG_MULT_LO UINT64_C(4865540595714422341)

static inline void mul_64x64(uint64_t a, uint64_t b, uint64_t *hi, uint64_t *lo) {
#ifdef __SIZEOF_INT128__
    __extension__ unsigned __int128 p = (unsigned __int128)a * b;
    *hi = (uint64_t)(p >> 64);
    *lo = (uint64_t)p;
#else
    uint64_t a0 = a & 0xffffffffu, a1 = a >> 32, b0 = b & 0xffffffffu, b1 = b >> 32;
    uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);
    *lo = (mid << 32) | (p00 & 0xffffffffu);
    *hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
#endif
}

static inline uint64_t pcg64_next(Rng *g) {
    uint64_t hi, lo;
    mul_64x64(g->lo, PCG_MULT_LO, &hi, &lo);
    hi += g->lo * PCG_MULT_HI + g->hi * PCG_MULT_LO;
    lo += g->inc_lo;
    hi += g->inc_hi + (lo < g->inc_lo);
    g->hi = hi;
    g->lo = lo;
    {
        uint64_t x = hi ^ lo;
        unsigned rot = (unsigned)(hi >> 58);
        return (x >> rot) | (x << ((64u - rot) & 63u));
    }
}

/* One uniform double in [0, 1), as numpy's Generator.random(): (x >> 11) * 2^-53. */
static inline double rng_random(Rng *g) {
    uint64_t x = g->kind == GEN_PCG64 ? pcg64_next(g) : xoshiro_next(g);
    return (double)(x >> 11) * (1.0 / 9007199254740992.0);
}

/* ---------------------------------------------------------------- the setup */

typedef struct {
    int64_t n_states, n_actions, n_skills, start, p0_kind, rule, budget, eval_every, eval_cap,
        episode_cap, stop_rule, optimal;
    double alpha, gamma, q0, p0_parameter, epsilon;
    double *weights;    /* [n_skills + 1] */
    int64_t *next_state; /* [S * A] */
    double *reward;     /* [S * A] */
    uint8_t *terminal;  /* [S * A] */
    int64_t *dist;      /* [S] */
    double *v_star;     /* [S] */
    double *skills;     /* [n_skills * S * A] */
} Setup;

/* The working arrays of one run (run_buffers of the kernel, plus the certificate's). */
typedef struct {
    double *q;
    int64_t *eval_t, *eval_steps, *ep_s, *ep_a, *stack;
    uint8_t *seen;
    double *p0, *p_ecm;
    int64_t n_evals, ep_cap;
} Buffers;

/* ---------------------------------------------------------------- the formulas */

/* priorlab.sampling.index_from_uniform / categorical: inverse CDF with one draw. */
static inline int64_t categorical(Rng *g, const double *p, int64_t n) {
    double u = rng_random(g), c = 0.0;
    int64_t last = 0;
    for (int64_t i = 0; i < n; i++) {
        if (p[i] > 0.0) {
            last = i;
            c += p[i];
            if (u < c) return i;
        }
    }
    return last;
}

/* priorlab.sampling.uniform_argmax: an index of the largest value, ties by one draw. */
static inline int64_t uniform_argmax(Rng *g, const double *v, int64_t n) {
    double best = v[0];
    int64_t n_ties = 0, first = 0, k;
    for (int64_t i = 1; i < n; i++)
        if (v[i] > best) best = v[i];
    for (int64_t i = 0; i < n; i++) {
        if (v[i] == best) {
            if (n_ties == 0) first = i;
            n_ties++;
        }
    }
    if (n_ties == 1) return first;
    k = (int64_t)(rng_random(g) * (double)n_ties);
    for (int64_t i = 0; i < n; i++) {
        if (v[i] == best) {
            if (k == 0) return i;
            k--;
        }
    }
    return first;
}

/* priorlab.learners.tabular.greedy_distribution. */
static inline void greedy_distribution(const double *q_row, int64_t n, double *out) {
    double best = q_row[0];
    int64_t n_best = 0;
    for (int64_t i = 1; i < n; i++)
        if (q_row[i] > best) best = q_row[i];
    for (int64_t i = 0; i < n; i++)
        if (q_row[i] == best) n_best++;
    for (int64_t i = 0; i < n; i++) out[i] = q_row[i] == best ? 1.0 / (double)n_best : 0.0;
}

/* priorlab.learners.tabular.epsilon_greedy_distribution. */
static inline void epsilon_greedy_distribution(const double *q_row, int64_t n, double eps,
                                               double *out) {
    greedy_distribution(q_row, n, out);
    for (int64_t i = 0; i < n; i++) out[i] = (1.0 - eps) * out[i] + eps / (double)n;
}

/* priorlab.skills.gridworld.boltzmann_distribution. */
static inline void boltzmann_distribution(const double *q_row, int64_t n, double temperature,
                                          double *out) {
    double z_max = q_row[0] / temperature, total = 0.0;
    for (int64_t i = 1; i < n; i++)
        if (q_row[i] / temperature > z_max) z_max = q_row[i] / temperature;
    for (int64_t i = 0; i < n; i++) {
        out[i] = exp(q_row[i] / temperature - z_max);
        total += out[i];
    }
    for (int64_t i = 0; i < n; i++) out[i] = out[i] / total;
}

/* kernel.p0_row: the learner's own p_0(.|s). */
static inline void p0_row(const double *q_row, int64_t n, int64_t kind, double parameter,
                          double *out) {
    if (kind == P0_BOLTZMANN)
        boltzmann_distribution(q_row, n, parameter, out);
    else if (kind == P0_EPSILON_GREEDY)
        epsilon_greedy_distribution(q_row, n, parameter, out);
    else
        greedy_distribution(q_row, n, out);
}

/* priorlab.ecm.base.mixture_distribution: p_ECM = w^T p / sum w, sums over the sources in
 * order. Source 0 is p_0; source j >= 1 is row s of skill j - 1's table. */
static inline void mixture_distribution(const Setup *w, const double *p0, int64_t s,
                                        double *out) {
    const int64_t n = w->n_actions, k = w->n_skills, sa = w->n_states * n;
    double w_sum = 0.0;
    for (int64_t j = 0; j <= k; j++) w_sum += w->weights[j];
    for (int64_t a = 0; a < n; a++) {
        double acc = 0.0;
        acc += w->weights[0] * p0[a];
        for (int64_t j = 1; j <= k; j++) acc += w->weights[j] * w->skills[(j - 1) * sa + s * n + a];
        out[a] = acc / w_sum;
    }
}

/* priorlab.ecm.mixture.select_action. */
static inline int64_t select_action(Rng *g, const double *p, int64_t n, int64_t rule,
                                    double epsilon) {
    if (rule == RULE_SAMPLE) return categorical(g, p, n);
    if (rng_random(g) < epsilon) return (int64_t)(rng_random(g) * (double)n);
    return uniform_argmax(g, p, n);
}

/* priorlab.learners.tabular.q_learning_update (with q_learning_target): Eq. (1) in place. */
static inline void q_learning_update(double *q, int64_t n, int64_t s, int64_t a, double r,
                                     int64_t s_next, int terminal, double alpha, double gamma) {
    const double *row = q + s_next * n;
    double q_next_max = row[0], target;
    for (int64_t i = 1; i < n; i++)
        if (row[i] > q_next_max) q_next_max = row[i];
    target = terminal ? r : r + gamma * q_next_max;
    q[s * n + a] = (1.0 - alpha) * q[s * n + a] + alpha * target;
}

/* ---------------------------------------------------------------- the loop's pieces */

/* kernel.evaluate_greedy: steps of the greedy policy (ties at random) from start to G. */
static int64_t evaluate_greedy(Rng *g, const Setup *w, const double *q) {
    const int64_t n = w->n_actions;
    int64_t s = w->start;
    for (int64_t step = 1; step <= w->eval_cap; step++) {
        int64_t a = uniform_argmax(g, q + s * n, n);
        if (w->terminal[s * n + a]) return step;
        s = w->next_state[s * n + a];
    }
    return w->eval_cap;
}

/* kernel.greedy_is_optimal: every greedy path from start is shortest (and, if exact, every
 * greedy value on it equals V*). Depth first with an explicit stack, as the kernel. */
static int greedy_is_optimal(const Setup *w, const double *q, int exact, uint8_t *seen,
                             int64_t *stack) {
    const int64_t n = w->n_actions;
    int64_t top = 1;
    memset(seen, 0, (size_t)w->n_states);
    stack[0] = w->start;
    seen[w->start] = 1;
    while (top > 0) {
        int64_t s = stack[--top];
        const double *row = q + s * n;
        double best = row[0];
        for (int64_t i = 1; i < n; i++)
            if (row[i] > best) best = row[i];
        if (exact && best != w->v_star[s]) return 0;
        for (int64_t a = 0; a < n; a++) {
            int64_t s2;
            if (row[a] != best) continue;
            if (w->terminal[s * n + a]) {
                if (w->dist[s] != 1) return 0;
                continue;
            }
            s2 = w->next_state[s * n + a];
            if (w->dist[s2] != w->dist[s] - 1) return 0;
            if (!seen[s2]) {
                seen[s2] = 1;
                stack[top++] = s2;
            }
        }
    }
    return 1;
}

/* kernel.learn_and_replay: Eq. (1) on (s, a); at the episode's end the reverse replay.
 * Returns the new episode length, 0 when the episode has just ended. */
static inline int64_t learn_and_replay(const Setup *w, Buffers *b, int64_t s, int64_t a,
                                       int64_t ep_len) {
    const int64_t n = w->n_actions;
    const int64_t i_sa = s * n + a;
    q_learning_update(b->q, n, s, a, w->reward[i_sa], w->next_state[i_sa], w->terminal[i_sa],
                      w->alpha, w->gamma);
    b->ep_s[ep_len] = s;
    b->ep_a[ep_len] = a;
    ep_len++;
    if (w->terminal[i_sa] || ep_len >= b->ep_cap) {
        for (int64_t i = ep_len - 1; i >= 0; i--) {
            const int64_t si = b->ep_s[i], ai = b->ep_a[i], j = si * n + ai;
            q_learning_update(b->q, n, si, ai, w->reward[j], w->next_state[j], w->terminal[j],
                              w->alpha, w->gamma);
        }
        return 0;
    }
    return ep_len;
}

static void *xmalloc(size_t count, size_t size) {
    void *p = malloc(count ? count * size : 1);
    if (!p) {
        fprintf(stderr, "gridworld_anchor: out of memory\n");
        exit(2);
    }
    return p;
}

/* kernel.run_buffers (and the certificate's seen/stack, allocated once per run here). */
static void buffers_alloc(const Setup *w, Buffers *b) {
    const int64_t sa = w->n_states * w->n_actions;
    b->n_evals = w->budget / w->eval_every + 1;
    b->ep_cap = w->episode_cap <= 0 ? w->budget
                                    : (w->episode_cap < w->budget ? w->episode_cap : w->budget);
    b->q = xmalloc((size_t)sa, sizeof(double));
    b->eval_t = xmalloc((size_t)b->n_evals, sizeof(int64_t));
    b->eval_steps = xmalloc((size_t)b->n_evals, sizeof(int64_t));
    b->ep_s = xmalloc((size_t)b->ep_cap, sizeof(int64_t));
    b->ep_a = xmalloc((size_t)b->ep_cap, sizeof(int64_t));
    b->stack = xmalloc((size_t)w->n_states, sizeof(int64_t));
    b->seen = xmalloc((size_t)w->n_states, 1);
    b->p0 = xmalloc((size_t)w->n_actions, sizeof(double));
    b->p_ecm = xmalloc((size_t)w->n_actions, sizeof(double));
}

static void buffers_free(Buffers *b) {
    free(b->q);
    free(b->eval_t);
    free(b->eval_steps);
    free(b->ep_s);
    free(b->ep_a);
    free(b->stack);
    free(b->seen);
    free(b->p0);
    free(b->p_ecm);
}

/* kernel.run_agent: one run. Returns the learning steps taken; *k_out evaluations made. */
static int64_t run_agent(Rng *g, const Setup *w, Buffers *b, int64_t *k_out) {
    const int64_t n = w->n_actions, sa = w->n_states * n;
    int64_t s = w->start, ep_len = 0, k = 0, t = 0;
    for (int64_t i = 0; i < sa; i++) b->q[i] = w->q0;
    for (;;) {
        if (t % w->eval_every == 0) {
            int stop;
            b->eval_t[k] = t;
            b->eval_steps[k] = evaluate_greedy(g, w, b->q);
            stop = w->stop_rule != STOP_NEVER &&
                   greedy_is_optimal(w, b->q, w->stop_rule == STOP_CERTIFIED, b->seen, b->stack);
            k++;
            if (stop) break;
        }
        if (t >= w->budget) break;
        {
            int64_t a;
            p0_row(b->q + s * n, n, w->p0_kind, w->p0_parameter, b->p0);
            mixture_distribution(w, b->p0, s, b->p_ecm);
            a = select_action(g, b->p_ecm, n, w->rule, w->epsilon);
            ep_len = learn_and_replay(w, b, s, a, ep_len);
            s = ep_len == 0 ? w->start : w->next_state[s * n + a];
        }
        t++;
    }
    *k_out = k;
    return t;
}

/* ---------------------------------------------------------------- files */

static void die(const char *what, const char *path) {
    fprintf(stderr, "gridworld_anchor: %s: %s\n", path, what);
    exit(2);
}

static void read_exact(FILE *f, void *dst, size_t size, size_t count, const char *path) {
    if (count && fread(dst, size, count, f) != count) die("truncated file", path);
}

static void check_magic(FILE *f, const char *magic, const char *path) {
    char buf[8];
    read_exact(f, buf, 1, 8, path);
    if (memcmp(buf, magic, 8) != 0) die("not a file of this program (bad magic)", path);
}

static void read_setup(const char *path, Setup *w) {
    int64_t h[12];
    double x[5];
    int64_t sa;
    FILE *f = fopen(path, "rb");
    if (!f) die("cannot open", path);
    check_magic(f, "PLGWSET1", path);
    read_exact(f, h, sizeof(int64_t), 12, path);
    read_exact(f, x, sizeof(double), 5, path);
    w->n_states = h[0];
    w->n_actions = h[1];
    w->n_skills = h[2];
    w->start = h[3];
    w->p0_kind = h[4];
    w->rule = h[5];
    w->budget = h[6];
    w->eval_every = h[7];
    w->eval_cap = h[8];
    w->episode_cap = h[9];
    w->stop_rule = h[10];
    w->optimal = h[11];
    w->alpha = x[0];
    w->gamma = x[1];
    w->q0 = x[2];
    w->p0_parameter = x[3];
    w->epsilon = x[4];
    if (w->n_states < 1 || w->n_states > (INT64_C(1) << 26) || w->n_actions < 1 ||
        w->n_actions > 64 || w->n_skills < 0 || w->n_skills > 64 || w->start < 0 ||
        w->start >= w->n_states || w->budget < 0 || w->budget > (INT64_C(1) << 40) ||
        w->eval_every < 1 || w->eval_cap < 1)
        die("header out of range", path);
    sa = w->n_states * w->n_actions;
    w->weights = xmalloc((size_t)(w->n_skills + 1), sizeof(double));
    w->next_state = xmalloc((size_t)sa, sizeof(int64_t));
    w->reward = xmalloc((size_t)sa, sizeof(double));
    w->terminal = xmalloc((size_t)sa, 1);
    w->dist = xmalloc((size_t)w->n_states, sizeof(int64_t));
    w->v_star = xmalloc((size_t)w->n_states, sizeof(double));
    w->skills = xmalloc((size_t)(w->n_skills * sa), sizeof(double));
    read_exact(f, w->weights, sizeof(double), (size_t)(w->n_skills + 1), path);
    read_exact(f, w->next_state, sizeof(int64_t), (size_t)sa, path);
    read_exact(f, w->reward, sizeof(double), (size_t)sa, path);
    read_exact(f, w->terminal, 1, (size_t)sa, path);
    read_exact(f, w->dist, sizeof(int64_t), (size_t)w->n_states, path);
    read_exact(f, w->v_star, sizeof(double), (size_t)w->n_states, path);
    read_exact(f, w->skills, sizeof(double), (size_t)(w->n_skills * sa), path);
    if (fgetc(f) != EOF) die("trailing bytes", path);
    fclose(f);
    for (int64_t i = 0; i < sa; i++)
        if (w->next_state[i] < 0 || w->next_state[i] >= w->n_states)
            die("next_state out of range", path);
}

static void write_exact(FILE *f, const void *src, size_t size, size_t count, const char *path) {
    if (count && fwrite(src, size, count, f) != count) die("cannot write", path);
}

static double now_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv) {
    Setup w;
    int64_t n_runs, gen_kind, total_steps = 0;
    double total_seconds = 0.0;
    FILE *fs, *fo;
    if (argc != 4) {
        fprintf(stderr, "usage: %s SETUP SEEDS OUT\n", argv[0]);
        return 2;
    }
    read_setup(argv[1], &w);
    fs = fopen(argv[2], "rb");
    if (!fs) die("cannot open", argv[2]);
    check_magic(fs, "PLGWSED1", argv[2]);
    read_exact(fs, &n_runs, sizeof(int64_t), 1, argv[2]);
    read_exact(fs, &gen_kind, sizeof(int64_t), 1, argv[2]);
    if (n_runs < 0 || n_runs > 1000000 || (gen_kind != GEN_XOSHIRO && gen_kind != GEN_PCG64))
        die("seeds header out of range", argv[2]);
    fo = fopen(argv[3], "wb");
    if (!fo) die("cannot open", argv[3]);
    write_exact(fo, "PLGWOUT1", 1, 8, argv[3]);
    write_exact(fo, &n_runs, sizeof(int64_t), 1, argv[3]);
    write_exact(fo, &w.n_states, sizeof(int64_t), 1, argv[3]);
    write_exact(fo, &w.n_actions, sizeof(int64_t), 1, argv[3]);
    for (int64_t r = 0; r < n_runs; r++) {
        uint64_t seed[4];
        Rng g;
        Buffers b;
        int64_t steps, k;
        double t0, seconds;
        read_exact(fs, seed, sizeof(uint64_t), 4, argv[2]);
        memset(&g, 0, sizeof g);
        g.kind = (int)gen_kind;
        if (gen_kind == GEN_PCG64) {
            g.hi = seed[0];
            g.lo = seed[1];
            g.inc_hi = seed[2];
            g.inc_lo = seed[3];
        } else {
            memcpy(g.s, seed, sizeof g.s);
            if (!(g.s[0] | g.s[1] | g.s[2] | g.s[3])) die("all-zero xoshiro256** seed", argv[2]);
        }
        t0 = now_seconds();
        buffers_alloc(&w, &b);
        steps = run_agent(&g, &w, &b, &k);
        seconds = now_seconds() - t0;
        total_steps += steps;
        total_seconds += seconds;
        write_exact(fo, &steps, sizeof(int64_t), 1, argv[3]);
        write_exact(fo, &k, sizeof(int64_t), 1, argv[3]);
        write_exact(fo, &seconds, sizeof(double), 1, argv[3]);
        write_exact(fo, b.eval_t, sizeof(int64_t), (size_t)k, argv[3]);
        write_exact(fo, b.eval_steps, sizeof(int64_t), (size_t)k, argv[3]);
        write_exact(fo, b.q, sizeof(double), (size_t)(w.n_states * w.n_actions), argv[3]);
        buffers_free(&b);
    }
    fclose(fs);
    if (fclose(fo) != 0) die("cannot write", argv[3]);
    printf("%lld runs, %lld learning steps in %.6f s\n", (long long)n_runs,
           (long long)total_steps, total_seconds);
    return 0;
}
