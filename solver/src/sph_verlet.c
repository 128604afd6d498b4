#include "sph_verlet.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sph_cells.h"
#include "sph_error.h"
#include "sph_kernel.h"
#include "sph_pair.h"
#include "sph_parallel.h"

#ifdef _OPENMP
#include <omp.h>
#endif

/* The lists of one thread's rows at a build, before they take their places in the operator */
typedef struct {
  int *idx;
  size_t cap, used;
} verlet_lists;

struct sph_verlet {
  sph_operator *op;
  const sph_lattice *lat;
  enum sph_kernel_mode kernel;
  const sph_kernel_type *kf; /* the kernel function; its support S */
  double h, fd_dh, skin; /* h: the fixed smoothing length; skin: absolute distance */
  double *x_build;       /* body positions at the last build, 2 nb */
  double *h_build;       /* each row's smoothing length at the last build, nb */
  double *w_all;         /* the w of sph_verlet_update at every lattice point, 2 n, the layers' 0 */
  int *cursor;           /* verlet_build's workspace, nb */
  long builds;
  const unsigned char *skip; /* rows kept at zero (sph_verlet_skip), NULL: none */
  int threads;              /* buffer sets in work */
  sph_operator_buffers *work; /* one set per thread, sized to the longest list */
  int nlists;               /* entries of lists */
  verlet_lists *lists;      /* verlet_build's: one per thread of its parallel region */
};

void sph_verlet_free(sph_verlet *v)
{
  if (!v)
    return;
  sph_operator_free(v->op);
  free(v->x_build);
  free(v->h_build);
  free(v->w_all);
  free(v->cursor);
  for (int t = 0; v->work && t < v->threads; t++)
    sph_operator_buffers_free(&v->work[t]);
  free(v->work);
  for (int t = 0; t < v->nlists; t++)
    free(v->lists[t].idx);
  free(v->lists);
  free(v);
}

sph_verlet *sph_verlet_alloc(const sph_lattice *l, enum sph_kernel_mode kernel, const sph_kernel_type *kf, double h,
                             double fd_dh, double skin)
{
  sph_verlet *v = calloc(1, sizeof *v);
  if (!v) {
    sph_error(SPH_ENOMEM, "out of memory for the rate form");
    return NULL;
  }
  const size_t nb = (size_t)l->n_body;
  v->lat = l;
  v->kernel = kernel;
  v->kf = kf;
  v->h = h;
  v->fd_dh = fd_dh;
  v->skin = skin;
  v->op = calloc(1, sizeof *v->op);
  if (v->op) {
    v->op->rows = l->n_body;
    v->op->start = malloc((nb + 1) * sizeof *v->op->start);
    v->op->S = malloc(2 * nb * sizeof *v->op->S);
  }
  v->x_build = malloc(2 * nb * sizeof *v->x_build);
  v->h_build = malloc(nb * sizeof *v->h_build);
  v->w_all = calloc(2 * (size_t)l->n, sizeof *v->w_all);
  v->cursor = malloc(nb * sizeof *v->cursor);
#ifdef _OPENMP
  v->threads = omp_get_max_threads();
#else
  v->threads = 1;
#endif
  v->work = calloc((size_t)v->threads, sizeof *v->work);
  if (!v->op || !v->op->start || !v->op->S || !v->x_build || !v->h_build || !v->w_all || !v->cursor || !v->work) {
    sph_error(SPH_ENOMEM, "out of memory for the rate form");
    sph_verlet_free(v);
    return NULL;
  }
  return v;
}

void sph_verlet_skip(sph_verlet *v, const unsigned char *skip) { v->skip = skip; }
const sph_operator *sph_verlet_operator(const sph_verlet *v) { return v->op; }
long sph_verlet_builds(const sph_verlet *v) { return v->builds; }

/* room for at least need entries in l, a quarter more than it had (fewer reallocations as the body deforms) */
static int verlet_lists_grow(verlet_lists *l, size_t need)
{
  const size_t more = l->cap + l->cap / 4, cap = more > need ? more : need;
  int *idx = realloc(l->idx, cap * sizeof *idx);
  if (!idx)
    return SPH_ENOMEM;
  l->idx = idx, l->cap = cap;
  return SPH_OK;
}

