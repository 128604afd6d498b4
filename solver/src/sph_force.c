#include "sph_force.h"

#include <stdlib.h>

#include "sph_error.h"
#include "sph_pair.h"
#include "sph_parallel.h"

/* h = sum_a s_ca x_ca over the reference list of c: the Ganzenmueller force */
static inline void force_hourglass(const sph_force_terms *t, int c, double h[2])
{
  const sph_operator *ref = t->ref;
  const double *x = t->x, *hg = t->hg_scalar, xc0 = x[2 * c], xc1 = x[2 * c + 1];
  double h0 = h[0], h1 = h[1]; /* in registers: h may alias x for the compiler */
  for (int e = ref->start[c]; e < ref->start[c + 1]; e++) {
    const int a = ref->idx[e];
    h0 += hg[e] * (x[2 * a] - xc0);
    h1 += hg[e] * (x[2 * a + 1] - xc1);
  }
  h[0] = h0, h[1] = h1;
}

/* f += the penalty's direct force; then du/dt = v, dv/dt = (f + f_hg) / m at particle c, or 0 for a
 * fixed particle; returns v . f_hg (0 when fixed) */
static inline double force_finish(const sph_force_terms *t, int c, double f[2], const double h[2],
                                  const double *v, double *dydt)
{
  const int nb = t->nb;
  if (t->penalty) {
    f[0] += t->penalty[2 * c];
    f[1] += t->penalty[2 * c + 1];
  }
  if (t->fixed[c]) {
    dydt[2 * c] = dydt[2 * c + 1] = 0.0;
    dydt[2 * nb + 2 * c] = dydt[2 * nb + 2 * c + 1] = 0.0;
    return 0.0;
  }
  dydt[2 * c] = v[2 * c];
  dydt[2 * c + 1] = v[2 * c + 1];
  dydt[2 * nb + 2 * c] = (f[0] + h[0]) / t->mass[c];
  dydt[2 * nb + 2 * c + 1] = (f[1] + h[1]) / t->mass[c];
  return v[2 * c] * h[0] + v[2 * c + 1] * h[1];
}

/* f += -sum_a T_a g_ac over the body entries of row c of op plus T_c S_c (eq. 5); with ganz also
 * h += s_ca (x_a - x_c) by the pair scalars hg of op's entries; with grad G = sum_a w_a (x) g_ca over the
 * same entries (sph_pair_gradient in row order); ganz and grad compile-time constants at each call */
static inline void force_row(const sph_operator *op, const double *T, const double *hg, const double *x, int nb, int c,
                             double f[2], double h[2], const int ganz, const double *w, double *G, const int grad)
{
  /* in registers: f and h may alias T and x for the compiler */
  sph_pair_lanes fl = sph_pair_lanes_set(f[0], f[0], f[1], f[1]), Gl = sph_pair_lanes_set(0, 0, 0, 0);
  double h0 = h[0], h1 = h[1];
  const double xc0 = ganz ? x[2 * c] : 0.0, xc1 = ganz ? x[2 * c + 1] : 0.0;
  /* the body entries by pointers that step with them (no index arithmetic per entry); the layers after them
   * are at rest, without stress */
  const size_t e0 = (size_t)op->start[c];
  const int *idx = op->idx + e0, *end = sph_operator_body_end(op, c, nb);
  const double *gT = op->g_transposed + 2 * e0, *g = op->g + 2 * e0;
  const double *hs = ganz ? hg + e0 : gT; /* without ganz a valid pointer that is never read */
  SPH_UNROLL2
  for (; idx < end; idx++, gT += 2, g += 2, hs += ganz) {
    const int a = *idx;
    fl = sph_pair_lanes_force(fl, T + 4 * (size_t)a, gT);
    if (grad)
      Gl = sph_pair_lanes_gradient(Gl, w + 2 * (size_t)a, g);
    if (ganz) {
      h0 += *hs * (x[2 * (size_t)a] - xc0);
      h1 += *hs * (x[2 * (size_t)a + 1] - xc1);
    }
  }
  double s[2];
  sph_pair_apply(T + 4 * c, op->S[2 * c], op->S[2 * c + 1], s);
  f[0] = sph_pair_lanes_get(fl, 0) + s[0];
  f[1] = sph_pair_lanes_get(fl, 2) + s[1];
  h[0] = h0, h[1] = h1;
  if (grad)
    for (int k = 0; k < 4; k++)
      G[k] = sph_pair_lanes_get(Gl, k);
}

