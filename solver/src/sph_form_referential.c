/* The referential form (SPEC section 2): F from u by the reference operator (eq. 8), the internal
 * force its adjoint (eq. 5) or the collocation form. On a lattice with stencil rows (sph_stencil.h)
 * and the adjoint force without the penalty, the right-hand side runs the lattice path: F and the
 * stress fused per lattice row, the hourglass scalars once per pair, then the force. */
#include <limits.h>
#include <stdlib.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "sph_clock.h"
#include "sph_error.h"
#include "sph_force.h"
#include "sph_kernel.h"
#include "sph_model.h"
#include "sph_pair.h"
#include "sph_parallel.h"
#include "sph_stencil.h"

/* form_data on the lattice path, NULL for the general path */
typedef struct {
  sph_stencil *st;
  double *P; /* 10 planes of nb (component q of particle a at q nb + a): F (4), x (2), then the stress
              * times the volume (4), read by the hourglass and the force sweeps */
  /* shared by the threads of a right-hand side: the first particle with J <= 0 (INT_MAX: none), the
   * threads' sum of dW_hg/dt, the code of the general stress pass */
  int bad, rc;
  double whg;
} referential_lattice;

static void referential_free(void *data)
{
  referential_lattice *d = data;
  if (!d)
    return;
  sph_stencil_free(d->st);
  free(d->P);
  free(d);
}

static int referential_alloc(sph_model *m)
{
  m->form_data = NULL;
  if (m->p.operator_general || m->p.force != SPH_FORCE_ADJOINT || m->p.hourglass == SPH_HG_PENALTY)
    return SPH_OK;
  int rc;
  sph_stencil *st = sph_model_stencil_alloc(m, &rc);
  if (!st)
    return rc;
  referential_lattice *d = calloc(1, sizeof *d);
  if (d) {
    d->st = st;
    d->bad = INT_MAX;
    d->P = malloc(10 * (size_t)m->nb * sizeof *d->P);
  }
  if (!d || !d->P) {
    if (d)
      referential_free(d);
    else
      sph_stencil_free(st);
    return sph_error(SPH_ENOMEM, "out of memory for the lattice path of %d particles", m->nb);
  }
  m->form_data = d;
  return SPH_OK;
}

/* the lattice path: the stencil force rows of the reference operator go (sph_stencil_release) */
static int referential_release(sph_model *m)
{
  const referential_lattice *d = m->form_data;
  return d ? sph_model_stencil_release(m, d->st, NULL) : SPH_OK;
}

/* F_a = 1 + G - u_a (x) S_a with G = sum_b V_b u_b (x) grad W~_b(X_a) (eq. 8), and x_a = X_a + u_a; with
 * P (the lattice path) also into the planes F (0-3) and x (4-5) of P */
static inline void referential_finish(sph_model *m, int a, const double *u, const double G[4], double s0, double s1,
                                      double *P)
{
  const double ua0 = u[2 * a], ua1 = u[2 * a + 1];
  const double x0 = m->lat->X[2 * a] + ua0, x1 = m->lat->X[2 * a + 1] + ua1;
  double *F = m->F + 4 * a;
  sph_pair_deformation(G, ua0, ua1, s0, s1, F);
  m->x[2 * a] = x0;
  m->x[2 * a + 1] = x1;
  if (P) {
    const size_t n = (size_t)m->nb;
    P[a] = F[0], P[n + a] = F[1], P[2 * n + a] = F[2], P[3 * n + a] = F[3], P[4 * n + a] = x0, P[5 * n + a] = x1;
  }
}

/* F and x at particles a0 <= a < a1 by their general rows (P: as referential_finish) */
static inline void referential_general(sph_model *m, const double *u, int a0, int a1, double *P)
{
  const sph_operator *op = m->ref;
  for (int a = a0; a < a1; a++) {
    double G[4];
    sph_operator_row_gradient(op, u, a, G);
    referential_finish(m, a, u, G, op->S[2 * a], op->S[2 * a + 1], P);
  }
}

/* Stencil entries a pass of the F sweep: its accumulators are loaded and stored once a pass. */
#define REFERENTIAL_PASS 4

/* entries k <= k + j < k + E of the stencil into the sums G of the n particles c0 + i stride (E <=
 * REFERENTIAL_PASS and stride compile-time constants at each call: the entry loop unrolls, the particle
 * loop vectorises); each particle's sums still take the entries in order */