/* The lists of rows lo <= a < hi into l, one after the other: the candidates within R of the cell list kept
 * where |x_b - x_a| < S max(h_a, h_b) + skin (h_b = h_a for a layer point), in index order; count[a] the
 * length of row a. SPH_ENOMEM if l cannot grow (the rows not listed then count 0, so that the others'
 * places stay in range). */
static int verlet_lists_fill(const sph_verlet *v, const sph_cells *cells, const double *pos, int lo, int hi,
                             verlet_lists *l, int *count)
{
  const int nb = v->lat->n_body;
  l->used = 0;
  int rc = l->idx ? SPH_OK : verlet_lists_grow(l, 32 * (size_t)(hi - lo) + 64); /* a first guess of the room */
  for (int a = lo; a < hi; a++) {
    size_t k = 0;
    while (!rc && (k = sph_cells_query(cells, pos + 2 * a, l->cap - l->used, l->idx + l->used)) > l->cap - l->used)
      rc = verlet_lists_grow(l, l->used + k);
    if (rc) {
      count[a] = 0;
      continue;
    }
    int *row = l->idx + l->used;
    size_t kept = 0; /* filtered in place */
    for (size_t e = 0; e < k; e++) {
      const int j = row[e];
      const double d0 = pos[2 * j] - pos[2 * a], d1 = pos[2 * j + 1] - pos[2 * a + 1];
      const double r = v->kf->support * (j < nb ? fmax(v->h_build[a], v->h_build[j]) : v->h_build[a]) + v->skin;
      if (d0 * d0 + d1 * d1 < r * r)
        row[kept++] = j;
    }
    /* each list in index order, so that the sums over pairs within S h do not depend on the skin */
    sph_operator_sort_row(row, kept);
    count[a] = (int)kept;
    l->used += kept;
  }
  return rc;
}

/* Verlet list: every lattice point b within S max(h_a, h_b) + skin of body particle a at the
 * current positions (h_b = h_a for a fixed layer point; the particle itself included: it enters the
 * kernel sums), so that b is in the list of a exactly when a is in the list of b and the force can
 * gather the transposed entries; the reverse entries, and the evaluation buffers sized to the
 * longest list. h: each row's smoothing length, NULL: the fixed h. The rows' lists by the threads, each
 * its range of rows into its own verlet_lists, then copied to their places. */
static int verlet_build(sph_verlet *v, const double *pos, const double *h)
{
  const int nb = v->lat->n_body, n = v->lat->n;
  sph_operator *op = v->op;
  double hmax = 0;
  for (int a = 0; a < nb; a++) {
    v->h_build[a] = h ? h[a] : v->h;
    hmax = fmax(hmax, v->h_build[a]);
  }
#ifdef _OPENMP
  const int nt_max = nb >= SPH_OMP_MIN ? omp_get_max_threads() : 1;
#else
  const int nt_max = 1;
#endif
  if (nt_max > v->nlists) {
    verlet_lists *l = realloc(v->lists, (size_t)nt_max * sizeof *l);
    if (!l)
      return sph_error(SPH_ENOMEM, "out of memory building the Verlet list");
    memset(l + v->nlists, 0, (size_t)(nt_max - v->nlists) * sizeof *l);
    v->lists = l, v->nlists = nt_max;
  }
  const double R = v->kf->support * hmax + v->skin;
  sph_cells *cells = sph_cells_alloc((size_t)n, pos, R);
  if (!cells)
    return sph_error(SPH_ENOMEM, "out of memory building the Verlet list");
  int rc = SPH_OK;
  size_t longest = 0;
#pragma omp parallel num_threads(nt_max) reduction(max : rc, longest)
  {
    int lo, hi;
    verlet_lists *l = &v->lists[sph_parallel_range(nb, &lo, &hi)];
    int r = verlet_lists_fill(v, cells, pos, lo, hi, l, op->start + 1);
    for (int a = lo; a < hi; a++)
      longest = (size_t)op->start[a + 1] > longest ? (size_t)op->start[a + 1] : longest;
#pragma omp barrier
#pragma omp single
    { /* the rows' places (row a's length in start[a + 1] until now) and room for them */
      op->start[0] = 0;
      for (int a = 0; a < nb; a++)
        op->start[a + 1] += op->start[a];
      const size_t total = (size_t)op->start[nb];
      if (total > op->cap && sph_operator_reserve(op, total + total / 4)) /* a quarter more: fewer reallocations */
        r = SPH_ENOMEM;
    } /* its barrier: the places and the room are there for every thread */
    if (!r && l->used && op->cap >= (size_t)op->start[nb])
      memcpy(op->idx + op->start[lo], l->idx, l->used * sizeof *l->idx);
    rc = r;
  }
  sph_cells_free(cells);
  if (!rc && op->cap < (size_t)op->start[nb])
    rc = SPH_ENOMEM;
  if (rc)
    return sph_error(SPH_ENOMEM, "out of memory for the Verlet list");
  for (int t = 0; t < v->threads && !rc; t++)
    rc = sph_operator_buffers_reserve(&v->work[t], 2 * SPH_CORRECT_LANES * longest); /* verlet_rows' lanes */
  if (rc)
    return sph_error(SPH_ENOMEM, "out of memory for the Verlet list");
  rc = sph_operator_reverse(op, nb, v->cursor);
  if (rc)
    return rc;
  for (int e = 0; e < op->start[nb]; e++) /* b a layer: no transposed entry (verlet_rows writes the others) */
    if (op->reverse[e] < 0)
      op->g_transposed[2 * e] = op->g_transposed[2 * e + 1] = 0.0;
  memcpy(v->x_build, pos, 2 * (size_t)nb * sizeof *pos);
  v->builds++;
  return SPH_OK;
}