/* Row c of the adjoint force: ganz: with the hourglass force; fused: the operator's lists are the
 * reference lists, so one pass gathers both; given: the hourglass force from t->hg_force; grad: also G.
 * Returns v . f_hg. */
static inline double force_adjoint_row(const sph_force_terms *t, int c, const double *v, double *dydt, double *G,
                                       const int ganz, const int fused, const int given, const int grad)
{
  double f[2] = {0, 0}, h[2] = {given ? t->hg_force[2 * c] : 0, given ? t->hg_force[2 * c + 1] : 0};
  force_row(t->op, t->T, t->hg_scalar, t->x, t->nb, c, f, h, ganz && fused, v, grad ? G + 4 * c : NULL, grad);
  if (ganz && !fused)
    force_hourglass(t, c, h);
  return force_finish(t, c, f, h, v, dydt);
}

/* The rows' loop, a function per combination of force_adjoint_row's flags, each a constant in the loop's
 * body: OpenMP outlines a parallel loop before an inline function's constant arguments reach it, so a
 * loop in a function taking the flags would test them at every entry. dW_hg/dt = -sum v . f_hg. */
#define FORCE_ADJOINT_LOOP(name, ganz, fused, given, grad)                                                     \
  static double name(const sph_force_terms *t, const double *v, double *dydt, double *G)                      \
  {                                                                                                           \
    const int nb = t->nb;                                                                                     \
    double whg = 0.0;                                                                                         \
    _Pragma("omp parallel for schedule(static) reduction(+ : whg) if (nb >= SPH_OMP_MIN)")                    \
    for (int c = 0; c < nb; c++)                                                                              \
      whg -= force_adjoint_row(t, c, v, dydt, G, ganz, fused, given, grad);                                   \
    return whg;                                                                                               \
  }
/* The same rows c0 <= c < c1 alone, on the calling thread (sph_force_adjoint_rows) */
#define FORCE_ADJOINT_ROWS(name, ganz, given)                                                                  \
  static double name(const sph_force_terms *t, const double *v, double *dydt, int c0, int c1, double whg)       \
  {                                                                                                           \
    for (int c = c0; c < c1; c++)                                                                             \
      whg -= force_adjoint_row(t, c, v, dydt, NULL, ganz, 0, given, 0);                                        \
    return whg;                                                                                               \
  }
FORCE_ADJOINT_ROWS(force_adjoint_plain_rows, 0, 0)
FORCE_ADJOINT_ROWS(force_adjoint_reference_rows, 1, 0)
FORCE_ADJOINT_ROWS(force_adjoint_given_rows, 0, 1)
FORCE_ADJOINT_LOOP(force_adjoint_plain, 0, 0, 0, 0)
FORCE_ADJOINT_LOOP(force_adjoint_fused, 1, 1, 0, 0)
FORCE_ADJOINT_LOOP(force_adjoint_reference, 1, 0, 0, 0)
FORCE_ADJOINT_LOOP(force_adjoint_given, 0, 0, 1, 0)
FORCE_ADJOINT_LOOP(force_adjoint_plain_gradient, 0, 0, 0, 1)
FORCE_ADJOINT_LOOP(force_adjoint_reference_gradient, 1, 0, 0, 1)
FORCE_ADJOINT_LOOP(force_adjoint_given_gradient, 0, 0, 1, 1)