static inline void referential_stencil_pass(const sph_stencil *st, const double *u, int c0, int n, const int stride,
                                            int k, const int E, double *restrict G0, double *restrict G1,
                                            double *restrict G2, double *restrict G3)
{
  const double *g = st->g + 2 * k, *ue[REFERENTIAL_PASS];
  for (int j = 0; j < E; j++)
    ue[j] = u + 2 * (c0 + st->off[k + j]);
  for (int i = 0; i < n; i++) {
    double G[4] = {G0[i], G1[i], G2[i], G3[i]};
    for (int j = 0; j < E; j++)
      sph_pair_gradient(ue[j][2 * i * stride], ue[j][2 * i * stride + 1], g[2 * j], g[2 * j + 1], G);
    G0[i] = G[0], G1[i] = G[1], G2[i] = G[2], G3[i] = G[3];
  }
}

/* the same by the stencil: neighbours a + off[k], entries g[k], at the n <= SPH_STENCIL_BLOCK particles
 * a = c0 + i stride, the entry k outer and the particle inner (a loop the compiler vectorises); each
 * particle's sum still runs over k in order, so the sums are those of the particle-outer loop bit for
 * bit. F and x go to the model's arrays and the planes P. */
static inline void referential_stencil_block(sph_model *m, const sph_stencil *st, const double *u, int c0, int n,
                                             const int stride, double *restrict P)
{
  const int K = st->K;
  const size_t nb = (size_t)m->nb;
  const double S0 = st->S[0], S1 = st->S[1];
  const double *restrict X = m->lat->X;
  double *restrict x = m->x, *restrict F = m->F;
  double G0[SPH_STENCIL_BLOCK], G1[SPH_STENCIL_BLOCK], G2[SPH_STENCIL_BLOCK], G3[SPH_STENCIL_BLOCK];
  for (int i = 0; i < n; i++)
    G0[i] = G1[i] = G2[i] = G3[i] = 0.0;
  int k = 0;
  for (; k + REFERENTIAL_PASS <= K; k += REFERENTIAL_PASS)
    referential_stencil_pass(st, u, c0, n, stride, k, REFERENTIAL_PASS, G0, G1, G2, G3);
  for (; k + 2 <= K; k += 2) /* the rest two a pass */
    referential_stencil_pass(st, u, c0, n, stride, k, 2, G0, G1, G2, G3);
  if (k < K) /* the last of an odd K (a band line) */
    referential_stencil_pass(st, u, c0, n, stride, k, 1, G0, G1, G2, G3);
  for (int i = 0; i < n; i++) { /* referential_finish over the block */
    const int a = c0 + i * stride;
    const double ua0 = u[2 * a], ua1 = u[2 * a + 1];
    const double x0 = X[2 * a] + ua0, x1 = X[2 * a + 1] + ua1, G[4] = {G0[i], G1[i], G2[i], G3[i]};
    double Fa[4];
    sph_pair_deformation(G, ua0, ua1, S0, S1, Fa);
    x[2 * a] = x0, x[2 * a + 1] = x1;
    F[4 * a] = Fa[0], F[4 * a + 1] = Fa[1], F[4 * a + 2] = Fa[2], F[4 * a + 3] = Fa[3];
    P[a] = Fa[0], P[nb + a] = Fa[1], P[2 * nb + a] = Fa[2], P[3 * nb + a] = Fa[3], P[4 * nb + a] = x0,
    P[5 * nb + a] = x1;
  }
}

/* particles a0 <= a < a1 of one lattice row by the stencil st, in blocks of SPH_STENCIL_BLOCK */
static inline void referential_stencil(sph_model *m, const sph_stencil *st, const double *u, int a0, int a1,
                                       double *restrict P)
{
  for (int c0 = a0; c0 < a1; c0 += SPH_STENCIL_BLOCK)
    referential_stencil_block(m, st, u, c0, a1 - c0 < SPH_STENCIL_BLOCK ? a1 - c0 : SPH_STENCIL_BLOCK, 1, P);
}

/* F and x of this thread's lattice rows from jb (a block, sph_stencil_block: returns its end): the band
 * columns' particles down each column, then each row by its spans: the stencil rows by the stencil, a
 * band row's by its stencil, the rest by their rows (sph_stencil_spans) */
