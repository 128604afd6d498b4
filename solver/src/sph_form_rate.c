/* The rate form (SPEC section 2, eq. 9): F integrated in the state with dF/dt = L F,
 * L_a = sum_b V_b (v_b - v_a) (x) grad W~_b(x_a) (eq. 6) by the corrected kernel rebuilt at the
 * current positions and volumes V_b = J_b V_b^0 at every right-hand side, and the internal force
 * the adjoint of that operator applied to V sigma (or its collocation form). Two table entries:
 * "rate" integrates dF/dt = L F with the rest of the state; "rate-exp" advances F <- exp(dt L) F in
 * every Euler substep of the integrator. State y = [u (2 nb), v (2 nb), F (4 nb), W_hg, W_ext].
 * The updated form (a third entry) shares the operator, its smoothing lengths and the force: F = F_r F_0
 * with F_r by the operator of a reference moved to the current configuration after a step whose
 * stretch since the last move exceeds [sph] update_stretch; state y = [u, v, W_hg, W_ext].
 * The referential band ([sph] referential_band = d > 0): the rows a within d h (or the distance d, with
 * referential_band_unit = length) of the clamped particles (or of the clamped-free corners) in the
 * reference keep the reference kernels, F_a by eq. 8 from u (the state's F of such a row stays 1) and
 * T_a = V0_a P_a through the reference operator's adjoint; every row is the adjoint pair of its own
 * gradient, so K + U + W_hg is still conserved. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sph_clock.h"
#include "sph_error.h"
#include "sph_expm.h"
#include "sph_force.h"
#include "sph_model.h"
#include "sph_pair.h"
#include "sph_parallel.h"
#include "sph_stencil.h"
#include "sph_verlet.h"

/* A thread's terms set aside, a cache line apart from the next thread's (their counts change at every term) */
struct rate_asides {
  sph_force_aside below, above;
  char apart[64];
};

typedef struct {
  sph_verlet *verlet; /* the current operator (updated form: the operator at the reference) */
  double *pos;        /* positions of all lattice points, 2 n (layers at rest); updated: the reference */
  double *V;          /* current volumes of all lattice points, n (layers: V0); updated: at the reference */
  double *h;          /* smoothing length per body particle (adaptive smoothing), NULL: fixed h */
  double *L;          /* velocity gradient per body particle, 4 each; updated: F_r */
  double *Vsigma;     /* V0_a P_a F_a^T per body particle, 4 each (rate: V_a sigma_a); updated: V0_a P_a F_0a^T */
  double *F0;         /* updated form: F at the reference, 4 per body particle */
  double *u_F;        /* updated form: the displacements m->x and m->F were last computed from, 2 per body particle */
  int F_current;      /* updated form: u_F holds them (the step's check leaves F for the next right-hand side) */
  long updates;       /* updated form: moves of the reference */
  int kernels_built;  /* rate_kernels = step: this step's first right-hand side has built the current kernels */
  unsigned char *band; /* rows of the referential band, nb; NULL: no band */
  int *band_rows, nband; /* the band's rows in index order, their number */
  unsigned char *band_near; /* rows whose reference row holds a band row or is one (the band's stress reaches them) */
  double *Tref;       /* the band rows' V0_a P_a, 0 elsewhere, 4 per body particle */
  /* The hourglass force on the reference lattice's stencil (sph_stencil.h), NULL: on the reference lists */
  sph_stencil *st;
  double *planes;     /* 6 planes of nb: F (4), x (2), component q of particle a at q nb + a */
  double *hg_force;   /* the Ganzenmueller force, 2 per body particle */
  /* The adjoint force by the rows that hold its terms (sph_force_scatter_rows), so the kernels' rows store no
   * g_transposed: the rate form with the adjoint force, a kernel evaluated by rows (not corrected-fd) and at
   * least rate_scatter_min body particles */
  int scatter;
  double *acc;        /* the stress sums, 4 lanes per body particle */
  double *vhg;        /* v . f_hg per body particle */
  struct rate_asides *aside; /* per thread, the terms to the rows below its range and above it */
  int nasides;        /* the threads aside has room for */
} rate_data;

static void rate_free(void *data)
{
  rate_data *r = data;
  if (!r)
    return;
  sph_verlet_free(r->verlet);
  free(r->pos);
  free(r->V);
  free(r->h);
  free(r->L);
  free(r->Vsigma);
  free(r->F0);
  free(r->u_F);
  free(r->band);
  free(r->band_rows);
  free(r->band_near);
  free(r->Tref);
  sph_stencil_free(r->st);
  free(r->planes);
  free(r->hg_force);
  free(r->acc);
  free(r->vhg);
  for (int t = 0; t < r->nasides; t++)
    sph_force_aside_free(&r->aside[t].below), sph_force_aside_free(&r->aside[t].above);
  free(r->aside);
  free(r);
}

/* The band: body rows within d h, or d with referential_band_unit = length (reference distance, 1e-9 dx
 * of slack for the lattice's rounding), of the clamped body particles, or of the clamped-free corners
 * (the ends of a clamped edge whose other edge there is free). Sets r->band, r->Tref and the rows the
 * current operator skips. */