double sph_force_adjoint(const sph_force_terms *t, const double *v, double *dydt)
{
  if (t->hg_force)
    return force_adjoint_given(t, v, dydt, NULL);
  if (!t->hg_scalar)
    return force_adjoint_plain(t, v, dydt, NULL);
  return t->op == t->ref ? force_adjoint_fused(t, v, dydt, NULL) : force_adjoint_reference(t, v, dydt, NULL);
}

double sph_force_adjoint_gradient(const sph_force_terms *t, const double *v, double *dydt, double *G)
{
  if (t->hg_force)
    return force_adjoint_given_gradient(t, v, dydt, G);
  /* no fused variant: the rate form's current operator is not the reference one (with op = ref the hourglass
   * pass apart gives the same sums) */
  return t->hg_scalar ? force_adjoint_reference_gradient(t, v, dydt, G) : force_adjoint_plain_gradient(t, v, dydt, G);
}

/* f += -sum_a T_a g_ac over the general row of c (stress: else the reference row, h only), h += s_ca x_ca
 * (the pair's scalar stored at its lower index; slot: found by st->slot; slot and stress compile-time
 * constants at each call, so the other way is not computed beside it) */
static inline void force_lattice_general(const sph_force_terms *t, const sph_stencil *st, int c, double f[2],
                                         double h[2], const int ganz, const int slot, const int stress)
{
  const sph_operator *op = stress ? t->op : t->ref;
  const double *x = t->x, *T = t->T;
  for (int e = op->start[c]; e < op->start[c + 1]; e++) {
    const int a = op->idx[e];
    if (stress)
      sph_pair_force(T + 4 * a, op->g_transposed[2 * e], op->g_transposed[2 * e + 1], f);
    if (ganz) {
      const int lo = a < c ? a : c, d = a < c ? c - a : a - c;
      const double sc = t->hg_half[slot ? (size_t)st->slot[e] : (size_t)st->half[d - 1] * t->nb + lo];
      h[0] += sc * (x[2 * a] - x[2 * c]);
      h[1] += sc * (x[2 * a + 1] - x[2 * c + 1]);
    }
  }
}

/* f_hg at particle c into hg_force (the sweep without the stress) */
static inline void force_lattice_store(int c, double h0, double h1, double *hg_force)
{
  hg_force[2 * c] = h0;
  hg_force[2 * c + 1] = h1;
}

/* particles c0 <= c < c1 of one lattice row by their rows; *whg -= v . f_hg particle by particle (the
 * order of sph_force_adjoint); without the stress, f_hg into hg_force */
static inline void force_lattice_rows(const sph_force_terms *t, const sph_stencil *st, int c0, int c1,
                                      const double *v, double *dydt, const int ganz, double *whg, const int stress)
{
  for (int c = c0; c < c1; c++) {
    double f[2] = {0, 0}, h[2] = {0, 0}, s[2];
    if (ganz && st->slot)
      force_lattice_general(t, st, c, f, h, 1, 1, stress);
    else
      force_lattice_general(t, st, c, f, h, ganz, 0, stress);
    if (!stress) {
      force_lattice_store(c, h[0], h[1], dydt);
      continue;
    }
    sph_pair_apply(t->T + 4 * c, t->op->S[2 * c], t->op->S[2 * c + 1], s);
    f[0] += s[0];
    f[1] += s[1];
    *whg -= force_finish(t, c, f, h, v, dydt);
  }
}

/* One particle's step of force_lattice_sums over two stencil entries, at q in the planes (component k at
 * k nb further on): f -= T_a g + T_b e with the stress planes at Pa and Pb (sph_pair_force) */
static inline void force_pairs_stress(const double *Pa, const double *Pb, int q, int nb, double g0, double g1,
                                      double e0, double e1, double *f0, double *f1)
{
  const double Ta[4] = {Pa[q], Pa[q + nb], Pa[q + 2 * nb], Pa[q + 3 * nb]};
  const double Tb[4] = {Pb[q], Pb[q + nb], Pb[q + 2 * nb], Pb[q + 3 * nb]};
  double f[2] = {*f0, *f1};
  sph_pair_force(Ta, g0, g1, f);
  sph_pair_force(Tb, e0, e1, f);
  *f0 = f[0], *f1 = f[1];
}

