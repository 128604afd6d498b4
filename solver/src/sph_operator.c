#include "sph_operator.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sph_cells.h"
#include "sph_error.h"
#include "sph_kernel.h"
#include "sph_rk3.h"

#ifdef _OPENMP
#include <omp.h>
#endif

void sph_operator_free(sph_operator *op)
{
  if (!op)
    return;
  free(op->start);
  free(op->idx);
  free(op->g);
  free(op->g_transposed);
  free(op->reverse);
  free(op->upper);
  free(op->S);
  free(op);
}

/* index order: contiguous memory access, and the pairs b > a at the end of the row */
static void operator_sort(int *l, size_t len)
{
  for (size_t i = 1; i < len; i++)
    for (size_t j = i; j > 0 && l[j - 1] > l[j]; j--) {
      const int t = l[j];
      l[j] = l[j - 1];
      l[j - 1] = t;
    }
}

/* room for total entries: idx, g, g_transposed, reverse */
static int operator_reserve(sph_operator *op, size_t total)
{
  if (total <= op->cap && op->idx)
    return SPH_OK;
  free(op->idx);
  free(op->g);
  free(op->g_transposed);
  free(op->reverse);
  op->cap = total ? total : 1;
  op->idx = malloc(op->cap * sizeof *op->idx);
  op->g = malloc(2 * op->cap * sizeof *op->g);
  op->g_transposed = malloc(2 * op->cap * sizeof *op->g_transposed);
  op->reverse = malloc(op->cap * sizeof *op->reverse);
  if (!op->idx || !op->g || !op->g_transposed || !op->reverse) {
    op->cap = 0;
    return SPH_ENOMEM;
  }
  return SPH_OK;
}

/* reverse of every entry; SPH_EINVAL if a body pair is listed one way only */
static int operator_transpose(sph_operator *op, int nb)
{
  for (int a = 0; a < nb; a++)
    for (int e = op->start[a]; e < op->start[a + 1]; e++) {
      const int b = op->idx[e];
      int f = -1;
      if (b < nb) {
        for (f = op->start[b]; f < op->start[b + 1] && op->idx[f] != a; f++)
          ;
        if (f == op->start[b + 1])
          return sph_error(SPH_EINVAL, "asymmetric neighbour lists at particles %d and %d", a, b);
      }
      op->reverse[e] = f;
    }
  return SPH_OK;
}

static void operator_fill_transposed(sph_operator *op, int nb)
{
#pragma omp parallel for schedule(static) if (nb >= SPH_OMP_MIN)
  for (int a = 0; a < nb; a++)
    for (int e = op->start[a]; e < op->start[a + 1]; e++) {
      const int f = op->reverse[e];
      op->g_transposed[2 * e] = f >= 0 ? op->g[2 * f] : 0.0;
      op->g_transposed[2 * e + 1] = f >= 0 ? op->g[2 * f + 1] : 0.0;
    }
}

/* the neighbour buffers of one kernel evaluation: positions, volumes, W~, grad W~, entry map */
typedef struct {
  size_t cap;
  double *xb, *Vb, *Wt, *gW;
  int *nbr;
} operator_buffers;

static int buffers_reserve(operator_buffers *b, size_t cap)
{
  if (cap <= b->cap)
    return SPH_OK;
  free(b->xb), free(b->Vb), free(b->Wt), free(b->gW), free(b->nbr);
  b->cap = cap;
  b->xb = malloc(2 * cap * sizeof *b->xb), b->Vb = malloc(cap * sizeof *b->Vb), b->Wt = malloc(cap * sizeof *b->Wt);
  b->gW = malloc(2 * cap * sizeof *b->gW), b->nbr = malloc(cap * sizeof *b->nbr);
  if (!b->xb || !b->Vb || !b->Wt || !b->gW || !b->nbr) {
    b->cap = 0;
    return SPH_ENOMEM;
  }
  return SPH_OK;
}