static int rate_band_alloc(sph_model *m, rate_data *r)
{
  const int nb = m->nb;
  const double R = m->p.referential_band * (m->p.referential_band_length ? 1.0 : m->h) + 1e-9 * m->lat->dx;
  const double W = m->p.W, H = m->p.H, *X = m->lat->X;
  const int *cl = m->p.clamped; /* bottom, right, top, left; corner k between edge k and edge k + 1 */
  const double corner[4][2] = {{W, 0}, {W, H}, {0, H}, {0, 0}};
  r->band = calloc((size_t)nb, 1);
  r->band_rows = malloc((size_t)nb * sizeof *r->band_rows);
  r->band_near = calloc((size_t)nb, 1);
  r->Tref = calloc(4 * (size_t)nb, sizeof *r->Tref);
  int *clamped = malloc((size_t)nb * sizeof *clamped), nc = 0; /* the clamped body particles */
  if (!r->band || !r->band_rows || !r->band_near || !r->Tref || !clamped) {
    free(clamped);
    return sph_error(SPH_ENOMEM, "out of memory for the referential band");
  }
  for (int b = 0; b < nb; b++)
    if (m->lat->fixed[b])
      clamped[nc++] = b;
  for (int a = 0; a < nb; a++) {
    double d2 = HUGE_VAL;
    for (int k = 0; m->p.referential_band_corners && k < 4; k++)
      if (cl[k] != cl[(k + 1) % 4])
        d2 = fmin(d2, pow(X[2 * a] - corner[k][0], 2) + pow(X[2 * a + 1] - corner[k][1], 2));
    for (int i = 0; !m->p.referential_band_corners && i < nc; i++) {
      const int b = clamped[i];
      d2 = fmin(d2, pow(X[2 * a] - X[2 * b], 2) + pow(X[2 * a + 1] - X[2 * b + 1], 2));
    }
    r->band[a] = d2 <= R * R;
    if (r->band[a])
      r->band_rows[r->nband++] = a;
  }
  free(clamped);
  const sph_operator *ref = m->ref;
  for (int c = 0; c < nb; c++) {
    r->band_near[c] = r->band[c];
    for (int e = ref->start[c]; e < ref->start[c + 1] && !r->band_near[c]; e++)
      r->band_near[c] = ref->idx[e] < nb && r->band[ref->idx[e]];
  }
  sph_verlet_skip(r->verlet, r->band);
  return SPH_OK;
}

/* The hourglass force by the reference lattice's stencil where it applies (sph.operator = auto) */
static int rate_lattice_alloc(sph_model *m, rate_data *r)
{
  if (m->p.hourglass != SPH_HG_FORCE || m->p.operator_general)
    return SPH_OK;
  int rc;
  if (!(r->st = sph_model_stencil_alloc(m, &rc)))
    return rc;
  r->planes = malloc(6 * (size_t)m->nb * sizeof *r->planes);
  r->hg_force = malloc(2 * (size_t)m->nb * sizeof *r->hg_force);
  if (!r->planes || !r->hg_force)
    return sph_error(SPH_ENOMEM, "out of memory for the hourglass force of %d particles", m->nb);
  return SPH_OK;
}

/* with the stencil: the reference rows the hourglass force reads by it go (sph_stencil_release), but those the
 * band's F and stress read (r->band_near: the band rows and those its stress reaches) */
static int rate_release(sph_model *m)
{
  const rate_data *r = m->form_data;
  return r->st ? sph_model_stencil_release(m, r->st, r->band_near) : SPH_OK;
}

static int rate_alloc(sph_model *m)
{
  const size_t nb = (size_t)m->nb, n = (size_t)m->lat->n;
  rate_data *r = calloc(1, sizeof *r);
  m->form_data = r;
  if (!r)
    return sph_error(SPH_ENOMEM, "out of memory for the rate form");
  r->verlet = sph_verlet_alloc(m->lat, m->p.kernel, m->p.kernel_function, m->h, m->p.fd_dh, m->p.skin * m->h);
  if (!r->verlet)
    return SPH_ENOMEM;
  r->pos = malloc(2 * n * sizeof *r->pos);
  r->V = malloc(n * sizeof *r->V);
  r->L = malloc(4 * nb * sizeof *r->L);
  r->Vsigma = malloc(4 * nb * sizeof *r->Vsigma);
  if (m->p.smoothing != SPH_SMOOTHING_FIXED && !(r->h = malloc(nb * sizeof *r->h)))
    return sph_error(SPH_ENOMEM, "out of memory for the rate form");
  if (!r->pos || !r->V || !r->L || !r->Vsigma)
    return sph_error(SPH_ENOMEM, "out of memory for the rate form");
  memcpy(r->V, m->lat->V, n * sizeof *r->V);
  memcpy(r->pos + 2 * nb, m->lat->X + 2 * nb, 2 * (n - nb) * sizeof *r->pos);
  const int rc = rate_lattice_alloc(m, r);
  return rc || m->p.referential_band <= 0 ? rc : rate_band_alloc(m, r);
}