/* ... and h += s_a (x_a - x_c) + s_b (x_b - x_c), the scalars at ha and hb, the positions' planes at xa, xb, xc */
static inline void force_pairs_hourglass(const double *ha, const double *hb, const double *xa, const double *xb,
                                         const double *xc, int q, int nb, double *h0, double *h1)
{
  const double sa = ha[q], sb = hb[q];
  *h0 = (*h0 + sa * (xa[q] - xc[q])) + sb * (xb[q] - xc[q]);
  *h1 = (*h1 + sa * (xa[q + nb] - xc[q + nb])) + sb * (xb[q + nb] - xc[q + nb]);
}

/* The stress sums alone and the hourglass sums alone over n consecutive particles, compiled apart: inlined into
 * a sweep with only one of the two, gcc 12 vectorised the loop over the stencil entries instead, by gathers
 * (2.3x the instructions of the hourglass sums, 1.3x of the sweep without them) */
static SPH_NOINLINE void force_stress_pairs(int n, int nb, const double *Pa, const double *Pb, double g0, double g1,
                                            double e0, double e1, double *restrict f0, double *restrict f1)
{
  for (int i = 0; i < n; i++)
    force_pairs_stress(Pa, Pb, i, nb, g0, g1, e0, e1, f0 + i, f1 + i);
}

static SPH_NOINLINE void force_hourglass_pairs(int n, int nb, const double *ha, const double *hb, const double *xa,
                                               const double *xb, const double *xc, double *restrict h0,
                                               double *restrict h1)
{
  for (int i = 0; i < n; i++)
    force_pairs_hourglass(ha, hb, xa, xb, xc, i, nb, h0 + i, h1 + i);
}

/* The sums of the n <= SPH_STENCIL_BLOCK particles c = c0 + i stride by the stencil st (the stencil force
 * rows, a band line's): f = -sum_k T_{c + off[k]} gT[k] into f0, f1 and, with ganz, h = sum_k s
 * (x_{c + off[k]} - x_c) into h0, h1 (eq. 5 and the Ganzenmueller force; s the pair's scalar at its lower
 * index, sph_stencil_pair), the stress and x from t->T_planes, t->x_planes. The entry k outer and the
 * particle inner (vectorised; stride 1 along a row, nx down a band column); each particle's sums still
 * run over k in order, the same sums as the particle-outer loop bit for bit. Without stress (a compile-time
 * constant) h only. */
