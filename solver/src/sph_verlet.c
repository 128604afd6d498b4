#include "sph_verlet.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sph_cells.h"
#include "sph_error.h"
#include "sph_kernel.h"
#include "sph_parallel.h"

#ifdef _OPENMP
#include <omp.h>
#endif

struct sph_verlet {
  sph_operator *op;
  const sph_lattice *lat;
  enum sph_kernel_mode kernel;
  const sph_kernel_type *kf; /* the kernel function; its support S */
  double h, fd_dh, skin; /* h: the fixed smoothing length; skin: absolute distance */
  double *x_build;       /* body positions at the last build, 2 nb */
  double *h_build;       /* each row's smoothing length at the last build, nb */
  long builds;
  int threads;              /* buffer sets in work */
  sph_operator_buffers *work; /* one set per thread, sized to the longest list */
};

void sph_verlet_free(sph_verlet *v)
{
  if (!v)
    return;
  sph_operator_free(v->op);
  free(v->x_build);
  free(v->h_build);
  for (int t = 0; v->work && t < v->threads; t++)
    sph_operator_buffers_free(&v->work[t]);
  free(v->work);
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
#ifdef _OPENMP
  v->threads = omp_get_max_threads();
#else
  v->threads = 1;
#endif
  v->work = calloc((size_t)v->threads, sizeof *v->work);
  if (!v->op || !v->op->start || !v->op->S || !v->x_build || !v->h_build || !v->work) {
    sph_error(SPH_ENOMEM, "out of memory for the rate form");
    sph_verlet_free(v);
    return NULL;
  }
  return v;
}

const sph_operator *sph_verlet_operator(const sph_verlet *v) { return v->op; }
long sph_verlet_builds(const sph_verlet *v) { return v->builds; }

/* Verlet list: every lattice point b within S max(h_a, h_b) + skin of body particle a at the
 * current positions (h_b = h_a for a fixed layer point; the particle itself included: it enters the
 * kernel sums), so that b is in the list of a exactly when a is in the list of b and the force can
 * gather the transposed entries; the reverse entries, and the evaluation buffers sized to the
 * longest list. h: each row's smoothing length, NULL: the fixed h. */
static int verlet_build(sph_verlet *v, const double *pos, const double *h)
{
  const int nb = v->lat->n_body, n = v->lat->n;
  sph_operator *op = v->op;
  double hmax = 0;
  for (int a = 0; a < nb; a++) {
    v->h_build[a] = h ? h[a] : v->h;
    hmax = fmax(hmax, v->h_build[a]);
  }
  const double R = v->kf->support * hmax + v->skin;
  sph_cells *cells = sph_cells_alloc((size_t)n, pos, R);
  if (!cells)
    return sph_error(SPH_ENOMEM, "out of memory building the Verlet list");
  size_t total = 0, longest = 0;
  for (int a = 0; a < nb; a++) { /* the candidates within R */
    op->start[a] = (int)total;
    total += sph_cells_query(cells, pos + 2 * a, 0, NULL);
  }
  op->start[nb] = (int)total;
  int rc = SPH_OK;
  if (total > op->cap) /* a quarter more: fewer reallocations as the body deforms */
    rc = sph_operator_reserve(op, total + total / 4);
  if (rc) {
    sph_cells_free(cells);
    return sph_error(SPH_ENOMEM, "out of memory for the Verlet list");
  }
  for (int a = 0; a < nb; a++)
    sph_cells_query(cells, pos + 2 * a, (size_t)(op->start[a + 1] - op->start[a]), op->idx + op->start[a]);
  sph_cells_free(cells);
  size_t kept = 0; /* each list filtered to its pairs, in place (rows only move towards the front) */
  for (int a = 0; a < nb; a++) {
    const int e0 = op->start[a], e1 = op->start[a + 1];
    op->start[a] = (int)kept;
    for (int e = e0; e < e1; e++) {
      const int j = op->idx[e];
      const double d0 = pos[2 * j] - pos[2 * a], d1 = pos[2 * j + 1] - pos[2 * a + 1];
      const double r = v->kf->support * (j < nb ? fmax(v->h_build[a], v->h_build[j]) : v->h_build[a]) + v->skin;
      if (d0 * d0 + d1 * d1 < r * r)
        op->idx[kept++] = j;
    }
    longest = kept - (size_t)op->start[a] > longest ? kept - (size_t)op->start[a] : longest;
  }
  op->start[nb] = (int)kept;
  for (int t = 0; t < v->threads && !rc; t++)
    rc = sph_operator_buffers_reserve(&v->work[t], longest);
  if (rc)
    return sph_error(SPH_ENOMEM, "out of memory for the Verlet list");
  /* each list in index order, so that the sums over pairs within S h do not depend on the skin */
  for (int a = 0; a < nb; a++)
    sph_operator_sort_row(op->idx + op->start[a], (size_t)(op->start[a + 1] - op->start[a]));
  for (int a = 0; a < nb; a++)
    for (int e = op->start[a]; e < op->start[a + 1]; e++) {
      const int b = op->idx[e];
      int f = -1;
      for (int i = b < nb ? op->start[b] : 0; b < nb && i < op->start[b + 1] && f < 0; i++)
        f = op->idx[i] == a ? i : -1;
      op->reverse[e] = f;
    }
  memcpy(v->x_build, pos, 2 * (size_t)nb * sizeof *pos);
  v->builds++;
  return SPH_OK;
}