/* The rate form proper (not the updated form): the force by rows where it applies */
static int rate_form_alloc(sph_model *m)
{
  const int rc = rate_alloc(m);
  if (rc)
    return rc;
  rate_data *r = m->form_data;
  r->scatter = m->p.force == SPH_FORCE_ADJOINT && sph_verlet_rows_apart(r->verlet) && m->nb >= m->p.rate_scatter_min;
  if (!r->scatter)
    return SPH_OK;
  r->acc = malloc(4 * (size_t)m->nb * sizeof *r->acc);
  r->vhg = malloc((size_t)m->nb * sizeof *r->vhg);
  if (!r->acc || !r->vhg)
    return sph_error(SPH_ENOMEM, "out of memory for the rate form");
  sph_verlet_transposed(r->verlet, 0);
  return SPH_OK;
}

/* F from the state, x = X + u; the band rows' F_a = 1 + sum_b V0_b u_b (x) grad0 W~_b(X_a) - u_a (x) S0_a
 * (eq. 8, the referential form's sums in its order) */
static void rate_deformation(sph_model *m, const double *y)
{
  const rate_data *r = m->form_data;
  const int nb = m->nb;
  const double *X = m->lat->X, *Fy = y + 4 * nb;
  const sph_operator *op = m->ref;
  double *F = m->F, *x = m->x;
#pragma omp parallel if (nb >= SPH_OMP_MIN)
  {
#pragma omp for schedule(static)
    for (int a = 0; a < nb; a++) {
      for (int q = 0; q < 4; q++)
        F[4 * a + q] = Fy[4 * a + q];
      x[2 * a] = X[2 * a] + y[2 * a];
      x[2 * a + 1] = X[2 * a + 1] + y[2 * a + 1];
    }
#pragma omp for schedule(static)
    for (int i = 0; i < r->nband; i++) {
      const int a = r->band_rows[i];
      double G[4];
      sph_operator_row_gradient(op, y, a, G);
      sph_pair_deformation(G, y[2 * a], y[2 * a + 1], op->S[2 * a], op->S[2 * a + 1], F + 4 * a);
    }
  }
}

/* C = A B of 2 x 2 matrices stored by rows */
static inline void rate_product(const double A[4], const double B[4], double C[4])
{
  C[0] = A[0] * B[0] + A[1] * B[2];
  C[1] = A[0] * B[1] + A[1] * B[3];
  C[2] = A[2] * B[0] + A[3] * B[2];
  C[3] = A[2] * B[1] + A[3] * B[3];
}

/* The adaptive smoothing length of particle a from its F: h sqrt(J) keeps h_a^2 / V_a = h^2 / V0_a
 * (the neighbour count of an isotropic deformation); h lambda_max(F), lambda_max^2 the largest
 * eigenvalue of C = F^T F, keeps the reference neighbours X_b within S h of X_a inside S h_a. */
static double rate_smoothing(int mode, double h, const double F[4])
{
  if (mode == SPH_SMOOTHING_VOLUME)
    return h * sqrt(F[0] * F[3] - F[1] * F[2]);
  const double c11 = F[0] * F[0] + F[2] * F[2], c22 = F[1] * F[1] + F[3] * F[3], c12 = F[0] * F[1] + F[2] * F[3];
  return h * sqrt(0.5 * (c11 + c22 + hypot(c11 - c22, 2.0 * c12)));
}

/* The Ganzenmueller scalars and force by the stencil r->st, from F and x in planes (the same numbers as
 * on the reference lists, sph_force_hourglass_lattice) */
static void rate_hourglass_lattice(sph_model *m, rate_data *r)
{
  const int nb = m->nb, nx = m->lat->nx, ny = m->lat->ny;
  double *P = r->planes;
  const sph_force_terms terms = {.nb = nb, .ref = m->ref, .x = m->x, .hg_half = m->hourglass->half_scalar,
                                 .x_planes = P + 4 * (size_t)nb};
#pragma omp parallel if (nb >= SPH_OMP_MIN)
  {
#pragma omp for schedule(static)
    for (int a = 0; a < nb; a++) {
      const double *F = m->F + 4 * a, *x = m->x + 2 * a;
      P[a] = F[0], P[nb + a] = F[1], P[2 * nb + a] = F[2], P[3 * nb + a] = F[3], P[4 * nb + a] = x[0],
      P[5 * nb + a] = x[1];
    }
    sph_hourglass_scalars_lattice(m->hourglass, r->st, m->lat, m->ref, m->F, m->x, P);
    sph_force_hourglass_lattice(&terms, r->st, nx, ny, r->hg_force);
  }
  m->timers.hg_stencil_calls++;
}

/* The stress, T_a = V0_a P_a Fs_a^T and the hourglass scalars, after F and x are set (t1: when that part
 * began, for the timers) */