static void buffers_free(operator_buffers *b)
{
  free(b->xb), free(b->Vb), free(b->Wt), free(b->gW), free(b->nbr);
  b->cap = 0;
}

/* Neighbours of every body particle (within 2h, all lattice points); corrected kernel gradients
 * at X_a; entries kept for body neighbours b != a, the rest enters S_a only. */
sph_operator *sph_operator_reference_alloc(const sph_lattice *l, enum sph_kernel_mode kernel, double h, double fd_dh)
{
  const int nb = l->n_body;
  sph_operator *op = calloc(1, sizeof *op);
  sph_cells *cells = sph_cells_alloc((size_t)l->n, l->X, SPH_KERNEL_SUPPORT * h);
  operator_buffers buf = {0};
  if (op) {
    op->rows = nb;
    op->start = malloc(((size_t)nb + 1) * sizeof *op->start);
    op->upper = malloc(((size_t)nb + 1) * sizeof *op->upper);
    op->S = malloc(2 * (size_t)nb * sizeof *op->S);
  }
  int rc = (!op || !cells || !op->start || !op->upper || !op->S || buffers_reserve(&buf, 64)) ? SPH_ENOMEM : SPH_OK;
  size_t total = 0;
  for (int a = 0; a < nb && !rc; a++) { /* row lengths */
    op->start[a] = (int)total;
    size_t k = sph_cells_query(cells, l->X + 2 * a, 0, NULL);
    if (k > buf.cap && buffers_reserve(&buf, 2 * k))
      rc = SPH_ENOMEM;
    else
      k = sph_cells_query(cells, l->X + 2 * a, buf.cap, buf.nbr);
    for (size_t i = 0; i < k && !rc; i++)
      total += buf.nbr[i] < nb && buf.nbr[i] != a;
  }
  if (!rc) {
    op->start[nb] = (int)total;
    rc = operator_reserve(op, total);
  }
  size_t e = 0;
  for (int a = 0; a < nb && !rc; a++) {
    const size_t k = sph_cells_query(cells, l->X + 2 * a, buf.cap, buf.nbr);
    int *nbr = buf.nbr;
    double *xb = buf.xb, *Vb = buf.Vb, *gW = buf.gW;
    operator_sort(nbr, k);
    for (size_t i = 0; i < k; i++) {
      xb[2 * i] = l->X[2 * nbr[i]];
      xb[2 * i + 1] = l->X[2 * nbr[i] + 1];
      Vb[i] = l->V[nbr[i]];
    }
    rc = sph_correct_eval(kernel, h, fd_dh, l->X + 2 * a, k, xb, Vb, buf.Wt, gW);
    if (rc) {
      rc = sph_error(rc, "particle %d at (%g, %g): %s", a, l->X[2 * a], l->X[2 * a + 1], sph_error_message());
      break;
    }
    op->S[2 * a] = op->S[2 * a + 1] = 0.0;
    for (size_t i = 0; i < k; i++) {
      const int b = nbr[i];
      if (b == a)
        continue;
      const double g0 = Vb[i] * gW[2 * i], g1 = Vb[i] * gW[2 * i + 1];
      op->S[2 * a] += g0; /* S_a = sum_{b != a} V_b grad W~_b(X_a) */
      op->S[2 * a + 1] += g1;
      if (b >= nb)
        continue;
      op->idx[e] = b;
      op->g[2 * e] = g0;
      op->g[2 * e + 1] = g1;
      e++;
    }
  }
  if (!rc)
    rc = operator_transpose(op, nb);
  for (int a = 0; a < nb && !rc; a++) {
    op->upper[a] = op->start[a];
    while (op->upper[a] < op->start[a + 1] && op->idx[op->upper[a]] < a)
      op->upper[a]++;
  }
  if (!rc)
    operator_fill_transposed(op, nb);
  buffers_free(&buf);
  sph_cells_free(cells);
  if (rc) {
    if (rc == SPH_ENOMEM)
      sph_error(rc, "out of memory building the gradient operator");
    sph_operator_free(op);
    return NULL;
  }
  return op;
}