/* The pairs of row a within S h_a (R2 = S^2 h_a^2) into the buffers: positions, volumes, the
 * entries in map; the row's g zeroed. Returns their number. */
static size_t verlet_pairs(sph_operator *op, const double *pos, const double *V, int a, double R2, double *xb,
                           double *Vb, int *map)
{
  const int e0 = op->start[a], e1 = op->start[a + 1];
  const double xa0 = pos[2 * a], xa1 = pos[2 * a + 1];
  size_t k = 0;
  for (int e = e0; e < e1; e++) {
    const int j = op->idx[e];
    const double d0 = xa0 - pos[2 * j], d1 = xa1 - pos[2 * j + 1], d2 = d0 * d0 + d1 * d1;
    op->g[2 * e] = op->g[2 * e + 1] = 0.0;
    if (d2 >= R2)
      continue;
    xb[2 * k] = pos[2 * j];
    xb[2 * k + 1] = pos[2 * j + 1];
    Vb[k] = V[j];
    map[k++] = e;
  }
  return k;
}

/* One entry of verlet_rows from the kernel function's w and dwr = (dW/dr) / r at d2 = |r|^2: W and
 * grad W = dwr r within S h (d2 < R2); beyond, W = grad W = 0 and V_b = 0 (the mark verlet_row_store
 * reads: no pair has V_b = 0) */
static inline void verlet_kernel_store(size_t m, double d2, double R2, double w, double dwr, const double *r0,
                                       const double *r1, double *Vb, double *Wt, double *g0, double *g1)
{
  const int within = d2 < R2;
  Vb[m] = within ? Vb[m] : 0.0;
  Wt[m] = within ? w : 0.0;
  g0[m] = within ? dwr * r0[m] : 0.0;
  g1[m] = within ? dwr * r1[m] : 0.0;
}

/* The kernel of the K x SPH_CORRECT_LANES entries of verlet_rows (lane l: 1 / h_l, R2_l = S^2 h_l^2):
 * the cubic spline inline (the loop vectorises), any other kernel function through its table */