static int rate_stress(sph_model *m, rate_data *r, const double *Fs, double t1)
{
  const int nb = m->nb;
  const int rc = sph_model_stress(m, NULL, NULL);
  if (rc)
    return rc;
  /* rate: V sigma = V0 P F^T (the Kirchhoff stress times V0); a band row: V sigma = 0 and T_a = V0_a P_a
   * through the reference operator (Tref stays 0 at the other rows) */
#pragma omp parallel if (nb >= SPH_OMP_MIN)
  {
#pragma omp for schedule(static)
    for (int a = 0; a < nb; a++) {
      const double *P = m->Pi + 4 * a, *F = Fs + 4 * a;
      double *S = r->Vsigma + 4 * a;
      S[0] = P[0] * F[0] + P[1] * F[1];
      S[1] = P[0] * F[2] + P[1] * F[3];
      S[2] = P[2] * F[0] + P[3] * F[1];
      S[3] = P[2] * F[2] + P[3] * F[3];
    }
#pragma omp for schedule(static)
    for (int i = 0; i < r->nband; i++) {
      const int a = r->band_rows[i];
      for (int q = 0; q < 4; q++)
        r->Vsigma[4 * a + q] = 0.0, r->Tref[4 * a + q] = m->Pi[4 * a + q];
    }
  }
  const double t2 = sph_clock();
  m->timers.stress += t2 - t1;
  const int ganz = m->p.hourglass == SPH_HG_FORCE;
  if (ganz && r->st)
    rate_hourglass_lattice(m, r);
  else if (ganz)
    sph_hourglass_scalars(m->hourglass, m->lat, m->ref, m->F, m->x);
  m->timers.hourglass += sph_clock() - t2;
  return SPH_OK;
}

/* The terms of the force through op: terms; with the band, cur (the stress through op) and band (through the
 * reference lists, with the hourglass force), for sph_force_adjoint_mixed */
static void rate_terms(const sph_model *m, const rate_data *r, const sph_operator *op, sph_force_terms *terms,
                       sph_force_terms *cur, sph_force_terms *band)
{
  const int ganz = m->p.hourglass == SPH_HG_FORCE;
  const sph_force_terms t = {.nb = m->nb,
                             .op = op,
                             .T = r->Vsigma,
                             .V = r->V,
                             .ref = m->ref,
                             .hg_scalar = ganz && !r->st ? m->hourglass->scalar : NULL,
                             .hg_force = ganz && r->st ? r->hg_force : NULL,
                             .penalty = NULL,
                             .x = m->x,
                             .mass = m->mass,
                             .fixed = m->lat->fixed};
  *terms = *cur = *band = t;
  cur->hg_scalar = NULL;
  cur->hg_force = NULL;
  band->op = m->ref;
  band->T = r->Tref;
  band->rows = r->band_near;
}

/* rate_stress, then the adjoint (or collocation) force through op; with G (the adjoint force only)
 * G_a = sum_b v_b (x) g_ab in the force's pass */
static int rate_force(sph_model *m, rate_data *r, const sph_operator *op, const double *Fs, const double *y,
                      double *dydt, double t1, double *G)
{
  const int nb = m->nb;
  const int rc = rate_stress(m, r, Fs, t1);
  if (rc)
    return rc;
  const double t3 = sph_clock();
  sph_force_terms terms, cur, band;
  rate_terms(m, r, op, &terms, &cur, &band);
  const double *vv = y + 2 * nb;
  if (r->band) /* each row's stress through its own operator, the hourglass force of the reference lists */
    dydt[m->whg_index] = sph_force_adjoint_mixed(&cur, &band, vv, dydt, G);
  else if (G)
    dydt[m->whg_index] = sph_force_adjoint_gradient(&terms, vv, dydt, G);
  else
    dydt[m->whg_index] = m->p.force == SPH_FORCE_COLLOCATION ? sph_force_collocation(&terms, 0, vv, dydt)
                                                              : sph_force_adjoint(&terms, vv, dydt);
  m->timers.force += sph_clock() - t3;
  m->timers.rhs_calls++;
  return SPH_OK;
}

enum { RATE_BLOCK = 64 }; /* the rows of forces between two steps of the evaluation */

/* The kernels' rows a0 <= a < a1; *bad: the first singular row met (-1: none yet) */
static inline void rate_rows(sph_verlet *v, int a0, int a1, int *bad)
{
  const int row = sph_verlet_rows(v, a0, a1);
  *bad = *bad < 0 ? row : *bad;
}

/* After sph_verlet_prepare and rate_stress: the current kernels' rows, and the adjoint force of each row as
 * soon as the rows it reads (within sph_verlet_reach of it) are evaluated, so that its lists are read while
 * still in cache. Each thread takes its range of rows (those of the static schedule) and first evaluates those
 * that the neighbouring threads' rows read (its first and last reach rows), then, after a barrier, the rest
 * ahead of its forces;
 * ranges shorter than twice the reach: all rows, a barrier, then the forces. The same numbers as the
 * evaluation followed by sph_force_adjoint(_mixed): each row's sums are unchanged, and each thread sums its
 * part of dW_hg/dt over the same rows in the same order. */