static SPH_ALWAYS_INLINE void force_lattice_sums(const sph_force_terms *t, const sph_stencil *st, int c0, int n,
                                                const int stride, double *restrict f0, double *restrict f1,
                                                double *restrict h0, double *restrict h1, const int ganz,
                                                const int stress)
{
  const int K = st->K, nb = t->nb, *off = st->off;
  const double *gT = st->gT, *P = t->T_planes, *X = t->x_planes, *hs = t->hg_half;
  for (int i = 0; i < n; i++)
    f0[i] = f1[i] = h0[i] = h1[i] = 0.0;
  const double *xc = X + c0;
  int k = 0;
  for (; k + 2 <= K; k += 2) { /* two entries a pass: half the accumulator traffic */
    const double g0 = gT[2 * k], g1 = gT[2 * k + 1], e0 = gT[2 * k + 2], e1 = gT[2 * k + 3];
    const double *Pa = stress ? P + c0 + off[k] : NULL, *Pb = stress ? P + c0 + off[k + 1] : NULL;
    if (stress && stride == 1 && !ganz)
      force_stress_pairs(n, nb, Pa, Pb, g0, g1, e0, e1, f0, f1);
    else
      for (int i = 0; stress && i < n; i++)
        force_pairs_stress(Pa, Pb, i * stride, nb, g0, g1, e0, e1, f0 + i, f1 + i);
    if (ganz) {
      const double *xa = X + c0 + off[k], *ha = hs + sph_stencil_pair(st, nb, c0, k);
      const double *xb = X + c0 + off[k + 1], *hb = hs + sph_stencil_pair(st, nb, c0, k + 1);
      if (stride == 1 && !stress)
        force_hourglass_pairs(n, nb, ha, hb, xa, xb, xc, h0, h1);
      else
        for (int i = 0; i < n; i++)
          force_pairs_hourglass(ha, hb, xa, xb, xc, i * stride, nb, h0 + i, h1 + i);
    }
  }
  if (k < K) { /* the last entry of an odd K (a band line) */
    const double g0 = gT[2 * k], g1 = gT[2 * k + 1];
    const double *Pa = stress ? P + c0 + off[k] : NULL;
    for (int i = 0; stress && i < n; i++) {
      const int q = i * stride;
      const double Ta[4] = {Pa[q], Pa[q + nb], Pa[q + 2 * nb], Pa[q + 3 * nb]};
      double f[2] = {f0[i], f1[i]};
      sph_pair_force(Ta, g0, g1, f);
      f0[i] = f[0], f1[i] = f[1];
    }
    if (ganz) {
      const double *xa = X + c0 + off[k], *ha = hs + sph_stencil_pair(st, nb, c0, k);
      for (int i = 0; i < n; i++) {
        const int q = i * stride;
        h0[i] += ha[q] * (xa[q] - xc[q]);
        h1[i] += ha[q] * (xa[q + nb] - xc[q + nb]);
      }
    }
  }
}

/* particle c from its sums by the stencil st: f += T_c S_c (eq. 5), then force_finish; *whg -= v . f_hg */
static inline void force_lattice_finish(const sph_force_terms *t, const sph_stencil *st, int c, double f0, double f1,
                                        double h0, double h1, const double *v, double *dydt, double *whg)
{
  double f[2] = {f0, f1}, h[2] = {h0, h1}, s[2];
  sph_pair_apply(t->T + 4 * c, st->S[0], st->S[1], s);
  f[0] += s[0];
  f[1] += s[1];
  *whg -= force_finish(t, c, f, h, v, dydt);
}

/* particles c0 <= c < c1 of one lattice row by the stencil st, in blocks of SPH_STENCIL_BLOCK (compiled
 * apart: inlined into force_lattice its loops took 0.2e9 more instructions at 6561 particles) */
static SPH_NOINLINE void force_lattice_stencil(const sph_force_terms *t, const sph_stencil *st, int c0, int c1,
                                               const double *v, double *dydt, const int ganz, double *whg,
                                               const int stress)
{
  for (int b0 = c0; b0 < c1; b0 += SPH_STENCIL_BLOCK) {
    const int n = c1 - b0 < SPH_STENCIL_BLOCK ? c1 - b0 : SPH_STENCIL_BLOCK;
    double f0[SPH_STENCIL_BLOCK], f1[SPH_STENCIL_BLOCK], h0[SPH_STENCIL_BLOCK], h1[SPH_STENCIL_BLOCK];
    force_lattice_sums(t, st, b0, n, 1, f0, f1, h0, h1, ganz, stress);
    for (int i = 0; i < n; i++)
      if (stress)
        force_lattice_finish(t, st, b0 + i, f0[i], f1[i], h0[i], h1[i], v, dydt, whg);
      else
        force_lattice_store(b0 + i, h0[i], h1[i], dydt);
  }
}

/* The rows of this thread (those of a schedule(static) loop, sph_parallel_static: dW_hg/dt summed as in
 * sph_force_adjoint), SPH_STENCIL_ROWS at a time: the band columns' sums down each column into cs, then
 * each row by its spans, the band columns' particles finished from cs in the row's order. */