static void verlet_kernels(const sph_kernel_type *kf, size_t K, const double *hinv, const double *R2,
                           const double *r0, const double *r1, double *Vb, double *Wt, double *g0, double *g1)
{
  enum { L = SPH_CORRECT_LANES };
  if (kf == &sph_kernel_cubic) {
    for (size_t i = 0; i < K; i++)
SPH_SIMD
      for (int l = 0; l < L; l++) {
        const size_t m = L * i + (size_t)l;
        const double d2 = r0[m] * r0[m] + r1[m] * r1[m];
        double w, dwr;
        sph_kernel_cubic_w_dwr(hinv[l], sqrt(d2), &w, &dwr);
        verlet_kernel_store(m, d2, R2[l], w, dwr, r0, r1, Vb, Wt, g0, g1);
      }
    return;
  }
  for (size_t m = 0; m < L * K; m++) {
    const double d2 = r0[m] * r0[m] + r1[m] * r1[m];
    double w, dwr;
    sph_kernel_w_dwr(kf, hinv[m % L], sqrt(d2), &w, &dwr);
    verlet_kernel_store(m, d2, R2[m % L], w, dwr, r0, r1, Vb, Wt, g0, g1);
  }
}

/* The n entries idx of the list of row a into lane l (entry i at L i + l): r = x_a - x_b, V_b and, with_w
 * (a compile-time constant at each call), w_b (w: 2 per lattice point, the layers' 0). Returns the entry
 * of a itself. */
static inline int verlet_gather(const int *idx, size_t n, int a, int l, const double *pos, const double *V,
                                const double *w, double *r0, double *r1, double *Vb, double *w0, double *w1,
                                const int with_w)
{
  enum { L = SPH_CORRECT_LANES };
  const double xa0 = n ? pos[2 * a] : 0.0, xa1 = n ? pos[2 * a + 1] : 0.0; /* n = 0: a padding lane, a past the lattice */
  int self = 0;
  for (size_t i = 0; i < n; i++) {
    const int j = idx[i];
    self = j == a ? (int)i : self;
    r0[L * i + l] = xa0 - pos[2 * j];
    r1[L * i + l] = xa1 - pos[2 * j + 1];
    Vb[L * i + l] = V[j];
    if (with_w) {
      w0[L * i + l] = w[2 * j];
      w1[L * i + l] = w[2 * j + 1];
    }
  }
  return self;
}

/* Rows a0 <= a < a0 + rows (rows <= SPH_CORRECT_LANES) side by side, entry i of lane l at L i + l (the
 * shorter lists padded with V = 0): r = x_a - x_b, V_b, the kernel function's W and grad W within S h_a
 * (pairs beyond: 0, V_b = 0) in one vectorised pass over every entry of the lists, then the correction of eqs.
 * (1)-(3) of all lanes at once (sph_correct_given_lanes; corrected: 0 leaves the kernel function's),
 * then g, S and the transposed entries g_ba. The same numbers as the pairs compacted one row at a time bit for bit: the kernel's
 * formula per pair is the same and the pairs beyond S h_a and the padding add exact zeros to the sums,
 * which run over each row's entries in order. w (NULL: no G): 2 per lattice point, the layers' 0. Returns the
 * first singular row, or -1. */