static int rate_rows_force(sph_model *m, rate_data *r, const double *v, double *dydt)
{
  const int nb = m->nb, reach = sph_verlet_reach(r->verlet);
  sph_force_terms terms, cur, band;
  rate_terms(m, r, sph_verlet_operator(r->verlet), &terms, &cur, &band);
  const sph_force_terms *ct = r->band ? &cur : &terms, *bt = r->band ? &band : NULL;
  double whg = 0.0;
  int first = nb; /* the lowest singular row */
#pragma omp parallel reduction(+ : whg) reduction(min : first) if (nb >= SPH_OMP_MIN)
  {
    int lo, hi; /* the rows of sph_force_adjoint's thread, so that its part of dW_hg/dt sums the same rows */
    sph_parallel_static(nb, &lo, &hi);
#ifdef _OPENMP
    const int nt = omp_get_num_threads();
#else
    const int nt = 1;
#endif
    int bad = -1;
    if (nb / nt >= 2 * reach + 1) { /* every range at least nb / nt long: the same test on every thread */
      const int head = lo > 0 ? lo + reach : lo, tail = hi < nb ? hi - reach : hi;
      rate_rows(r->verlet, lo, head, &bad);
      rate_rows(r->verlet, tail, hi, &bad);
#pragma omp barrier
      int done = head; /* rows lo .. done - 1 and tail .. hi - 1 evaluated */
      for (int c = lo; c < hi; c += RATE_BLOCK) {
        const int c1 = hi - c < RATE_BLOCK ? hi : c + RATE_BLOCK, need = c1 + reach < tail ? c1 + reach : tail;
        if (need > done) {
          rate_rows(r->verlet, done, need, &bad);
          done = need;
        }
        whg = sph_force_adjoint_rows(ct, bt, v, dydt, c, c1, whg);
      }
    } else {
      rate_rows(r->verlet, lo, hi, &bad);
#pragma omp barrier
      whg = sph_force_adjoint_rows(ct, bt, v, dydt, lo, hi, whg);
    }
    first = bad >= 0 && bad < first ? bad : first;
  }
  if (first < nb)
    return sph_verlet_singular(r->verlet, first);
  dydt[m->whg_index] = whg;
  return SPH_OK;
}

/* L_a = G_a - v_a (x) S_a from G_a in r->L, and dF/dt = L F (eq. 9) into dydt, at the rows a0 <= a < a1 */
static void rate_velocity_rows(const sph_model *m, rate_data *r, const sph_operator *op, const double *v,
                               double *dydt, int a0, int a1)
{
  const double *restrict S = op->S, *restrict F = m->F; /* restrict: no reloads after the stores to L, dF */
  double *restrict L = r->L, *restrict dF = dydt + 4 * (size_t)m->nb;
  for (int a = a0; a < a1; a++) {
    const double s0 = S[2 * a], s1 = S[2 * a + 1], v0 = v[2 * a], v1 = v[2 * a + 1];
    const double La[4] = {L[4 * a] - v0 * s0, L[4 * a + 1] - v0 * s1, L[4 * a + 2] - v1 * s0, L[4 * a + 3] - v1 * s1};
    for (int q = 0; q < 4; q++)
      L[4 * a + q] = La[q];
    rate_product(La, F + 4 * a, dF + 4 * a);
  }
}

/* rate_velocity_rows at every row */
static void rate_velocity_gradient(sph_model *m, rate_data *r, const sph_operator *op, const double *v, double *dydt)
{
  const int nb = m->nb;
#pragma omp parallel if (nb >= SPH_OMP_MIN)
  {
    int lo, hi;
    sph_parallel_static(nb, &lo, &hi);
    rate_velocity_rows(m, r, op, v, dydt, lo, hi);
  }
}

/* After rate_stress: the adjoint force through the current kernels by the rows that hold its terms
 * (sph_force_scatter_rows), and L and dF/dt of each row with its force (rate_velocity_rows); build: after
 * sph_verlet_prepare, each block of rows evaluated just ahead of its terms (G_a with them), else
 * G_a = sum_b v_b (x) g_ab of the built kernels into r->L beside the terms. Each thread takes its range of rows
 * (those of the static schedule) in index order and finishes each row once the rows it takes terms from are
 * done; the terms to the rows within the reach of another thread's range it sets aside, and after a barrier
 * those rows take them, the lower range's first. So every row sums the terms of sph_force_adjoint(_mixed) in
 * its order, on any number of threads; ranges shorter than twice the reach: the rows evaluated by the
 * threads, then the terms on one. dW_hg/dt: each thread sums its range's part in row order, as
 * sph_force_adjoint. */