struct sph_verlet {
  sph_operator op;
  const sph_lattice *lat;
  enum sph_kernel_mode kernel;
  double h, fd_dh, skin; /* skin: absolute distance */
  double *x_build;       /* body positions at the last build, 2 nb */
  long builds;
  int threads;              /* buffer sets in work */
  operator_buffers *work;   /* one set per thread, sized to the longest list */
};

void sph_verlet_free(sph_verlet *v)
{
  if (!v)
    return;
  free(v->op.start);
  free(v->op.idx);
  free(v->op.g);
  free(v->op.g_transposed);
  free(v->op.reverse);
  free(v->op.S);
  free(v->x_build);
  for (int t = 0; t < v->threads; t++)
    buffers_free(&v->work[t]);
  free(v->work);
  free(v);
}

sph_verlet *sph_verlet_alloc(const sph_lattice *l, enum sph_kernel_mode kernel, double h, double fd_dh, double skin)
{
  sph_verlet *v = calloc(1, sizeof *v);
  if (!v) {
    sph_error(SPH_ENOMEM, "out of memory for the rate form");
    return NULL;
  }
  const size_t nb = (size_t)l->n_body;
  v->lat = l;
  v->kernel = kernel;
  v->h = h;
  v->fd_dh = fd_dh;
  v->skin = skin;
  v->op.rows = l->n_body;
  v->op.start = malloc((nb + 1) * sizeof *v->op.start);
  v->op.S = malloc(2 * nb * sizeof *v->op.S);
  v->x_build = malloc(2 * nb * sizeof *v->x_build);
#ifdef _OPENMP
  v->threads = omp_get_max_threads();
#else
  v->threads = 1;
#endif
  v->work = calloc((size_t)v->threads, sizeof *v->work);
  if (!v->op.start || !v->op.S || !v->x_build || !v->work) {
    sph_error(SPH_ENOMEM, "out of memory for the rate form");
    sph_verlet_free(v);
    return NULL;
  }
  return v;
}

const sph_operator *sph_verlet_operator(const sph_verlet *v) { return &v->op; }
long sph_verlet_builds(const sph_verlet *v) { return v->builds; }

/* Verlet list: every lattice point within 2h + skin of body particle a at the current positions
 * (the particle itself included: it enters the kernel sums), the reverse entries, and the
 * evaluation buffers sized to the longest list. */
static int verlet_build(sph_verlet *v, const double *pos)
{
  const int nb = v->lat->n_body, n = v->lat->n;
  sph_operator *op = &v->op;
  sph_cells *cells = sph_cells_alloc((size_t)n, pos, SPH_KERNEL_SUPPORT * v->h + v->skin);
  if (!cells)
    return sph_error(SPH_ENOMEM, "out of memory building the Verlet list");
  size_t total = 0, longest = 0;
  for (int a = 0; a < nb; a++) {
    op->start[a] = (int)total;
    const size_t k = sph_cells_query(cells, pos + 2 * a, 0, NULL);
    total += k;
    longest = k > longest ? k : longest;
  }
  op->start[nb] = (int)total;
  int rc = SPH_OK;
  if (total > op->cap) {
    rc = operator_reserve(op, total + total / 4);
  }
  for (int t = 0; t < v->threads && !rc; t++)
    rc = buffers_reserve(&v->work[t], longest);
  if (rc) {
    sph_cells_free(cells);
    return sph_error(SPH_ENOMEM, "out of memory for the Verlet list");
  }
  for (int a = 0; a < nb; a++)
    sph_cells_query(cells, pos + 2 * a, (size_t)(op->start[a + 1] - op->start[a]), op->idx + op->start[a]);
  sph_cells_free(cells);
  /* each list in index order, so that the sums over pairs within 2h do not depend on the skin */
  for (int a = 0; a < nb; a++)
    operator_sort(op->idx + op->start[a], (size_t)(op->start[a + 1] - op->start[a]));
  for (int a = 0; a < nb; a++)
    for (int e = op->start[a]; e < op->start[a + 1]; e++) {
      const int b = op->idx[e];
      int f = -1;
      if (b < nb)
        for (f = op->start[b]; f < op->start[b + 1] && op->idx[f] != a; f++)
          ;
      op->reverse[e] = f;
    }
  memcpy(v->x_build, pos, 2 * (size_t)nb * sizeof *pos);
  v->builds++;
  return SPH_OK;
}