static int verlet_rows(sph_operator *op, const double *pos, const double *V, const double *h, double h0,
                       double hinv0, double R20, double S, const sph_kernel_type *kf, int corrected, int a0, int rows, const double *w,
                       double *G, sph_operator_buffers *b)
{
  enum { L = SPH_CORRECT_LANES };
  const size_t C = b->cap / 2; /* entries of the lanes: the buffers hold twice that */
  double *r0 = b->xb, *r1 = b->xb + C, *w0 = b->xb + 2 * C, *w1 = b->xb + 3 * C, *Vb = b->Vb, *Wt = b->Wt;
  double *g0 = b->gW, *g1 = b->gW + C;
  double hinv[L], R2[L];
  int self[L] = {0}; /* the entry of the particle itself in each list */
  size_t K = 0;
  for (int l = 0; l < L; l++) { /* h fixed: 1 / h and S^2 h^2 given */
    const int a = a0 + l;
    const double ha = l < rows && h ? h[a] : h0;
    hinv[l] = h ? 1.0 / ha : hinv0;
    R2[l] = h ? S * S * ha * ha : R20;
    const size_t n = l < rows ? (size_t)(op->start[a + 1] - op->start[a]) : 0;
    K = n > K ? n : K;
  }
  for (int l = 0; l < L; l++) {
    const int a = a0 + l;
    const size_t n = l < rows ? (size_t)(op->start[a + 1] - op->start[a]) : 0;
    const int *idx = l < rows ? op->idx + op->start[a] : NULL;
    self[l] = w ? verlet_gather(idx, n, a, l, pos, V, w, r0, r1, Vb, w0, w1, 1)
                : verlet_gather(idx, n, a, l, pos, V, w, r0, r1, Vb, w0, w1, 0);
    for (size_t i = n; i < K; i++)
      r0[L * i + l] = r1[L * i + l] = Vb[L * i + l] = w0[L * i + l] = w1[L * i + l] = 0.0;
  }
  verlet_kernels(kf, K, hinv, R2, r0, r1, Vb, Wt, g0, g1);
  int bad[L] = {0};
  if (corrected && sph_correct_given_lanes(rows, pos + 2 * a0, K, r0, r1, Vb, Wt, g0, g1, bad))
    for (int l = 0; l < rows; l++)
      if (bad[l])
        return a0 + l;
  /* g_ab = V_b grad W~_b, 0 beyond S h_a (V_b = 0 there) and at the particle itself; S_a their sum in
   * each row's order */
  for (size_t i = 0; i < K; i++)
SPH_SIMD
    for (int l = 0; l < L; l++) {
      const size_t m = L * i + (size_t)l;
      g0[m] = Vb[m] != 0.0 ? Vb[m] * g0[m] : 0.0;
      g1[m] = Vb[m] != 0.0 ? Vb[m] * g1[m] : 0.0;
    }
  for (int l = 0; l < rows; l++)
    g0[L * self[l] + l] = g1[L * self[l] + l] = 0.0;
  double s0[L] = {0}, s1[L] = {0};
  for (size_t i = 0; i < K; i++)
SPH_SIMD
    for (int l = 0; l < L; l++) {
      s0[l] += g0[L * i + l];
      s1[l] += g1[L * i + l];
    }
  if (w) { /* G_a = sum_b w_b (x) g_ab in each row's order */
    double G0[L] = {0}, G1[L] = {0}, G2[L] = {0}, G3[L] = {0};
    for (size_t i = 0; i < K; i++)
SPH_SIMD
      for (int l = 0; l < L; l++) {
        const size_t m = L * i + (size_t)l;
        G0[l] += w0[m] * g0[m]; /* sph_pair_gradient, lane by lane */
        G1[l] += w0[m] * g1[m];
        G2[l] += w1[m] * g0[m];
        G3[l] += w1[m] * g1[m];
      }
    for (int l = 0; l < rows; l++)
      G[4 * (a0 + l)] = G0[l], G[4 * (a0 + l) + 1] = G1[l], G[4 * (a0 + l) + 2] = G2[l], G[4 * (a0 + l) + 3] = G3[l];
  }
  double *gT = op->g_transposed, *g = op->g;
  const int *reverse = op->reverse;
  for (int l = 0; l < rows; l++) { /* the row's entries, and each as the transposed entry of its reverse */
    const int a = a0 + l, e0 = op->start[a], n = op->start[a + 1] - e0;
    for (int i = 0; i < n; i++) {
      const size_t m = L * (size_t)i + (size_t)l;
      const int e = e0 + i, f = reverse[e];
      const double ga0 = g0[m], ga1 = g1[m]; /* loaded once: the stores below may alias them for the compiler */
      g[2 * e] = ga0;
      g[2 * e + 1] = ga1;
      if (f >= 0)
        gT[2 * f] = ga0, gT[2 * f + 1] = ga1;
    }
    op->S[2 * a] = s0[l];
    op->S[2 * a + 1] = s1[l];
  }
  return -1;
}

/* A skipped row a: g_ab = 0, the transposed entries g_ab = 0 in the rows b, S_a = 0, G_a = 0 */
static void verlet_zero_row(sph_operator *op, int a, double *G)
{
  for (int e = op->start[a]; e < op->start[a + 1]; e++) {
    const int f = op->reverse[e];
    op->g[2 * e] = op->g[2 * e + 1] = 0.0;
    if (f >= 0)
      op->g_transposed[2 * f] = op->g_transposed[2 * f + 1] = 0.0;
  }
  op->S[2 * a] = op->S[2 * a + 1] = 0.0;
  if (G)
    G[4 * a] = G[4 * a + 1] = G[4 * a + 2] = G[4 * a + 3] = 0.0;
}