static int rate_scatter_force(sph_model *m, rate_data *r, const double *v, double *dydt, int build)
{
  const int nb = m->nb, reach = sph_verlet_reach(r->verlet);
  sph_force_terms terms, cur, band;
  rate_terms(m, r, sph_verlet_operator(r->verlet), &terms, &cur, &band);
  const sph_force_terms *ct = r->band ? &cur : &terms, *bt = r->band ? &band : NULL;
  const int *start = ct->op->start;
  double *acc = r->acc, *vhg = r->vhg, *G = build ? NULL : r->L;
  const int nt_max = sph_parallel_threads(nb);
  if (nt_max > r->nasides) {
    struct rate_asides *s = realloc(r->aside, (size_t)nt_max * sizeof *s);
    if (!s)
      return sph_error(SPH_ENOMEM, "out of memory for the rate form's force");
    memset(s + r->nasides, 0, (size_t)(nt_max - r->nasides) * sizeof *s);
    r->aside = s, r->nasides = nt_max;
  }
  double whg = 0.0;
  int first = nb, short_room = 0; /* first: the lowest singular row */
#pragma omp parallel reduction(+ : whg) reduction(min : first) reduction(max : short_room) if (nb >= SPH_OMP_MIN)
  {
    int lo, hi;
    sph_parallel_static(nb, &lo, &hi);
#ifdef _OPENMP
    const int nt = omp_get_num_threads(), id = omp_get_thread_num();
#else
    const int nt = 1, id = 0;
#endif
    sph_force_aside *below = &r->aside[id].below, *above = &r->aside[id].above;
    int bad = -1;
    const int split = nb / nt >= 2 * reach + 1; /* every range at least nb / nt long: the same test on every thread */
    if (split) {
      const int head = lo > 0 ? lo + reach : lo, tail = hi < nb ? hi - reach : hi; /* the rows of this thread alone */
      /* room for the terms of the rows within twice the reach of each end */
      const size_t room_below = lo > 0 ? (size_t)(start[lo + 2 * reach] - start[lo]) : 0;
      const size_t room_above = hi < nb ? (size_t)(start[hi] - start[hi - 2 * reach]) : 0;
      short_room = sph_force_aside_reserve(below, room_below) || sph_force_aside_reserve(above, room_above);
      memset(acc + 4 * (size_t)head, 0, 4 * (size_t)(tail - head) * sizeof *acc);
      int done = head; /* rows head .. done - 1 finished */
      for (int c = lo; c < hi; c += RATE_BLOCK) {
        const int c1 = hi - c < RATE_BLOCK ? hi : c + RATE_BLOCK, ready = c1 == hi || c1 - reach > tail ? tail : c1 - reach;
        if (build)
          rate_rows(r->verlet, c, c1, &bad);
        sph_force_scatter_rows(ct->op, ct->T, nb, c, c1, head, tail, acc, v, G, below, above);
        if (ready > done) {
          sph_force_scatter_finish(ct, bt, acc, v, dydt, done, ready, vhg);
          rate_velocity_rows(m, r, ct->op, v, dydt, done, ready);
          done = ready;
        }
      }
      short_room = short_room || below->n > below->cap || above->n > above->cap;
    } else if (build)
      rate_rows(r->verlet, lo, hi, &bad);
#pragma omp barrier
    const sph_force_aside *prev = id > 0 ? &r->aside[id - 1].above : NULL; /* the lower range's terms above it */
    if (split && lo > 0 && prev->n <= prev->cap && below->n <= below->cap) { /* the rows within the reach of lo */
      const int z0 = lo - reach, z1 = lo + reach;
      memset(acc + 4 * (size_t)z0, 0, 4 * (size_t)(z1 - z0) * sizeof *acc);
      sph_force_scatter_replay(prev, acc);
      sph_force_scatter_replay(below, acc);
      sph_force_scatter_finish(ct, bt, acc, v, dydt, z0, z1, vhg);
      rate_velocity_rows(m, r, ct->op, v, dydt, z0, z1);
    }
    if (!split) {
#pragma omp master
      {
        memset(acc, 0, 4 * (size_t)nb * sizeof *acc);
        sph_force_scatter_rows(ct->op, ct->T, nb, 0, nb, 0, nb, acc, v, G, NULL, NULL);
        sph_force_scatter_finish(ct, bt, acc, v, dydt, 0, nb, vhg);
        rate_velocity_rows(m, r, ct->op, v, dydt, 0, nb);
      }
    }
#pragma omp barrier
    for (int c = lo; c < hi; c++)
      whg -= vhg[c];
    first = bad >= 0 && bad < first ? bad : first;
  }
  if (short_room)
    return sph_error(SPH_ENOMEM, "out of memory for the rate form's force");
  if (first < nb)
    return sph_verlet_singular(r->verlet, first);
  dydt[m->whg_index] = whg;
  return SPH_OK;
}