static int referential_rows(sph_model *m, const sph_stencil *st, const double *u, int jb, int j1, double *P)
{
  const int nx = m->lat->nx;
  int r0, r1;
  const int je = sph_stencil_block(st, SPH_STENCIL_F, jb, j1, &r0, &r1);
  for (int c = 0; r0 < r1 && c < st->ncolumn[SPH_STENCIL_F]; c++) {
    const sph_stencil_span *col = st->column[SPH_STENCIL_F] + c;
    referential_stencil_block(m, col->by, u, r0 * nx + col->i0, r1 - r0, nx, P);
  }
  for (int j = jb; j < je; j++) {
    const sph_stencil_span *sp, *end;
    for (sp = sph_stencil_spans(st, SPH_STENCIL_F, j, &end); sp < end; sp++)
      if (!sp->by)
        referential_general(m, u, j * nx + sp->i0, j * nx + sp->i1, P);
      else if (sp->side < 0)
        referential_stencil(m, sp->by, u, j * nx + sp->i0, j * nx + sp->i1, P);
  }
  return je;
}

static void referential_deformation(sph_model *m, const double *u)
{
  const int nb = m->nb;
  const referential_lattice *d = m->form_data;
  if (d) {
#pragma omp parallel if (nb >= SPH_OMP_MIN)
    {
      int j0, j1;
      sph_parallel_static(m->lat->ny, &j0, &j1);
      for (int jb = j0; jb < j1;)
        jb = referential_rows(m, d->st, u, jb, j1, d->P);
    }
    return;
  }
#pragma omp parallel for schedule(static) if (nb >= SPH_OMP_MIN)
  for (int a = 0; a < nb; a++)
    referential_general(m, u, a, a + 1, NULL);
}

/* the stress planes the stencil sweeps read: plane q of P holds Pi[4 a + q] at a, a0 <= a < a1 */
static inline void referential_stress_planes(double *restrict P, size_t nb, const double *restrict Pi, int a0, int a1)
{
  for (int a = a0; a < a1; a++)
    P[a] = Pi[4 * a], P[nb + a] = Pi[4 * a + 1], P[2 * nb + a] = Pi[4 * a + 2], P[3 * nb + a] = Pi[4 * a + 3];
}

/* The lattice path on every thread of a parallel region (or outside one): F and Pi = V P(F) per lattice
 * row while the row is in cache, the hourglass scalars, then the force, each an orphaned
 * schedule(static) loop over the lattice rows ending in a barrier (the next reads the neighbours' rows);
 * thread 0 writes dW_hg/dt and the timers. The same code on every thread. */
static int referential_rhs_team(sph_model *m, referential_lattice *d, const double *y, double *dydt)
{
  const sph_stencil *st = d->st;
  const int nb = m->nb, nx = m->lat->nx, ny = m->lat->ny, ns = m->nstate;
  const double *u = y, *v = y + 2 * nb;
  double t0 = sph_clock();
  int bad = INT_MAX, j0, j1;
  sph_parallel_static(ny, &j0, &j1);
  for (int jb = j0, je; jb < j1; jb = je) {
    je = referential_rows(m, st, u, jb, j1, d->P);
    for (int j = jb; j < je; j++) {
      const int row = j * nx;
      const size_t b = sph_material_piola(&m->p.mat, (size_t)nx, m->F + 4 * row,
                                          ns ? m->state + (size_t)ns * row : NULL, m->lat->V + row, m->Pi + 4 * row,
                                          NULL);
      if (b && row + (int)b - 1 < bad)
        bad = row + (int)b - 1;
      referential_stress_planes(d->P + 6 * (size_t)nb, (size_t)nb, m->Pi, row, row + nx);
    }
  }
  if (bad != INT_MAX) {
#pragma omp critical(referential_bad)
    if (bad < d->bad)
      d->bad = bad;
  }
#pragma omp barrier
  if (d->bad != INT_MAX) { /* on every thread: the general stress pass names the particle */
#pragma omp barrier
#pragma omp master
    {
      d->bad = INT_MAX;
      d->rc = sph_model_stress(m, NULL, NULL);
    }
#pragma omp barrier
    return d->rc;
  }
  double t1 = sph_clock();
  const int ganz = m->p.hourglass == SPH_HG_FORCE;
  if (ganz)
    sph_hourglass_scalars_lattice(m->hourglass, st, m->lat, m->ref, m->F, m->x, d->P);
  double t2 = sph_clock();
  const sph_force_terms terms = {.nb = nb,
                                 .op = m->ref,
                                 .T = m->Pi,
                                 .ref = m->ref,
                                 .x = m->x,
                                 .mass = m->mass,
                                 .fixed = m->lat->fixed,
                                 .hg_half = ganz ? m->hourglass->half_scalar : NULL,
                                 .T_planes = d->P + 6 * (size_t)nb,
                                 .x_planes = d->P + 4 * (size_t)nb};
  const double whg = sph_force_lattice(&terms, st, nx, ny, v, dydt);
#pragma omp atomic /* two threads: 0 + a + b either way, as a reduction */
  d->whg += whg;
#pragma omp barrier
#pragma omp master
  {
    dydt[m->whg_index] = d->whg;
    d->whg = 0.0;
    m->timers.F += t1 - t0;
    m->timers.hourglass += t2 - t1;
    m->timers.force += sph_clock() - t2;
    m->timers.rhs_calls++;
    m->timers.lattice_calls++;
  }
  return SPH_OK;
}