/* Corrected kernel gradients at the current x_a with current volumes: g and S_a. */
static int verlet_gradients(sph_verlet *v, const double *pos, const double *V)
{
  sph_operator *op = &v->op;
  const int nb = op->rows;
  const double h = v->h, fd_dh = v->fd_dh;
  int rc = SPH_OK;
#pragma omp parallel reduction(max : rc) if (nb >= SPH_OMP_MIN)
  {
#ifdef _OPENMP
    operator_buffers *b = &v->work[omp_get_thread_num()];
#else
    operator_buffers *b = &v->work[0];
#endif
    double *xb = b->xb, *Vb = b->Vb, *Wt = b->Wt, *gW = b->gW;
    int *map = b->nbr;
#pragma omp for schedule(static)
    for (int a = 0; a < nb; a++) {
      const int e0 = op->start[a], ne = op->start[a + 1] - e0;
      size_t k = 0;
      const double R2 = 4.0 * h * h;
      for (int e = e0; e < e0 + ne; e++) {
        const int j = op->idx[e];
        const double d0 = pos[2 * j] - pos[2 * a], d1 = pos[2 * j + 1] - pos[2 * a + 1];
        op->g[2 * e] = op->g[2 * e + 1] = 0.0;
        if (d0 * d0 + d1 * d1 >= R2)
          continue;
        xb[2 * k] = pos[2 * j];
        xb[2 * k + 1] = pos[2 * j + 1];
        Vb[k] = V[j];
        map[k++] = e;
      }
      if (sph_correct_eval(v->kernel, h, fd_dh, pos + 2 * a, k, xb, Vb, Wt, gW)) {
        rc = SPH_ESING;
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
  if (rc)
    return sph_error(rc, "singular kernel correction in the current configuration (particles too far apart)");
  operator_fill_transposed(op, nb);
  return SPH_OK;
}

int sph_verlet_update(sph_verlet *v, const double *pos, const double *V)
{
  const int nb = v->op.rows;
  double moved = 0;
  for (int a = 0; a < nb; a++)
    moved = fmax(moved, hypot(pos[2 * a] - v->x_build[2 * a], pos[2 * a + 1] - v->x_build[2 * a + 1]));
  int rc = (v->builds == 0 || moved > 0.5 * v->skin) ? verlet_build(v, pos) : SPH_OK;
#ifdef _OPENMP
  if (!rc && omp_get_max_threads() > v->threads) { /* more threads than at the build: more buffer sets */
    const int t0 = v->threads, t1 = omp_get_max_threads();
    operator_buffers *w = realloc(v->work, (size_t)t1 * sizeof *w);
    if (!w)
      return sph_error(SPH_ENOMEM, "out of memory for the Verlet list");
    memset(w + t0, 0, (size_t)(t1 - t0) * sizeof *w);
    v->work = w;
    v->threads = t1;
    for (int t = t0; t < t1 && !rc; t++)
      rc = buffers_reserve(&w[t], w[0].cap);
    if (rc)
      return sph_error(SPH_ENOMEM, "out of memory for the Verlet list");
  }
#endif
  return rc ? rc : verlet_gradients(v, pos, V);
}
