#include "sph_hourglass.h"

#include <math.h>
#include <stdlib.h>

#include "sph_error.h"
#include "sph_kernel.h"
#include "sph_pair.h"
#include "sph_parallel.h"

void sph_hourglass_free(sph_hourglass *hg)
{
  if (!hg)
    return;
  free(hg->stiffness);
  free(hg->scalar);
  free(hg->half_scalar);
  free(hg->penalty_force);
  free(hg->energy);
  free(hg->residual);
  free(hg);
}

sph_hourglass *sph_hourglass_alloc(const sph_lattice *l, const sph_operator *ref, const sph_kernel_type *kf, double h,
                                   double gE)
{
  const size_t nb = (size_t)ref->rows, ne = ref->start[nb] ? (size_t)ref->start[nb] : 1;
  sph_hourglass *hg = calloc(1, sizeof *hg);
  if (hg) {
    hg->stiffness = malloc(ne * sizeof *hg->stiffness);
    hg->scalar = malloc(ne * sizeof *hg->scalar);
    hg->penalty_force = malloc(2 * nb * sizeof *hg->penalty_force);
    hg->energy = malloc(nb * sizeof *hg->energy);
    hg->residual = malloc(nb * sizeof *hg->residual);
    hg->nb = (int)nb;
  }
  if (!hg || !hg->stiffness || !hg->scalar || !hg->penalty_force || !hg->energy || !hg->residual) {
    sph_error(SPH_ENOMEM, "out of memory for the hourglass control of %zu particles", nb);
    sph_hourglass_free(hg);
    return NULL;
  }
  for (size_t a = 0; a < nb; a++)
    for (int e = ref->start[a]; e < ref->start[a + 1]; e++) {
      const int b = ref->idx[e];
      double d[2];
      sph_lattice_offset(l, (int)a, b, d);
      const double r2 = d[0] * d[0] + d[1] * d[1];
      hg->stiffness[e] = sph_pair_hourglass_stiffness(gE, l->V[a], l->V[b], sph_kernel_w(kf, h, sqrt(r2)), r2);
    }
  return hg;
}

void sph_hourglass_scalars(sph_hourglass *hg, const sph_lattice *l, const sph_operator *ref, const double *F,
                           const double *x)
{
  const int nb = ref->rows;
#pragma omp parallel for schedule(static) if (nb >= SPH_OMP_MIN)
  for (int c = 0; c < nb; c++) {
    /* c's x and F in locals: the stores to the scalars may alias them for the compiler */
    const double xc0 = x[2 * c], xc1 = x[2 * c + 1], Fc[4] = {F[4 * c], F[4 * c + 1], F[4 * c + 2], F[4 * c + 3]};
    double *scalar = hg->scalar;
    for (int e = ref->upper[c]; e < ref->start[c + 1]; e++) {
      const int a = ref->idx[e];
      double d[2], D[2];
      const double x0 = x[2 * a] - xc0, x1 = x[2 * a + 1] - xc1;
      sph_lattice_offset(l, c, a, D);
      sph_pair_mismatch(Fc, F + 4 * a, D[0], D[1], x0, x1, d);
      scalar[e] = scalar[ref->reverse[e]] = sph_pair_hourglass_scalar(hg->stiffness[e], d, x0, x1);
    }
  }
}

int sph_hourglass_use_lattice(sph_hourglass *hg, int Kh)
{
  const size_t nb = (size_t)(hg->nb ? hg->nb : 1);
  free(hg->scalar);
  hg->scalar = NULL;
  hg->half_scalar = malloc(nb * (size_t)(Kh ? Kh : 1) * sizeof *hg->half_scalar);
  return hg->half_scalar ? SPH_OK
                         : sph_error(SPH_ENOMEM, "out of memory for the hourglass scalars of %zu particles", nb);
}