static inline double force_lattice(const sph_force_terms *t, const sph_stencil *st, int nx, int ny, const double *v,
                                   double *dydt, const int ganz, const int stress)
{
  double whg = 0.0, cs[4][SPH_STENCIL_SIDES][SPH_STENCIL_ROWS];
  int j0, j1;
  sph_parallel_static(ny, &j0, &j1);
  for (int jb = j0, je, r0, r1; jb < j1; jb = je) {
    je = sph_stencil_block(st, SPH_STENCIL_FORCE, jb, j1, &r0, &r1);
    for (int c = 0; r0 < r1 && c < st->ncolumn[SPH_STENCIL_FORCE]; c++) {
      const sph_stencil_span *col = st->column[SPH_STENCIL_FORCE] + c;
      const int p = col->side;
      force_lattice_sums(t, col->by, r0 * nx + col->i0, r1 - r0, nx, cs[0][p], cs[1][p], cs[2][p], cs[3][p], ganz,
                         stress);
    }
    for (int j = jb; j < je; j++) {
      const sph_stencil_span *sp, *end;
      for (sp = sph_stencil_spans(st, SPH_STENCIL_FORCE, j, &end); sp < end; sp++) {
        const int c0 = j * nx + sp->i0, c1 = j * nx + sp->i1, p = sp->side, r = j - r0;
        if (p >= 0 && !stress)
          force_lattice_store(c0, cs[2][p][r], cs[3][p][r], dydt);
        else if (p >= 0)
          force_lattice_finish(t, sp->by, c0, cs[0][p][r], cs[1][p][r], cs[2][p][r], cs[3][p][r], v, dydt, &whg);
        else if (sp->by)
          force_lattice_stencil(t, sp->by, c0, c1, v, dydt, ganz, &whg, stress);
        else
          force_lattice_rows(t, st, c0, c1, v, dydt, ganz, &whg, stress);
      }
    }
  }
  return whg;
}

double sph_force_lattice(const sph_force_terms *t, const sph_stencil *st, int nx, int ny, const double *v,
                         double *dydt)
{
  return t->hg_half ? force_lattice(t, st, nx, ny, v, dydt, 1, 1) : force_lattice(t, st, nx, ny, v, dydt, 0, 1);
}

void sph_force_hourglass_lattice(const sph_force_terms *t, const sph_stencil *st, int nx, int ny, double *hg_force)
{
  force_lattice(t, st, nx, ny, NULL, hg_force, 1, 0);
}

double sph_force_collocation(const sph_force_terms *t, int ratio_in_sum, const double *v, double *dydt)
{
  const int nb = t->nb;
  const sph_operator *op = t->op;
  const double *T = t->T, *V = t->V;
  double whg = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : whg) if (nb >= SPH_OMP_MIN)
  for (int c = 0; c < nb; c++) {
    double f[2] = {0, 0}, h[2] = {0, 0}, sg[2] = {0, 0}; /* sg: sum of g_ca over body neighbours */
    for (int e = op->start[c]; e < op->start[c + 1]; e++) {
      const int a = op->idx[e];
      if (a >= nb)
        continue;
      const double g0 = op->g[2 * e], g1 = op->g[2 * e + 1];
      double r[2];
      sph_pair_apply(T + 4 * a, g0, g1, r);
      if (ratio_in_sum) {
        const double q = V[c] / V[a];
        f[0] += q * r[0];
        f[1] += q * r[1];
      } else {
        f[0] += r[0] / V[a];
        f[1] += r[1] / V[a];
      }
      sg[0] += g0;
      sg[1] += g1;
    }
    if (!ratio_in_sum) {
      f[0] = V[c] * f[0];
      f[1] = V[c] * f[1];
    }
    double s[2];
    sph_pair_apply(T + 4 * c, sg[0], sg[1], s);
    f[0] -= s[0];
    f[1] -= s[1];
    if (t->hg_force)
      h[0] = t->hg_force[2 * c], h[1] = t->hg_force[2 * c + 1];
    else if (t->hg_scalar)
      force_hourglass(t, c, h);
    whg -= force_finish(t, c, f, h, v, dydt);
  }
  return whg;
}