/* verlet_rows on the block of rows a0 <= a < a0 + rows without the skipped ones: each run of consecutive
 * rows kept side by side (the lanes are independent, so the numbers are those of any grouping), the skipped
 * rows zeroed. Returns the first singular row, or -1. */
static int verlet_rows_kept(const unsigned char *skip, sph_operator *op, const double *pos, const double *V,
                            const double *h, double h0, double hinv0, double R20, double S, const sph_kernel_type *kf,
                            int corrected, int a0, int rows, const double *w, double *G, sph_operator_buffers *b)
{
  for (int a = a0; a < a0 + rows;) {
    if (skip[a]) {
      verlet_zero_row(op, a++, G);
      continue;
    }
    int n = 1;
    while (a + n < a0 + rows && !skip[a + n])
      n++;
    const int bad = verlet_rows(op, pos, V, h, h0, hinv0, R20, S, kf, corrected, a, n, w, G, b);
    if (bad >= 0)
      return bad;
    a += n;
  }
  return -1;
}

/* Kernel gradients at the current x_a with the current volumes and row a's smoothing length h_a
 * (gather form): g_ab = V_b grad W~_b(x_a; h_a) and S_a. The kernel function and its gradient with
 * the selection of the neighbours within S h_a, SPH_CORRECT_LANES rows at a time (verlet_rows; eqs.
 * 1-3 then correct them); the FD mode (eq. 4) evaluates the kernel at shifted points itself. */
static int verlet_gradients(sph_verlet *v, const double *pos, const double *V, const double *h, const double *w,
                            double *G)
{
  enum { L = SPH_CORRECT_LANES };
  sph_operator *op = v->op;
  const int nb = op->rows;
  const double fd_dh = v->fd_dh;
  const int given = v->kernel != SPH_KERNEL_CORRECTED_FD, corrected = v->kernel == SPH_KERNEL_CORRECTED;
  const sph_kernel_type *kf = v->kf;
  const double S = kf->support, hinv0 = 1.0 / v->h, R20 = S * S * v->h * v->h;
  int rc = SPH_OK, first = nb; /* first: the lowest particle whose correction is singular */
#pragma omp parallel reduction(max : rc) reduction(min : first) if (nb >= SPH_OMP_MIN)
  {
#ifdef _OPENMP
    sph_operator_buffers *b = &v->work[omp_get_thread_num()];
#else
    sph_operator_buffers *b = &v->work[0];
#endif
    if (given) {
#pragma omp for schedule(static)
      for (int a0 = 0; a0 < nb; a0 += L) {
        const int rows = nb - a0 < L ? nb - a0 : L;
        const int bad = v->skip ? verlet_rows_kept(v->skip, op, pos, V, h, v->h, hinv0, R20, S, kf, corrected, a0, rows, w, G, b)
                                : verlet_rows(op, pos, V, h, v->h, hinv0, R20, S, kf, corrected, a0, rows, w, G, b);
        if (bad >= 0) {
          rc = SPH_ESING;
          first = bad < first ? bad : first;
        }
      }
    } else {
      double *xb = b->xb, *Vb = b->Vb, *Wt = b->Wt, *gW = b->gW;
      int *map = b->nbr;
#pragma omp for schedule(static)
      for (int a = 0; a < nb; a++) {
        if (v->skip && v->skip[a]) {
          verlet_zero_row(op, a, NULL);
          continue;
        }
        const double ha = h ? h[a] : v->h;
        const size_t k = verlet_pairs(op, pos, V, a, S * S * ha * ha, xb, Vb, map);
        if (sph_correct_eval(v->kernel, kf, ha, fd_dh, pos + 2 * a, k, xb, Vb, Wt, gW)) {
          rc = SPH_ESING;
          first = a < first ? a : first;
          continue;
        }
        double s0 = 0, s1 = 0;
        for (size_t i = 0; i < k; i++) {
          const int e = map[i];
          if (op->idx[e] == a)
            continue;
          op->g[2 * e] = Vb[i] * gW[2 * i];
          op->g[2 * e + 1] = Vb[i] * gW[2 * i + 1];
          s0 += op->g[2 * e];
          s1 += op->g[2 * e + 1];
        }
        op->S[2 * a] = s0;
        op->S[2 * a + 1] = s1;
      }
    }
  }
  if (rc) {
    const double *X = v->lat->X + 2 * first, *x = pos + 2 * first;
    return sph_error(rc, "singular kernel correction in the current configuration at particle %d, reference "
                     "position (%g, %g), current (%g, %g), h = %g (too few neighbours within the support)", first, X[0], X[1],
                     x[0], x[1], h ? h[first] : v->h);
  }
  if (given) /* verlet_rows wrote the transposed entries and G */
    return SPH_OK;
  sph_operator_fill_transposed(op);
  if (w)
#pragma omp parallel for schedule(static) if (nb >= SPH_OMP_MIN)
    for (int a = 0; a < nb; a++) {
      double Ga[4] = {0, 0, 0, 0};
      for (int e = op->start[a]; e < op->start[a + 1]; e++) {
        const int j = op->idx[e];
        if (j < nb) /* a layer: at rest */
          sph_pair_gradient(w[2 * j], w[2 * j + 1], op->g[2 * e], op->g[2 * e + 1], Ga);
      }
      G[4 * a] = Ga[0], G[4 * a + 1] = Ga[1], G[4 * a + 2] = Ga[2], G[4 * a + 3] = Ga[3];
    }
  return SPH_OK;
}