/* the Ganzenmueller scalar of the pair (c, a): offset D = X_a - X_c, stiffness k */
static inline double hourglass_pair(const double *F, const double *x, int c, int a, const double D[2], double k)
{
  double d[2];
  const double x0 = x[2 * a] - x[2 * c], x1 = x[2 * a + 1] - x[2 * c + 1];
  sph_pair_mismatch(F + 4 * c, F + 4 * a, D[0], D[1], x0, x1, d);
  return sph_pair_hourglass_scalar(k, d, x0, x1);
}

/* the scalars of the pairs (c, c + d), c = c0 + i stride < c1, offset D, stiffness kk, into sq[c]; F and x
 * from the planes P (a loop the compiler vectorises; stride a compile-time constant at each call) */
static inline void hourglass_span_offset(double *restrict sq, size_t n, const double *restrict P, int d,
                                         const double D[2], double kk, int c0, int c1, const int stride)
{
  const double *F0 = P, *F1 = P + n, *F2 = P + 2 * n, *F3 = P + 3 * n, *y0 = P + 4 * n, *y1 = P + 5 * n;
  const double *A0 = F0 + d, *A1 = F1 + d, *A2 = F2 + d, *A3 = F3 + d, *z0 = y0 + d, *z1 = y1 + d;
  for (int c = c0; c < c1; c += stride) {
    const double Fc[4] = {F0[c], F1[c], F2[c], F3[c]}, Fa[4] = {A0[c], A1[c], A2[c], A3[c]};
    const double x0 = z0[c] - y0[c], x1 = z1[c] - y1[c];
    double e[2];
    sph_pair_mismatch(Fc, Fa, D[0], D[1], x0, x1, e);
    sq[c] = sph_pair_hourglass_scalar(kk, e, x0, x1);
  }
}

/* particles c0 <= c < c1 by the stencil: the half-stencil entry outer, the particle inner */
static inline void hourglass_span_stencil(double *restrict s, int nb, const sph_stencil *st, const double *restrict P,
                                          int c0, int c1)
{
  for (int q = 0; q < st->Kh; q++) {
    const int k = st->up[q];
    hourglass_span_offset(s + (size_t)q * nb, (size_t)nb, P, st->off[k], st->dX + 2 * k, st->k[k], c0, c1, 1);
  }
}

/* the same by a band line's pairs b (sph_stencil.hband) at c = c0 + i stride < c1: pair e of every
 * particle into plane q[e] */
static inline void hourglass_span_band(double *restrict s, int nb, const sph_stencil *b, const double *restrict P,
                                       int c0, int c1, const int stride)
{
  for (int e = 0; e < b->K; e++)
    hourglass_span_offset(s + (size_t)b->q[e] * nb, (size_t)nb, P, b->off[e], b->dX + 2 * e, b->k[e], c0, c1, stride);
}

/* the same by the reference rows; the offset X_a - X_c of the pair's half-stencil entry (the same
 * lattice offset, sph_lattice_offset, so the same bits) */
static inline void hourglass_span_rows(double *s, int nb, const sph_stencil *st, const sph_operator *ref,
                                       const double *stiffness, const double *F, const double *x, int c0, int c1)
{
  for (int c = c0; c < c1; c++)
    for (int e = ref->upper[c]; e < ref->start[c + 1]; e++) {
      const int a = ref->idx[e], q = st->half[a - c - 1];
      s[(size_t)q * nb + c] = hourglass_pair(F, x, c, a, st->dX + 2 * st->up[q], stiffness[e]);
    }
}