static int rate_rhs(sph_model *m, const double *y, double *dydt)
{
  rate_data *r = m->form_data;
  const int nb = m->nb;
  const double *v = y + 2 * nb, *Fs = m->F; /* F of the state; the band's rows: eq. 8 */
  const double t0 = sph_clock();
  rate_deformation(m, y);
  /* L_a = sum_b V_b (v_b - v_a) (x) grad W~_b(x_a)  (eq. 6, layers at rest) = G_a - v_a (x) S_a, G_a of the
   * operator's build; dF/dt = L F (eq. 9); a band row: L_a = 0 (its row is skipped), dF/dt = 0. With
   * rate_kernels = step the kernels of the step's first right-hand side serve the others: L and the force
   * stay each other's adjoint, so the power balance holds as with kernels rebuilt at every one; there
   * G_a is summed in the adjoint force's pass over the same rows (the stress depends on F, not on L) */
  const int reuse = m->p.rate_kernels_step && r->kernels_built;
  const int fuse = reuse && m->p.force == SPH_FORCE_ADJOINT;
  const int rows = !reuse && m->p.force == SPH_FORCE_ADJOINT && sph_verlet_rows_apart(r->verlet);
  if (!reuse) {
#pragma omp parallel for schedule(static) if (nb >= SPH_OMP_MIN)
    for (int a = 0; a < nb; a++) {
      r->pos[2 * a] = m->x[2 * a], r->pos[2 * a + 1] = m->x[2 * a + 1];
      r->V[a] = m->lat->V[a] * (Fs[4 * a] * Fs[4 * a + 3] - Fs[4 * a + 1] * Fs[4 * a + 2]); /* V = J V0 */
      if (r->h)
        r->h[a] = rate_smoothing(m->p.smoothing, m->h, Fs + 4 * a);
    }
    int rc = rows ? sph_verlet_prepare(r->verlet, r->pos, r->V, r->h, v, r->L)
                  : sph_verlet_update(r->verlet, r->pos, r->V, r->h, v, r->L);
    m->timers.rebuilds = sph_verlet_builds(r->verlet);
    if (rc)
      return rc;
    r->kernels_built = 1;
  } else if (!fuse)
    sph_verlet_gradient(r->verlet, v, r->L);
  const sph_operator *op = sph_verlet_operator(r->verlet);
  if (rows) { /* the stress first, then the kernels' rows with the force behind them */
    const double t1 = sph_clock();
    m->timers.F += t1 - t0;
    int rc = rate_stress(m, r, m->F, t1);
    if (rc) { /* a singular kernel row is the error, as when the kernels came before the stress */
      const int bad = sph_verlet_rows(r->verlet, 0, nb);
      return bad >= 0 ? sph_verlet_singular(r->verlet, bad) : rc;
    }
    const double t2 = sph_clock();
    rc = r->scatter ? rate_scatter_force(m, r, v, dydt, 1) : rate_rows_force(m, r, v, dydt);
    if (!rc && !r->scatter)
      rate_velocity_gradient(m, r, op, v, dydt);
    m->timers.F += sph_clock() - t2;
    m->timers.rhs_calls++;
    return rc;
  }
  if (!fuse)
    rate_velocity_gradient(m, r, op, v, dydt);
  const double t1 = sph_clock();
  m->timers.F += t1 - t0;
  int rc;
  if (fuse && r->scatter) {
    rc = rate_stress(m, r, m->F, t1);
    const double t3 = sph_clock();
    rc = rc ? rc : rate_scatter_force(m, r, v, dydt, 0);
    m->timers.force += sph_clock() - t3;
    m->timers.rhs_calls++;
  } else
    rc = rate_force(m, r, op, m->F, y, dydt, t1, fuse ? r->L : NULL);
  if (!rc && fuse && !r->scatter) {
    const double t2 = sph_clock();
    rate_velocity_gradient(m, r, op, v, dydt);
    m->timers.F += sph_clock() - t2;
  }
  return rc;
}

/* After a step: the next right-hand side, the next step's first, builds the current kernels */
static int rate_step(sph_model *m, const double *y)
{
  (void)y;
  ((rate_data *)m->form_data)->kernels_built = 0;
  return SPH_OK;
}

/* u, v, W_hg, W_ext forward, F <- exp(dt L) F with L of the last right-hand side (eq. 9) */
static void rate_euler_exp(sph_model *m, double dt, const double *y, const double *k, double *out)
{
  const rate_data *r = m->form_data;
  const int nb = m->nb;
  const size_t iw = m->whg_index;
  out[iw] = y[iw] + dt * k[iw];
  out[iw + 1] = y[iw + 1] + dt * k[iw + 1];
#pragma omp parallel for schedule(static) if (nb >= SPH_OMP_MIN)
  for (int a = 0; a < nb; a++) { /* each thread its particles' u, v and F, as in the right-hand side */
    for (int i = 2 * a; i < 2 * a + 2; i++)
      out[i] = y[i] + dt * k[i], out[2 * nb + i] = y[2 * nb + i] + dt * k[2 * nb + i];
    const double *L = r->L + 4 * a, *F = y + 4 * nb + 4 * a;
    const double A[4] = {dt * L[0], dt * L[1], dt * L[2], dt * L[3]};
    double E[4];
    sph_expm2(A, E);
    double *Fo = out + 4 * nb + 4 * a;
    rate_product(E, F, Fo);
  }
}

const sph_form_type sph_form_rate = {.name = "rate",
                                     .nF = 4,
                                     .alloc = rate_form_alloc,
                                     .free = rate_free,
                                     .deformation = rate_deformation,
                                     .rhs = rate_rhs,
                                     .euler = NULL,
                                     .release = rate_release,
                                     .step = rate_step};

const sph_form_type sph_form_rate_exp = {.name = "rate-exp",
                                         .nF = 4,
                                         .alloc = rate_form_alloc,
                                         .free = rate_free,
                                         .deformation = rate_deformation,
                                         .rhs = rate_rhs,
                                         .euler = rate_euler_exp,
                                         .release = rate_release,
                                         .step = rate_step};

/* The updated form. The reference: positions Xr (r->pos), volumes Vr = J V0 (r->V), smoothing lengths
 * (r->h) and F_0 (r->F0) at the last move; F_r,a = 1 + sum_b V_b w_b (x) grad W~_b(Xr_a) - w_a (x) S_a
 * with w = x - Xr (eq. 8 on the reference), F_a = F_r,a F_0a. U depends on F_r through the fixed
 * operator, so dU/dt = sum_a (V0_a P_a F_0a^T) : dF_r,a/dt and the adjoint of the operator on
 * T_a = V0_a P_a F_0a^T is -dU/dx (no grad-h term between moves). A move sets Xr = x, F_0 = F: then
 * w = 0 exactly, F_r = 1 and F is unchanged. */
