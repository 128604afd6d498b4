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
  int transposed;           /* the rows' evaluation stores g_transposed (sph_verlet_transposed) */
  int threads;              /* buffer sets in work */
  sph_operator_buffers *work; /* one set per thread, sized to the longest list */
  int reach;                /* the largest |b - a| over the rows' body entries b, at the last build */
  /* The inputs of the rows' evaluation, from sph_verlet_prepare (in_w: the layers' 0 after the body's) */
  const double *in_pos, *in_V, *in_h, *in_w;
  double *in_G;
  int nlists;               /* entries of lists */
  verlet_lists *lists;      /* verlet_build's: one per thread of its parallel region */
  /* The staleness test's grid (verlet_grid_set): square cells of side grid_side over every lattice point's
   * position at the last build, grid_nx x grid_ny of them (0: none) */
  int grid_nx, grid_ny;
  double grid_side;
  int *grid_cell;    /* each lattice point's cell, n */
  double *grid_stat; /* per cell (VERLET_GRID_STATS): the box of its points' displacements */
  size_t grid_cap;   /* the cells grid_stat has room for */
};

/* grid_stat per cell: the lowest and highest d0 and d1 */
enum { VERLET_GRID_STATS = 4 };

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
  free(v->grid_cell);
  free(v->grid_stat);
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
  v->transposed = 1;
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
  v->grid_cell = malloc((size_t)l->n * sizeof *v->grid_cell);
#ifdef _OPENMP
  v->threads = omp_get_max_threads();
#else
  v->threads = 1;
#endif
  v->work = calloc((size_t)v->threads, sizeof *v->work);
  if (!v->op || !v->op->start || !v->op->S || !v->x_build || !v->h_build || !v->w_all || !v->cursor || !v->grid_cell ||
      !v->work) {
    sph_error(SPH_ENOMEM, "out of memory for the rate form");
    sph_verlet_free(v);
    return NULL;
  }
  return v;
}

void sph_verlet_skip(sph_verlet *v, const unsigned char *skip) { v->skip = skip; }
void sph_verlet_transposed(sph_verlet *v, int store) { v->transposed = store != 0; }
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

/* The staleness test's grid over the n lattice points at pos (finite: verlet_build): cells of side D from the
 * lower left corner of their box, each point's cell in grid_cell; none (grid_nx = 0) where there would be more
 * cells than points */