void sph_hourglass_scalars_lattice(sph_hourglass *hg, const sph_stencil *st, const sph_lattice *l,
                                   const sph_operator *ref, const double *F, const double *x, const double *P)
{
  const int nx = l->nx, ny = l->ny, nb = ref->rows;
  double *s = hg->half_scalar;
  const double *k = hg->stiffness;
  int j0, j1; /* this thread's rows, SPH_STENCIL_ROWS at a time: the band columns' pairs down each column,
               * then each row by its spans (sph_stencil_spans) */
  sph_parallel_static(ny, &j0, &j1);
  for (int jb = j0, je, r0, r1; jb < j1; jb = je) {
    je = sph_stencil_block(st, SPH_STENCIL_PAIRS, jb, j1, &r0, &r1);
    for (int c = 0; r0 < r1 && c < st->ncolumn[SPH_STENCIL_PAIRS]; c++) {
      const sph_stencil_span *col = st->column[SPH_STENCIL_PAIRS] + c;
      hourglass_span_band(s, nb, col->by, P, r0 * nx + col->i0, r1 * nx, nx);
    }
    for (int j = jb; j < je; j++) {
      const sph_stencil_span *sp, *end;
      for (sp = sph_stencil_spans(st, SPH_STENCIL_PAIRS, j, &end); sp < end; sp++) {
        const int c0 = j * nx + sp->i0, c1 = j * nx + sp->i1;
        if (sp->by == st)
          hourglass_span_stencil(s, nb, st, P, c0, c1);
        else if (sp->by && sp->side < 0)
          hourglass_span_band(s, nb, sp->by, P, c0, c1, 1);
        else if (!sp->by)
          hourglass_span_rows(s, nb, st, ref, k, F, x, c0, c1);
      }
    }
  }
#pragma omp barrier
}

void sph_hourglass_penalty(sph_hourglass *hg, const sph_lattice *l, const sph_operator *ref, const double *F,
                           const double *u, double *Pi)
{
  const int nb = ref->rows;
#pragma omp parallel for schedule(static) if (nb >= SPH_OMP_MIN)
  for (int a = 0; a < nb; a++) {
    double Q[4] = {0, 0, 0, 0}, f[2] = {0, 0}, en = 0;
    const double *Fa = F + 4 * a;
    for (int e = ref->start[a]; e < ref->start[a + 1]; e++) {
      const int b = ref->idx[e];
      double D[2];
      sph_lattice_offset(l, a, b, D);
      const double X0 = D[0], X1 = D[1];
      const double x0 = X0 + u[2 * b] - u[2 * a], x1 = X1 + u[2 * b + 1] - u[2 * a + 1];
      double d[2];
      sph_pair_mismatch(Fa, F + 4 * b, X0, X1, x0, x1, d);
      sph_pair_penalty(hg->stiffness[e], d, X0, X1, Q, f, &en);
    }
    for (int i = 0; i < 4; i++)
      Pi[4 * a + i] += Q[i];
    hg->penalty_force[2 * a] = f[0];
    hg->penalty_force[2 * a + 1] = f[1];
    hg->energy[a] = en;
  }
}

/* one neighbour's terms of the indicator: w |e_ab|^2 / |X_ab|^2 into *num, w into *den */
static inline void hourglass_residual_pair(const sph_lattice *l, const sph_kernel_type *kf, double h, const double *F,
                                           const double *u, int a, int b, double *num, double *den)
{
  double D[2];
  sph_lattice_offset(l, a, b, D);
  const double X0 = D[0], X1 = D[1];
  const double x0 = X0 + u[2 * b] - u[2 * a], x1 = X1 + u[2 * b + 1] - u[2 * a + 1];
  double r[2];
  sph_pair_mismatch(F + 4 * a, F + 4 * b, X0, X1, x0, x1, r);
  const double R2 = X0 * X0 + X1 * X1, w = sph_kernel_w(kf, h, sqrt(R2));
  *num += w * (r[0] * r[0] + r[1] * r[1]) / R2;
  *den += w;
}

double sph_hourglass_residual(const sph_lattice *l, const sph_operator *ref, const sph_kernel_type *kf, double h,
                              const double *F, const double *u, int a)
{
  double num = 0, den = 0;
  const sph_stencil *st = ref->stencil;
  if (st && sph_stencil_force_row(st, a % l->nx, a / l->nx)) /* a released row: its neighbours by the stencil */
    for (int k = 0; k < st->K; k++)
      hourglass_residual_pair(l, kf, h, F, u, a, a + st->off[k], &num, &den);
  else
    for (int e = ref->start[a]; e < ref->start[a + 1]; e++)
      hourglass_residual_pair(l, kf, h, F, u, a, ref->idx[e], &num, &den);
  return den > 0 ? sqrt(num / den) : 0.0;
}