/* Row c after its stress sum f over cur->op: with ref, ref's stress sum and hourglass force (sph_force_adjoint_mixed),
 * else cur's hourglass force; then the accelerations. Returns v . f_hg */
static inline double force_row_rest(const sph_force_terms *cur, const sph_force_terms *ref, int c, double f[2],
                                    const double *v, double *dydt)
{
  const int nb = cur->nb;
  const sph_force_terms *t = ref ? ref : cur;
  const double *given = t->hg_force;
  double h[2] = {given ? given[2 * c] : 0, given ? given[2 * c + 1] : 0};
  if (ref && ref->hg_scalar)
    force_row(ref->op, ref->T, ref->hg_scalar, ref->x, nb, c, f, h, 1, NULL, NULL, 0);
  else if (ref && (!ref->rows || ref->rows[c])) /* elsewhere ref.T is 0 at the row and its entries: exact zeros */
    force_row(ref->op, ref->T, NULL, ref->x, nb, c, f, h, 0, NULL, NULL, 0);
  else if (!ref && cur->hg_scalar)
    force_hourglass(cur, c, h);
  return force_finish(t, c, f, h, v, dydt);
}

/* Row c of sph_force_adjoint_mixed; returns v . f_hg */
static inline double force_mixed_row(const sph_force_terms *cur, const sph_force_terms *ref, int c, const double *v,
                                     double *dydt, double *G)
{
  const int nb = cur->nb;
  double f[2] = {0, 0}, h[2] = {0, 0}; /* h: force_row's, not read without ganz */
  if (G)
    force_row(cur->op, cur->T, NULL, cur->x, nb, c, f, h, 0, v, G + 4 * c, 1);
  else
    force_row(cur->op, cur->T, NULL, cur->x, nb, c, f, h, 0, NULL, NULL, 0);
  return force_row_rest(cur, ref, c, f, v, dydt);
}

int sph_force_aside_reserve(sph_force_aside *s, size_t cap)
{
  s->n = 0;
  if (cap <= s->cap && s->c)
    return SPH_OK;
  free(s->c);
  free(s->term);
  s->cap = cap ? cap : 1;
  s->c = malloc(s->cap * sizeof *s->c);
  s->term = malloc(2 * s->cap * sizeof *s->term);
  if (!s->c || !s->term) {
    s->cap = 0;
    return SPH_ENOMEM;
  }
  return SPH_OK;
}

void sph_force_aside_free(sph_force_aside *s)
{
  free(s->c);
  free(s->term);
  s->c = NULL, s->term = NULL, s->n = s->cap = 0;
}

/* The term t to target c of s (counted, not stored, beyond its room) */
static inline void aside_put(sph_force_aside *s, int c, sph_pair_lanes t)
{
  if (s->n < s->cap) {
    s->c[s->n] = c;
    s->term[2 * s->n] = sph_pair_lanes_get(t, 0);
    s->term[2 * s->n + 1] = sph_pair_lanes_get(t, 2);
  }
  s->n++;
}

/* acc_c -= T_a g_ac over the body entries c of row a with lo <= c < hi (force_row's terms of row c, as lanes),
 * idx .. end, the others into below (c < lo) or above (c >= hi); grad: also G_a = sum_c w_c (x) g_ac over all of
 * them (force_row's G); inside: every entry is within lo .. hi - 1, so none is tested. grad and inside
 * compile-time constants at each call */
