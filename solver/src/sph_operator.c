#include "sph_operator.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sph_cells.h"
#include "sph_error.h"
#include "sph_kernel.h"
#include "sph_parallel.h"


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

void sph_operator_sort_row(int *l, size_t len)
{
  for (size_t i = 1; i < len; i++)
    for (size_t j = i; j > 0 && l[j - 1] > l[j]; j--) {
      const int t = l[j];
      l[j] = l[j - 1];
      l[j - 1] = t;
    }
}

int sph_operator_reserve(sph_operator *op, size_t total)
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

int sph_operator_reverse(sph_operator *op, int nb, int *cursor)
{
  /* the rows are sorted and a runs upwards, so the entry of a in row b is at or after the cursor of b,
   * which moves past the entries below a: one pass over the operator */
  memcpy(cursor, op->start, (size_t)nb * sizeof *cursor);
  for (int a = 0; a < nb; a++)
    for (int e = op->start[a]; e < op->start[a + 1]; e++) {
      const int b = op->idx[e];
      int f = -1;
      if (b < nb) {
        while (cursor[b] < op->start[b + 1] && op->idx[cursor[b]] < a)
          cursor[b]++;
        if (cursor[b] == op->start[b + 1] || op->idx[cursor[b]] != a)
          return sph_error(SPH_EINVAL, "asymmetric neighbour lists at particles %d and %d", a, b);
        f = cursor[b];
      }
      op->reverse[e] = f;
    }
  return SPH_OK;
}

void sph_operator_fill_transposed(sph_operator *op)
{
  const int nb = op->rows;
#pragma omp parallel for schedule(static) if (nb >= SPH_OMP_MIN)
  for (int a = 0; a < nb; a++)
    for (int e = op->start[a]; e < op->start[a + 1]; e++) {
      op->g_transposed[2 * e] = sph_operator_transposed(op, e, 0);
      op->g_transposed[2 * e + 1] = sph_operator_transposed(op, e, 1);
    }
}

int sph_operator_transpose(sph_operator *op)
{
  if (op->g_transposed)
    return SPH_OK;
  op->g_transposed = malloc(2 * (op->cap ? op->cap : 1) * sizeof *op->g_transposed);
  if (!op->g_transposed)
    return sph_error(SPH_ENOMEM, "out of memory for the transposed gradient operator");
  sph_operator_fill_transposed(op);
  return SPH_OK;
}

int sph_operator_buffers_reserve(sph_operator_buffers *b, size_t cap)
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

void sph_operator_buffers_free(sph_operator_buffers *b)
{
  free(b->xb), free(b->Vb), free(b->Wt), free(b->gW), free(b->nbr);
  b->cap = 0;
}

/* The lattice points within the support R of body particle a by their lattice offsets
 * (sph_lattice_offset), so that rows with the same surroundings have the same set even with a point
 * at exactly R (the cells, a little wider, return a superset), in index order: buf->nbr, their offsets
 * in buf->xb. Their count, or -1 out of memory. */
static long operator_neighbours(const sph_lattice *l, const sph_cells *cells, int a, double R, sph_operator_buffers *buf)
{
  size_t k = sph_cells_query(cells, l->X + 2 * a, 0, NULL);
  if (k > buf->cap && sph_operator_buffers_reserve(buf, 2 * k))
    return -1;
  k = sph_cells_query(cells, l->X + 2 * a, buf->cap, buf->nbr);
  sph_operator_sort_row(buf->nbr, k);
  size_t n = 0;
  for (size_t i = 0; i < k; i++) {
    double d[2];
    sph_lattice_offset(l, a, buf->nbr[i], d);
    if (d[0] * d[0] + d[1] * d[1] < R * R) {
      buf->nbr[n] = buf->nbr[i];
      buf->xb[2 * n] = d[0];
      buf->xb[2 * n + 1] = d[1];
      n++;
    }
  }
  return (long)n;
}

/* Neighbours of every body particle (within the support, all lattice points); corrected kernel gradients
 * at X_a from the neighbours' lattice offsets; entries kept for body neighbours b != a, the rest
 * enters S_a only. */
sph_operator *sph_operator_reference_alloc(const sph_lattice *l, enum sph_kernel_mode kernel, const sph_kernel_type *kf,
                                           double h, double fd_dh, int transposed)
{
  const int nb = l->n_body;
  sph_operator *op = calloc(1, sizeof *op);
  const double R = kf->support * h;
  sph_cells *cells = sph_cells_alloc((size_t)l->n, l->X, R * (1.0 + 1e-9));
  sph_operator_buffers buf = {0};
  if (op) {
    op->rows = nb;
    op->start = malloc(((size_t)nb + 1) * sizeof *op->start);
    op->upper = malloc(((size_t)nb + 1) * sizeof *op->upper);
    op->S = malloc(2 * (size_t)nb * sizeof *op->S);
  }
  int rc = (!op || !cells || !op->start || !op->upper || !op->S || sph_operator_buffers_reserve(&buf, 64)) ? SPH_ENOMEM : SPH_OK;
  size_t total = 0;
  for (int a = 0; a < nb && !rc; a++) { /* row lengths */
    op->start[a] = (int)total;
    const long k = operator_neighbours(l, cells, a, R, &buf);
    if (k < 0)
      rc = SPH_ENOMEM;
    for (long i = 0; i < k; i++)
      total += buf.nbr[i] < nb && buf.nbr[i] != a;
  }
  if (!rc) {
    op->start[nb] = (int)total;
    rc = sph_operator_reserve(op, total);
  }
  if (!rc && !transposed) { /* never written: no memory of the process */
    free(op->g_transposed);
    op->g_transposed = NULL;
  }
  size_t e = 0;
  for (int a = 0; a < nb && !rc; a++) {
    const size_t k = (size_t)operator_neighbours(l, cells, a, R, &buf); /* the buffers hold every row by now */
    int *nbr = buf.nbr;
    double *xb = buf.xb, *Vb = buf.Vb, *gW = buf.gW;
    for (size_t i = 0; i < k; i++) /* xb relative to X_a: the same inputs for every interior row */
      Vb[i] = l->V[nbr[i]];
    static const double origin[2] = {0.0, 0.0};
    rc = sph_correct_eval(kernel, kf, h, fd_dh, origin, k, xb, Vb, buf.Wt, gW);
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
  int *cursor = rc ? NULL : malloc((size_t)nb * sizeof *cursor);
  if (!rc && !cursor)
    rc = SPH_ENOMEM;
  if (!rc)
    rc = sph_operator_reverse(op, nb, cursor);
  free(cursor);
  for (int a = 0; a < nb && !rc; a++) {
    op->upper[a] = op->start[a];
    while (op->upper[a] < op->start[a + 1] && op->idx[op->upper[a]] < a)
      op->upper[a]++;
  }
  if (!rc && transposed)
    sph_operator_fill_transposed(op);
  sph_operator_buffers_free(&buf);
  sph_cells_free(cells);
  if (rc) {
    if (rc == SPH_ENOMEM)
      sph_error(rc, "out of memory building the gradient operator");
    sph_operator_free(op);
    return NULL;
  }
  return op;
}