/* The pairs of row a within S h_a (R2 = S^2 h_a^2) into the buffers: positions, volumes, the
 * entries in map; with given, the kernel function's W_b(x_a) and grad W_b(x_a) = (dW/dr / r)
 * (x_a - x_b) too; the row's g zeroed. Returns their number. Inline, called with kf the literal
 * cubic spline or the table entry: the default's pass keeps the spline inline, no test per pair. */
static inline size_t verlet_pairs(sph_operator *op, const double *pos, const double *V, int a, double hinv, double R2,
                                  const sph_kernel_type *kf, int given, double *xb, double *Vb, double *Wt, double *gW,
                                  int *map)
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
    if (given) {
      double dwr;
      sph_kernel_w_dwr(kf, hinv, sqrt(d2), &Wt[k], &dwr);
      gW[2 * k] = dwr * d0;
      gW[2 * k + 1] = dwr * d1;
    }
    map[k++] = e;
  }
  return k;
}

/* Kernel gradients at the current x_a with the current volumes and row a's smoothing length h_a
 * (gather form): g_ab = V_b grad W~_b(x_a; h_a) and S_a. The spline and its gradient in the pass
 * that selects the neighbours within S h_a (eqs. 1-3 then correct them); the FD mode (eq. 4)
 * evaluates the kernel at shifted points itself. */
static int verlet_gradients(sph_verlet *v, const double *pos, const double *V, const double *h)
{
  sph_operator *op = v->op;
  const int nb = op->rows;
  const double fd_dh = v->fd_dh;
  const int given = v->kernel != SPH_KERNEL_CORRECTED_FD;
  const sph_kernel_type *kf = v->kf;
  const double S = kf->support;
  const int cubic = kf == &sph_kernel_cubic;
  int rc = SPH_OK, first = nb; /* first: the lowest particle whose correction is singular */
#pragma omp parallel reduction(max : rc) reduction(min : first) if (nb >= SPH_OMP_MIN)
  {
#ifdef _OPENMP
    sph_operator_buffers *b = &v->work[omp_get_thread_num()];
#else
    sph_operator_buffers *b = &v->work[0];
#endif
    double *xb = b->xb, *Vb = b->Vb, *Wt = b->Wt, *gW = b->gW;
    int *map = b->nbr;
#pragma omp for schedule(static)
    for (int a = 0; a < nb; a++) {
      const double ha = h ? h[a] : v->h, hinv = 1.0 / ha, R2 = S * S * ha * ha;
      const size_t k = cubic ? verlet_pairs(op, pos, V, a, hinv, R2, &sph_kernel_cubic, given, xb, Vb, Wt, gW, map)
                             : verlet_pairs(op, pos, V, a, hinv, R2, kf, given, xb, Vb, Wt, gW, map);
      const int bad = !given                                 ? sph_correct_eval(v->kernel, kf, ha, fd_dh, pos + 2 * a, k, xb, Vb, Wt, gW)
                      : v->kernel == SPH_KERNEL_CORRECTED ? sph_correct_given(pos + 2 * a, k, xb, Vb, Wt, gW)
                                                          : SPH_OK;
      if (bad) {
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
  if (rc) {
    const double *X = v->lat->X + 2 * first, *x = pos + 2 * first;
    return sph_error(rc, "singular kernel correction in the current configuration at particle %d, reference "
                     "position (%g, %g), current (%g, %g), h = %g (too few neighbours within the support)", first, X[0], X[1],
                     x[0], x[1], h ? h[first] : v->h);
  }
  sph_operator_fill_transposed(op);
  return SPH_OK;
}

int sph_verlet_update(sph_verlet *v, const double *pos, const double *V, const double *h)
{
  const int nb = v->op->rows;
  /* the list of a holds every point within S h_a^build + skin at the build (at least); two points
   * have come closer by at most 2 moved since, so it holds every point within S h_a now while
   * 2 moved + S (h_a - h_a^build) <= skin */
  double moved = 0, grown = 0;
  for (int a = 0; a < nb && v->builds > 0; a++) {
    moved = fmax(moved, hypot(pos[2 * a] - v->x_build[2 * a], pos[2 * a + 1] - v->x_build[2 * a + 1]));
    if (h)
      grown = fmax(grown, h[a] - v->h_build[a]);
  }
  const int stale = v->builds == 0 || 2.0 * moved + v->kf->support * grown > v->skin;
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
  return rc ? rc : verlet_gradients(v, pos, V, h);
}