/* The lattice path: inside the integrator's parallel region (sph_rk3_split.team) on its threads, else
 * in a parallel region of its own above SPH_OMP_MIN particles. */
static int referential_rhs_lattice(sph_model *m, referential_lattice *d, const double *y, double *dydt)
{
  /* a model whose stencil rows were not released (sph_model_alloc alone, not sph_run) sweeps the full rows:
   * their transposed entries are stored at its first right-hand side (sph_run's team never sees that) */
  const int unreleased = !m->ref->stencil && !m->ref->g_transposed;
#ifdef _OPENMP
  if (omp_in_parallel()) {
    if (unreleased) {
#pragma omp master
      sph_error(SPH_EINVAL, "the lattice path in a team before its stencil rows were released");
      return SPH_EINVAL;
    }
    return referential_rhs_team(m, d, y, dydt);
  }
#endif
  if (unreleased && sph_operator_transpose(m->ref))
    return SPH_ENOMEM;
  int rc = SPH_OK;
#pragma omp parallel if (m->nb >= SPH_OMP_MIN)
  {
    const int r = referential_rhs_team(m, d, y, dydt);
#pragma omp master
    rc = r;
  }
  return rc;
}

static int referential_rhs(sph_model *m, const double *y, double *dydt)
{
  if (m->form_data)
    return referential_rhs_lattice(m, m->form_data, y, dydt);
  const int nb = m->nb;
  const double *u = y, *v = y + 2 * nb;
  double t0 = sph_clock();
  referential_deformation(m, u);
  double t1 = sph_clock();
  m->timers.F += t1 - t0;
  int rc = sph_model_stress(m, NULL, NULL);
  if (rc)
    return rc;
  double t2 = sph_clock();
  m->timers.stress += t2 - t1;
  const int mode = m->p.hourglass;
  if (mode == SPH_HG_PENALTY)
    sph_hourglass_penalty(m->hourglass, m->lat, m->ref, m->F, u, m->Pi);
  else if (mode == SPH_HG_FORCE)
    sph_hourglass_scalars(m->hourglass, m->lat, m->ref, m->F, m->x);
  double t3 = sph_clock();
  m->timers.hourglass += t3 - t2;
  const sph_force_terms terms = {.nb = nb,
                                 .op = m->ref,
                                 .T = m->Pi,
                                 .V = m->lat->V,
                                 .ref = m->ref,
                                 .hg_scalar = mode == SPH_HG_FORCE ? m->hourglass->scalar : NULL,
                                 .penalty = mode == SPH_HG_PENALTY ? m->hourglass->penalty_force : NULL,
                                 .x = m->x,
                                 .mass = m->mass,
                                 .fixed = m->lat->fixed};
  dydt[m->whg_index] = m->p.force == SPH_FORCE_COLLOCATION ? sph_force_collocation(&terms, 1, v, dydt)
                                                            : sph_force_adjoint(&terms, v, dydt);
  m->timers.force += sph_clock() - t3;
  m->timers.rhs_calls++;
  return SPH_OK;
}

const sph_form_type sph_form_referential = {.name = "referential",
                                            .nF = 0,
                                            .alloc = referential_alloc,
                                            .free = referential_free,
                                            .deformation = referential_deformation,
                                            .rhs = referential_rhs,
                                            .euler = NULL,
                                            .release = referential_release};