static int updated_alloc(sph_model *m)
{
  int rc = rate_alloc(m);
  if (rc)
    return rc;
  rate_data *r = m->form_data;
  const size_t nb = (size_t)m->nb;
  if (!(r->F0 = malloc(4 * nb * sizeof *r->F0)) || !(r->u_F = malloc(2 * nb * sizeof *r->u_F)))
    return sph_error(SPH_ENOMEM, "out of memory for the updated form");
  memcpy(r->pos, m->lat->X, 2 * nb * sizeof *r->pos);
  for (size_t a = 0; a < nb; a++) {
    r->F0[4 * a] = r->F0[4 * a + 3] = 1.0;
    r->F0[4 * a + 1] = r->F0[4 * a + 2] = 0.0;
    if (r->h)
      r->h[a] = m->h;
  }
  rc = sph_verlet_update(r->verlet, r->pos, r->V, r->h, NULL, NULL);
  m->timers.rebuilds = sph_verlet_builds(r->verlet);
  return rc;
}

static void updated_deformation(sph_model *m, const double *y)
{
  rate_data *r = m->form_data;
  const int nb = m->nb;
  const sph_operator *op = sph_verlet_operator(r->verlet);
  const double *X = m->lat->X, *Xr = r->pos;
  r->F_current = 0;
  for (int a = 0; a < 2 * nb; a++)
    m->x[a] = X[a] + y[a];
#pragma omp parallel for schedule(static) if (nb >= SPH_OMP_MIN)
  for (int a = 0; a < nb; a++) {
    double G[4] = {0, 0, 0, 0};
    for (int e = op->start[a]; e < op->start[a + 1]; e++) {
      const int b = op->idx[e];
      if (b >= nb) /* a layer: at rest at its reference */
        continue;
      sph_pair_gradient(m->x[2 * b] - Xr[2 * b], m->x[2 * b + 1] - Xr[2 * b + 1], op->g[2 * e], op->g[2 * e + 1], G);
    }
    const double w0 = m->x[2 * a] - Xr[2 * a], w1 = m->x[2 * a + 1] - Xr[2 * a + 1];
    const double s0 = op->S[2 * a], s1 = op->S[2 * a + 1], *F0 = r->F0 + 4 * a;
    double *R = r->L + 4 * a, *F = m->F + 4 * a;
    R[0] = 1.0 + G[0] - w0 * s0;
    R[1] = G[1] - w0 * s1;
    R[2] = G[2] - w1 * s0;
    R[3] = 1.0 + G[3] - w1 * s1;
    rate_product(R, F0, F);
  }
}

static int updated_rhs(sph_model *m, const double *y, double *dydt)
{
  rate_data *r = m->form_data;
  const double t0 = sph_clock();
  /* F depends on u alone between moves: the step's check computed it at the state the next step starts from */
  if (!r->F_current || memcmp(r->u_F, y, 2 * (size_t)m->nb * sizeof *y))
    updated_deformation(m, y);
  r->F_current = 0;
  const double t1 = sph_clock();
  m->timers.F += t1 - t0;
  return rate_force(m, r, sph_verlet_operator(r->verlet), r->F0, y, dydt, t1, NULL);
}

/* The largest principal stretch deviation |lambda - 1| of F_r over the moving body particles */
static double updated_stretch(const sph_model *m, const rate_data *r)
{
  double smax = 0.0;
  for (int a = 0; a < m->nb; a++) {
    if (m->lat->fixed[a])
      continue;
    const double *R = r->L + 4 * a;
    const double c11 = R[0] * R[0] + R[2] * R[2], c22 = R[1] * R[1] + R[3] * R[3], c12 = R[0] * R[1] + R[2] * R[3];
    const double mid = 0.5 * (c11 + c22), rad = 0.5 * hypot(c11 - c22, 2.0 * c12); /* eigenvalues of F_r^T F_r */
    smax = fmax(smax, fmax(fabs(sqrt(mid + rad) - 1.0), fabs(sqrt(fmax(mid - rad, 0.0)) - 1.0)));
  }
  return smax;
}

static int updated_step(sph_model *m, const double *y)
{
  rate_data *r = m->form_data;
  const int nb = m->nb;
  updated_deformation(m, y);
  if (!(updated_stretch(m, r) > m->p.update_stretch)) {
    memcpy(r->u_F, y, 2 * (size_t)nb * sizeof *y);
    r->F_current = 1;
    return SPH_OK;
  }
  memcpy(r->F0, m->F, 4 * (size_t)nb * sizeof *r->F0);
  memcpy(r->pos, m->x, 2 * (size_t)nb * sizeof *r->pos);
  for (int a = 0; a < nb; a++) {
    const double *F = m->F + 4 * a;
    r->V[a] = m->lat->V[a] * (F[0] * F[3] - F[1] * F[2]); /* V = J V0 */
    if (r->h)
      r->h[a] = rate_smoothing(m->p.smoothing, m->h, F);
  }
  const int rc = sph_verlet_update(r->verlet, r->pos, r->V, r->h, NULL, NULL);
  m->timers.rebuilds = sph_verlet_builds(r->verlet);
  m->timers.reference_updates = ++r->updates;
  return rc;
}

const sph_form_type sph_form_updated = {.name = "updated",
                                        .nF = 0,
                                        .alloc = updated_alloc,
                                        .free = rate_free,
                                        .deformation = updated_deformation,
                                        .rhs = updated_rhs,
                                        .euler = NULL,
                                        .release = rate_release,
                                        .step = updated_step};