static inline void scatter_row(const sph_operator *op, const double *T, const int *idx, const int *end, int a,
                               int lo, int hi, double *restrict acc, const double *w, double *G,
                               sph_force_aside *below, sph_force_aside *above, const int grad, const int inside)
{
  sph_pair_lanes Gl = sph_pair_lanes_set(0, 0, 0, 0);
  const double *g = op->g + 2 * (size_t)op->start[a], *Ta = T + 4 * (size_t)a;
  SPH_UNROLL2
  for (; idx < end; idx++, g += 2) {
    const int c = *idx;
    if (grad)
      Gl = sph_pair_lanes_gradient(Gl, w + 2 * (size_t)c, g);
    if (inside || (c >= lo && c < hi)) {
      double *ac = acc + 4 * (size_t)c;
      sph_pair_lanes_store(ac, sph_pair_lanes_force(sph_pair_lanes_load(ac), Ta, g));
    } else
      aside_put(c < lo ? below : above, c, sph_pair_lanes_term(Ta, g));
  }
  if (grad)
    for (int k = 0; k < 4; k++)
      G[4 * a + k] = sph_pair_lanes_get(Gl, k);
}

void sph_force_scatter_rows(const sph_operator *op, const double *T, int nb, int a0, int a1, int lo, int hi,
                            double *acc, const double *w, double *G, sph_force_aside *below, sph_force_aside *above)
{
  for (int a = a0; a < a1; a++) {
    const int *idx = op->idx + op->start[a], *end = sph_operator_body_end(op, a, nb);
    const int inside = idx == end || (idx[0] >= lo && end[-1] < hi); /* a list is in index order */
    if (G && inside)
      scatter_row(op, T, idx, end, a, lo, hi, acc, w, G, below, above, 1, 1);
    else if (G)
      scatter_row(op, T, idx, end, a, lo, hi, acc, w, G, below, above, 1, 0);
    else if (inside)
      scatter_row(op, T, idx, end, a, lo, hi, acc, NULL, NULL, below, above, 0, 1);
    else
      scatter_row(op, T, idx, end, a, lo, hi, acc, NULL, NULL, below, above, 0, 0);
  }
}

void sph_force_scatter_replay(const sph_force_aside *s, double *acc)
{
  for (size_t i = 0; i < s->n; i++) {
    double *ac = acc + 4 * (size_t)s->c[i];
    const double t0 = s->term[2 * i], t1 = s->term[2 * i + 1];
    sph_pair_lanes_store(ac, sph_pair_lanes_sub(sph_pair_lanes_load(ac), sph_pair_lanes_set(t0, t0, t1, t1)));
  }
}

void sph_force_scatter_finish(const sph_force_terms *cur, const sph_force_terms *ref, const double *acc,
                              const double *v, double *dydt, int c0, int c1, double *vhg)
{
  for (int c = c0; c < c1; c++) {
    double s[2];
    sph_pair_apply(cur->T + 4 * c, cur->op->S[2 * c], cur->op->S[2 * c + 1], s);
    double f[2] = {acc[4 * (size_t)c] + s[0], acc[4 * (size_t)c + 2] + s[1]}; /* force_row's f from its lanes */
    vhg[c] = force_row_rest(cur, ref, c, f, v, dydt);
  }
}

double sph_force_adjoint_mixed(const sph_force_terms *cur, const sph_force_terms *ref, const double *v, double *dydt,
                               double *G)
{
  const int nb = cur->nb;
  double whg = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : whg) if (nb >= SPH_OMP_MIN)
  for (int c = 0; c < nb; c++)
    whg -= force_mixed_row(cur, ref, c, v, dydt, G);
  return whg;
}

double sph_force_adjoint_rows(const sph_force_terms *cur, const sph_force_terms *ref, const double *v, double *dydt,
                              int c0, int c1, double whg)
{
  if (ref) {
    for (int c = c0; c < c1; c++)
      whg -= force_mixed_row(cur, ref, c, v, dydt, NULL);
    return whg;
  }
  if (cur->hg_force)
    return force_adjoint_given_rows(cur, v, dydt, c0, c1, whg);
  return cur->hg_scalar ? force_adjoint_reference_rows(cur, v, dydt, c0, c1, whg)
                        : force_adjoint_plain_rows(cur, v, dydt, c0, c1, whg);
}