void sph_verlet_gradient(sph_verlet *v, const double *w, double *G)
{
  const sph_operator *op = v->op;
  const int nb = op->rows;
  if (v->lat->n > nb) { /* the layers' w = 0, as in sph_verlet_update */
    memcpy(v->w_all, w, 2 * (size_t)nb * sizeof *w);
    w = v->w_all;
  }
#pragma omp parallel for schedule(static) if (nb >= SPH_OMP_MIN)
  for (int a = 0; a < nb; a++)
    sph_operator_row_gradient(op, w, a, G + 4 * a);
}

int sph_verlet_update(sph_verlet *v, const double *pos, const double *V, const double *h, const double *w, double *G)
{
  const int nb = v->op->rows;
  /* the list of a holds every point within S h_a^build + skin at the build (at least); two points
   * have come closer by at most 2 moved since, so it holds every point within S h_a now while
   * 2 moved + S (h_a - h_a^build) <= skin */
  double moved2 = 0, grown = 0; /* the largest squared displacement, then one square root */
  const int built = v->builds > 0;
#pragma omp parallel for schedule(static) reduction(max : moved2, grown) if (built && nb >= SPH_OMP_MIN)
  for (int a = 0; a < (built ? nb : 0); a++) {
    const double d0 = pos[2 * a] - v->x_build[2 * a], d1 = pos[2 * a + 1] - v->x_build[2 * a + 1];
    const double d2 = d0 * d0 + d1 * d1;
    moved2 = d2 > moved2 ? d2 : moved2;
    if (h) {
      const double g = h[a] - v->h_build[a];
      grown = g > grown ? g : grown;
    }
  }
  const int stale = v->builds == 0 || 2.0 * sqrt(moved2) + v->kf->support * grown > v->skin;
  int rc = stale ? verlet_build(v, pos, h) : SPH_OK;
#ifdef _OPENMP
  if (!rc && omp_get_max_threads() > v->threads) { /* more threads than at the build: more buffer sets */
    const int t0 = v->threads, t1 = omp_get_max_threads();
    sph_operator_buffers *w = realloc(v->work, (size_t)t1 * sizeof *w);
    if (!w)
      return sph_error(SPH_ENOMEM, "out of memory for the Verlet list");
    memset(w + t0, 0, (size_t)(t1 - t0) * sizeof *w);
    v->work = w;
    v->threads = t1;
    for (int t = t0; t < t1 && !rc; t++)
      rc = sph_operator_buffers_reserve(&w[t], w[0].cap);
    if (rc)
      return sph_error(SPH_ENOMEM, "out of memory for the Verlet list");
  }
#endif
  if (rc)
    return rc;
  if (w && v->lat->n > nb) { /* the layers at rest: w = 0 there, so that the lanes gather without a test */
    memcpy(v->w_all, w, 2 * (size_t)nb * sizeof *w);
    w = v->w_all;
  }
  return verlet_gradients(v, pos, V, h, w, G);
}