static int verlet_grid_set(sph_verlet *v, const double *pos, int n, double D)
{
  double lo0 = INFINITY, hi0 = -INFINITY, lo1 = INFINITY, hi1 = -INFINITY;
  for (int j = 0; j < n; j++) {
    lo0 = fmin(lo0, pos[2 * j]), hi0 = fmax(hi0, pos[2 * j]);
    lo1 = fmin(lo1, pos[2 * j + 1]), hi1 = fmax(hi1, pos[2 * j + 1]);
  }
  v->grid_nx = v->grid_ny = 0;
  const double ex = (hi0 - lo0) / D, ey = (hi1 - lo1) / D;
  if (!(ex < n && ey < n && (floor(ex) + 1.0) * (floor(ey) + 1.0) <= n))
    return SPH_OK;
  const int nx = (int)ex + 1, ny = (int)ey + 1;
  const size_t cells = (size_t)nx * (size_t)ny;
  if (cells > v->grid_cap) {
    double *stat = realloc(v->grid_stat, VERLET_GRID_STATS * cells * sizeof *stat);
    if (!stat)
      return sph_error(SPH_ENOMEM, "out of memory building the Verlet list");
    v->grid_stat = stat, v->grid_cap = cells;
  }
  for (int j = 0; j < n; j++) {
    const int i0 = (int)((pos[2 * j] - lo0) / D), i1 = (int)((pos[2 * j + 1] - lo1) / D);
    v->grid_cell[j] = (i1 < ny ? i1 : ny - 1) * nx + (i0 < nx ? i0 : nx - 1);
  }
  v->grid_nx = nx, v->grid_ny = ny, v->grid_side = D;
  return SPH_OK;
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
  const int nt_max = sph_parallel_threads(nb);
  if (nt_max > v->nlists) {
    verlet_lists *l = realloc(v->lists, (size_t)nt_max * sizeof *l);
    if (!l)
      return sph_error(SPH_ENOMEM, "out of memory building the Verlet list");
    memset(l + v->nlists, 0, (size_t)(nt_max - v->nlists) * sizeof *l);
    v->lists = l, v->nlists = nt_max;
  }
  for (int j = 0; j < n; j++) /* the cells and the staleness grid take every position as a number */
    if (!isfinite(pos[2 * j]) || !isfinite(pos[2 * j + 1]))
      return sph_error(SPH_ENAN, "NaN/Inf in the current position of particle %d (reference (%g, %g)) at a build of "
                       "the Verlet list", j, v->lat->X[2 * j], v->lat->X[2 * j + 1]);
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
  for (int e = 0; v->transposed && e < op->start[nb]; e++) /* b a layer: no transposed entry (verlet_rows writes the others) */
    if (op->reverse[e] < 0)
      op->g_transposed[2 * e] = op->g_transposed[2 * e + 1] = 0.0;
  v->reach = 0;
  for (int a = 0; a < nb; a++)
    for (int e = op->start[a]; e < op->start[a + 1]; e++) {
      const int d = op->idx[e] < nb ? abs(op->idx[e] - a) : 0;
      v->reach = d > v->reach ? d : v->reach;
    }
  memcpy(v->x_build, pos, 2 * (size_t)nb * sizeof *pos);
  rc = verlet_grid_set(v, pos, n, 2.0 * R);
  if (rc)
    return rc;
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
                       double *G, int transposed, sph_operator_buffers *b)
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
  for (int l = 0; l < rows; l++) { /* the row's entries, and with transposed each as the transposed entry of its reverse */
    const int a = a0 + l, e0 = op->start[a], n = op->start[a + 1] - e0;
    if (!transposed)
      for (int i = 0; i < n; i++) {
        const size_t m = L * (size_t)i + (size_t)l;
        g[2 * (e0 + i)] = g0[m];
        g[2 * (e0 + i) + 1] = g1[m];
      }
    for (int i = 0; transposed && i < n; i++) {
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

/* A skipped row a: g_ab = 0, with transposed the transposed entries g_ab = 0 in the rows b, S_a = 0, G_a = 0 */
static void verlet_zero_row(sph_operator *op, int a, double *G, int transposed)
{
  for (int e = op->start[a]; e < op->start[a + 1]; e++) {
    const int f = transposed ? op->reverse[e] : -1;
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
                            int corrected, int a0, int rows, const double *w, double *G, int transposed,
                            sph_operator_buffers *b)
{
  for (int a = a0; a < a0 + rows;) {
    if (skip[a]) {
      verlet_zero_row(op, a++, G, transposed);
      continue;
    }
    int n = 1;
    while (a + n < a0 + rows && !skip[a + n])
      n++;
    const int bad = verlet_rows(op, pos, V, h, h0, hinv0, R20, S, kf, corrected, a, n, w, G, transposed, b);
    if (bad >= 0)
      return bad;
    a += n;
  }
  return -1;
}

/* Rows lo <= a < hi of the given kernel (corrected or standard) with the inputs of sph_verlet_prepare, by
 * blocks of SPH_CORRECT_LANES rows on the buffers b (any blocks give the same numbers): returns the lowest
 * singular row, or -1 */
static int verlet_rows_range(const sph_verlet *v, sph_operator_buffers *b, int lo, int hi)
{
  enum { L = SPH_CORRECT_LANES };
  const int corrected = v->kernel == SPH_KERNEL_CORRECTED;
  const sph_kernel_type *kf = v->kf;
  const double S = kf->support, hinv0 = 1.0 / v->h, R20 = S * S * v->h * v->h;
  int first = -1;
  for (int a0 = lo; a0 < hi; a0 += L) {
    const int rows = hi - a0 < L ? hi - a0 : L;
    const int bad = v->skip ? verlet_rows_kept(v->skip, v->op, v->in_pos, v->in_V, v->in_h, v->h, hinv0, R20, S, kf,
                                               corrected, a0, rows, v->in_w, v->in_G, v->transposed, b)
                            : verlet_rows(v->op, v->in_pos, v->in_V, v->in_h, v->h, hinv0, R20, S, kf, corrected, a0,
                                          rows, v->in_w, v->in_G, v->transposed, b);
    first = first < 0 ? bad : first;
  }
  return first;
}

int sph_verlet_singular(const sph_verlet *v, int a)
{
  const double *X = v->lat->X + 2 * a, *x = v->in_pos + 2 * a;
  return sph_error(SPH_ESING, "singular kernel correction in the current configuration at particle %d, reference "
                   "position (%g, %g), current (%g, %g), h = %g (too few neighbours within the support)", a, X[0], X[1],
                   x[0], x[1], v->in_h ? v->in_h[a] : v->h);
}

/* Kernel gradients at the current x_a with the current volumes and row a's smoothing length h_a
 * (gather form): g_ab = V_b grad W~_b(x_a; h_a) and S_a. The kernel function and its gradient with
 * the selection of the neighbours within S h_a, SPH_CORRECT_LANES rows at a time (verlet_rows; eqs.
 * 1-3 then correct them); the FD mode (eq. 4) evaluates the kernel at shifted points itself. */
static int verlet_gradients(sph_verlet *v)
{
  enum { L = SPH_CORRECT_LANES };
  sph_operator *op = v->op;
  const int nb = op->rows;
  const double fd_dh = v->fd_dh, *pos = v->in_pos, *V = v->in_V, *h = v->in_h, *w = v->in_w;
  double *G = v->in_G;
  const int given = v->kernel != SPH_KERNEL_CORRECTED_FD;
  const sph_kernel_type *kf = v->kf;
  const double S = kf->support;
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
        const int bad = verlet_rows_range(v, b, a0, nb - a0 < L ? nb : a0 + L);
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
          verlet_zero_row(op, a, NULL, 1);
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
  if (rc)
    return sph_verlet_singular(v, first);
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

/* A bound on |d_a - d_b| over the pairs in the same or neighbouring cells of the grid: with c_k the centre of the
 * box of the displacements of the points of cell k and rho_k half its diagonal (>= |d - c_k| in it),
 * |d_a - d_b| <= rho_k + rho_k' + |c_k - c_k'| for a in k and b in k'; returns the largest over the cells k and
 * k' = k or a neighbour */
static double verlet_grid_moved(sph_verlet *v, const double *pos)
{
  enum { K = VERLET_GRID_STATS };
  const int nb = v->op->rows, n = v->lat->n, nx = v->grid_nx, ny = v->grid_ny;
  const int *cell = v->grid_cell;
  double *st = v->grid_stat;
  for (int k = 0; k < nx * ny; k++)
    st[K * k] = st[K * k + 2] = INFINITY, st[K * k + 1] = st[K * k + 3] = -INFINITY;
  for (int j = 0; j < n; j++) {
    const double d0 = j < nb ? pos[2 * j] - v->x_build[2 * j] : 0.0; /* the layers at rest */
    const double d1 = j < nb ? pos[2 * j + 1] - v->x_build[2 * j + 1] : 0.0;
    double *b = st + K * cell[j];
    b[0] = d0 < b[0] ? d0 : b[0], b[1] = d0 > b[1] ? d0 : b[1];
    b[2] = d1 < b[2] ? d1 : b[2], b[3] = d1 > b[3] ? d1 : b[3];
  }
  double bound = 0.0;
  static const int next[5][2] = {{0, 0}, {1, 0}, {-1, 1}, {0, 1}, {1, 1}}; /* each neighbouring pair once */
  for (int k1 = 0; k1 < ny; k1++)
    for (int k0 = 0; k0 < nx; k0++) {
      const double *b = st + K * (k1 * nx + k0);
      if (!(b[0] <= b[1])) /* an empty cell */
        continue;
      const double rb = 0.5 * sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]));
      for (int q = 0; q < 5; q++) {
        const int i0 = k0 + next[q][0], i1 = k1 + next[q][1];
        if (i0 < 0 || i0 >= nx || i1 >= ny)
          continue;
        const double *c = st + K * (i1 * nx + i0);
        if (!(c[0] <= c[1]))
          continue;
        const double rc = 0.5 * sqrt((c[1] - c[0]) * (c[1] - c[0]) + (c[3] - c[2]) * (c[3] - c[2]));
        const double m0 = 0.5 * (b[0] + b[1] - c[0] - c[1]), m1 = 0.5 * (b[2] + b[3] - c[2] - c[3]);
        const double pair = rb + rc + sqrt(m0 * m0 + m1 * m1);
        bound = pair > bound ? pair : bound;
      }
    }
  return bound;
}

int sph_verlet_prepare(sph_verlet *v, const double *pos, const double *V, const double *h, const double *w, double *G)
{
  const int nb = v->op->rows;
  /* A point b not in the list of a was at least S max(h_a, h_b)^build + skin from it at the build, and the
   * two have come closer since by at most |d_a - d_b| (d: the displacements since the build), so the list
   * holds every point within S max(h_a, h_b) now while |d_a - d_b| + S grown <= skin over such pairs
   * (grown: the largest growth of h_a). |d_a - d_b| <= 2 moved, moved = max |d - c| for any c: half the
   * diagonal of the d's box with c its centre (the layers' d = 0 in it). Where that bound fails: the pairs at
   * least grid_side apart at the build need 2 moved + S h_max <= grid_side, the others lie in the same or
   * neighbouring cells of the grid, whose bound (verlet_grid_moved) then takes the place of 2 moved. */
  double lo0 = 0, hi0 = 0, lo1 = 0, hi1 = 0, grown = 0, hmax = 0; /* the box of the d's */
  const int built = v->builds > 0, layers = v->lat->n > nb;
  if (built && !layers) {
    lo0 = hi0 = pos[0] - v->x_build[0];
    lo1 = hi1 = pos[1] - v->x_build[1];
  }
#pragma omp parallel for schedule(static) reduction(min : lo0, lo1) reduction(max : hi0, hi1, grown, hmax) \
  if (built && nb >= SPH_OMP_MIN)
  for (int a = 0; a < (built ? nb : 0); a++) {
    const double d0 = pos[2 * a] - v->x_build[2 * a], d1 = pos[2 * a + 1] - v->x_build[2 * a + 1];
    lo0 = d0 < lo0 ? d0 : lo0, hi0 = d0 > hi0 ? d0 : hi0;
    lo1 = d1 < lo1 ? d1 : lo1, hi1 = d1 > hi1 ? d1 : hi1;
    if (h) {
      const double g = h[a] - v->h_build[a];
      grown = g > grown ? g : grown;
      hmax = h[a] > hmax ? h[a] : hmax;
    }
  }
  const double S = v->kf->support, moved = 0.5 * sqrt((hi0 - lo0) * (hi0 - lo0) + (hi1 - lo1) * (hi1 - lo1));
  int stale = !built;
  if (built && 2.0 * moved + S * grown > v->skin)
    stale = !v->grid_nx || !(2.0 * moved + S * (h ? hmax : v->h) <= v->grid_side) ||
            !(verlet_grid_moved(v, pos) + S * grown <= v->skin);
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
  v->in_pos = pos, v->in_V = V, v->in_h = h, v->in_w = w, v->in_G = G;
  return SPH_OK;
}

int sph_verlet_update(sph_verlet *v, const double *pos, const double *V, const double *h, const double *w, double *G)
{
  const int rc = sph_verlet_prepare(v, pos, V, h, w, G);
  return rc ? rc : verlet_gradients(v);
}

int sph_verlet_rows_apart(const sph_verlet *v) { return v->kernel != SPH_KERNEL_CORRECTED_FD; }
int sph_verlet_reach(const sph_verlet *v) { return v->reach; }

int sph_verlet_rows(sph_verlet *v, int lo, int hi)
{
#ifdef _OPENMP
  sph_operator_buffers *b = &v->work[omp_get_thread_num()];
#else
  sph_operator_buffers *b = &v->work[0];
#endif
  return verlet_rows_range(v, b, lo, hi);
}
