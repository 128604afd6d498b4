#include "sph_model.h"
#include "sph_load.h"

#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sph_cells.h"
#include "sph_clock.h"
#include "sph_error.h"
#include "sph_hourglass.h"
#include "sph_kernel.h"
#include "sph_rk3.h"
#include "sph_rate.h"

#ifdef _OPENMP
#include <omp.h>
#endif

void sph_model_free(sph_model *m)
{
  if (!m)
    return;
  sph_lattice_free(m->lat);
  free(m->m);
  free(m->start);
  free(m->upper);
  free(m->idx);
  free(m->g);
  free(m->gT);
  free(m->S);
  free(m->kp);
  free(m->F);
  free(m->Pi);
  free(m->psi);
  free(m->uhg);
  free(m->fdir);
  free(m->res);
  free(m->x);
  free(m->state);
  free(m->psi_new);
  sph_rate_free(m);
  sph_load_free(m->load);
  free(m->rev);
  free(m->hs);
  free(m);
}

/* Neighbours of every body particle (within 2h, all lattice points); corrected kernel gradients
 * at X_a; entries kept for body neighbours b != a, the rest enters S_a only. */
static int model_build_operator(sph_model *m, double fd_dh)
{
  const sph_lattice *l = m->lat;
  const int nb = m->nb;
  sph_cells *cells = sph_cells_alloc((size_t)l->n, l->X, SPH_KERNEL_SUPPORT * m->h);
  if (!cells)
    return sph_error(SPH_ENOMEM, "out of memory building the cell list");
  size_t cap = 64;
  int *nbr = malloc(cap * sizeof *nbr);
  double *xb = malloc(2 * cap * sizeof *xb), *Vb = malloc(cap * sizeof *Vb);
  double *Wt = malloc(cap * sizeof *Wt), *gW = malloc(2 * cap * sizeof *gW);
  m->start = malloc(((size_t)nb + 1) * sizeof *m->start);
  m->upper = malloc(((size_t)nb + 1) * sizeof *m->upper);
  int rc = (!nbr || !xb || !Vb || !Wt || !gW || !m->start || !m->upper) ? SPH_ENOMEM : SPH_OK;
  size_t total = 0;
  for (int pass = 0; pass < 2 && !rc; pass++) {
    if (pass == 1) {
      m->idx = malloc((total ? total : 1) * sizeof *m->idx);
      m->g = malloc(2 * (total ? total : 1) * sizeof *m->g);
      m->gT = malloc(2 * (total ? total : 1) * sizeof *m->gT);
      m->kp = malloc((total ? total : 1) * sizeof *m->kp);
      m->rev = malloc((total ? total : 1) * sizeof *m->rev);
      m->hs = malloc((total ? total : 1) * sizeof *m->hs);
      if (!m->idx || !m->g || !m->gT || !m->kp || !m->rev || !m->hs) {
        rc = SPH_ENOMEM;
        break;
      }
    }
    size_t e = 0;
    for (int a = 0; a < nb && !rc; a++) {
      size_t k = sph_cells_query(cells, l->X + 2 * a, cap, nbr);
      if (k > cap) {
        cap = 2 * k;
        int *n2 = realloc(nbr, cap * sizeof *nbr);
        double *x2 = realloc(xb, 2 * cap * sizeof *xb), *v2 = realloc(Vb, cap * sizeof *Vb);
        double *w2 = realloc(Wt, cap * sizeof *Wt), *g2 = realloc(gW, 2 * cap * sizeof *gW);
        nbr = n2 ? n2 : nbr;
        xb = x2 ? x2 : xb;
        Vb = v2 ? v2 : Vb;
        Wt = w2 ? w2 : Wt;
        gW = g2 ? g2 : gW;
        if (!n2 || !x2 || !v2 || !w2 || !g2) {
          rc = SPH_ENOMEM;
          break;
        }
        k = sph_cells_query(cells, l->X + 2 * a, cap, nbr);
      }
      for (size_t i = 1; i < k; i++) /* index order: contiguous memory access, pairs b > a at the end */
        for (size_t j = i; j > 0 && nbr[j - 1] > nbr[j]; j--) {
          const int t = nbr[j];
          nbr[j] = nbr[j - 1];
          nbr[j - 1] = t;
        }
      if (pass == 0) {
        m->start[a] = (int)total;
        for (size_t i = 0; i < k; i++)
          total += nbr[i] < nb && nbr[i] != a;
        continue;
      }
      for (size_t i = 0; i < k; i++) {
        xb[2 * i] = l->X[2 * nbr[i]];
        xb[2 * i + 1] = l->X[2 * nbr[i] + 1];
        Vb[i] = l->V[nbr[i]];
      }
      rc = sph_correct_eval(m->kernel, m->h, fd_dh, l->X + 2 * a, k, xb, Vb, Wt, gW);
      if (rc) {
        rc = sph_error(rc, "particle %d at (%g, %g): %s", a, l->X[2 * a], l->X[2 * a + 1], sph_error_message());
        break;
      }
      m->S[2 * a] = m->S[2 * a + 1] = 0.0;
      for (size_t i = 0; i < k; i++) {
        const int b = nbr[i];
        if (b == a)
          continue;
        const double g0 = Vb[i] * gW[2 * i], g1 = Vb[i] * gW[2 * i + 1];
        m->S[2 * a] += g0; /* S_a = sum_{b != a} V_b grad W~_b(X_a) */
        m->S[2 * a + 1] += g1;
        if (b >= nb)
          continue;
        const double d0 = xb[2 * i] - l->X[2 * a], d1 = xb[2 * i + 1] - l->X[2 * a + 1];
        const double r2 = d0 * d0 + d1 * d1;
        m->idx[e] = b;
        m->g[2 * e] = g0;
        m->g[2 * e + 1] = g1;
        /* Ganzenmueller (2015) stiffness g E V_a V_b W_ab / |X_ab|^2 */
        m->kp[e] = m->hg_coeff * m->E_young * l->V[a] * l->V[b] * sph_kernel_w(m->h, sqrt(r2)) / r2;
        e++;
      }
    }
    if (pass == 0)
      m->start[nb] = (int)total;
  }
  /* transposed operator: gT(a->b) = g(b->a) */
  for (int a = 0; a < nb && !rc; a++)
    m->upper[a] = m->start[a];
  for (int a = 0; a < nb && !rc; a++)
    for (int e = m->start[a]; e < m->start[a + 1]; e++) {
      const int b = m->idx[e];
      int f = m->start[b];
      while (f < m->start[b + 1] && m->idx[f] != a)
        f++;
      if (f == m->start[b + 1]) {
        rc = sph_error(SPH_EINVAL, "asymmetric neighbour lists at particles %d and %d", a, b);
        break;
      }
      m->gT[2 * e] = m->g[2 * f];
      m->gT[2 * e + 1] = m->g[2 * f + 1];
      m->rev[e] = f;
      if (b < a)
        m->upper[a] = e + 1; /* first entry with b > a */
    }
  if (rc == SPH_ENOMEM)
    sph_error(rc, "out of memory building the gradient operator");
  free(nbr);
  free(xb);
  free(Vb);
  free(Wt);
  free(gW);
  sph_cells_free(cells);
  return rc;
}

sph_model *sph_model_alloc(const sph_case *c, int nx, int ny)
{
  sph_model *m = calloc(1, sizeof *m);
  if (!m) {
    sph_error(SPH_ENOMEM, "out of memory");
    return NULL;
  }
  m->lat = sph_lattice_alloc(c->W, c->H, nx, ny, c->clamped, c->clamp_layers);
  if (!m->lat) {
    sph_error(SPH_ENOMEM, "out of memory for %d x %d particles", nx, ny);
    free(m);
    return NULL;
  }
  m->nb = m->lat->n_body;
  m->h = c->kh * m->lat->dx;
  m->rho0 = c->rho0;
  m->kernel = c->kernel;
  m->hourglass = c->hourglass;
  m->hg_coeff = c->hg_coeff;
  m->mat.mu = c->mu;
  m->mat.k = c->k;
  m->mat.eta = c->eta;
  m->mat.type = c->model == SPH_MODEL_MAXWELL ? &sph_material_maxwell : &sph_material_neohooke;
  m->deformation = c->deformation;
  m->force = c->force;
  m->fd_dh = c->fd_dh;
  m->rate_exp = c->rate_exp;
  m->iwhg = (m->deformation == SPH_DEFORMATION_RATE ? 8 : 4) * (size_t)m->nb;
  if (m->hourglass == SPH_HG_PENALTY && (m->deformation == SPH_DEFORMATION_RATE || m->force == SPH_FORCE_COLLOCATION)) {
    sph_error(SPH_EINVAL, "%s: [sph] hourglass = penalty needs deformation = referential and force = adjoint "
              "(the penalty acts through the referential gradient operator)", c->path);
    sph_lattice_free(m->lat);
    free(m);
    return NULL;
  }
  m->E_young = sph_material_young(&m->mat);
  const size_t nb = (size_t)m->nb;
  m->m = malloc(nb * sizeof *m->m);
  m->S = malloc(2 * nb * sizeof *m->S);
  m->F = malloc(4 * nb * sizeof *m->F);
  m->Pi = malloc(4 * nb * sizeof *m->Pi);
  m->psi = malloc(nb * sizeof *m->psi);
  m->uhg = malloc(nb * sizeof *m->uhg);
  m->fdir = malloc(2 * nb * sizeof *m->fdir);
  m->res = malloc(nb * sizeof *m->res);
  m->x = malloc(2 * nb * sizeof *m->x);
  m->nstate = sph_material_nstate(&m->mat);
  m->state = m->nstate ? malloc((size_t)m->nstate * nb * sizeof *m->state) : NULL;
  m->psi_new = m->nstate ? malloc(nb * sizeof *m->psi_new) : NULL;
  if (!m->m || !m->S || !m->F || !m->Pi || !m->psi || !m->uhg || !m->fdir || !m->res || !m->x ||
      (m->nstate && (!m->state || !m->psi_new))) {
    sph_error(SPH_ENOMEM, "out of memory for %zu particles", nb);
    sph_model_free(m);
    return NULL;
  }
  for (size_t a = 0; a < nb; a++)
    m->m[a] = c->rho0 * m->lat->V[a];
  for (size_t a = 0; a < nb && m->nstate; a++) { /* Ci = 1 at t = 0 */
    memcpy(m->state + (size_t)m->nstate * a, m->mat.type->state0, (size_t)m->nstate * sizeof *m->state);
  }
  if (model_build_operator(m, c->fd_dh) || (m->deformation == SPH_DEFORMATION_RATE && sph_rate_alloc(m, c->skin)) ||
      (c->exact_modes && !(m->load = sph_load_alloc(c, m)))) {
    sph_model_free(m);
    return NULL;
  }
  return m;
}

size_t sph_model_state_size(const sph_model *m) { return m->iwhg + 2; }

sph_model_euler_fn sph_model_euler(const sph_model *m)
{
  return m->deformation == SPH_DEFORMATION_RATE && m->rate_exp ? sph_rate_euler : NULL;
}

int sph_model_init_state(const sph_model *m, const sph_case *c, double *y)
{
  const char *text[4] = {c->ux, c->uy, c->vx, c->vy};
  sph_expr *e[4];
  int rc = SPH_OK;
  for (int i = 0; i < 4; i++) {
    e[i] = sph_expr_alloc(text[i]);
    if (!e[i])
      rc = sph_error(SPH_EINVAL, "%s: [initial] expression '%s' is not valid", c->path, text[i]);
  }
  const int nb = m->nb;
  for (int a = 0; a < nb && !rc; a++) {
    const double X = m->lat->X[2 * a], Y = m->lat->X[2 * a + 1];
    const int fx = m->lat->fixed[a];
    for (int i = 0; i < 4; i++) {
      const double v = fx ? 0.0 : sph_expr_eval(e[i], X, Y);
      if (!isfinite(v)) {
        rc = sph_error(SPH_EINVAL, "%s: [initial] '%s' is %g at particle %d (%g, %g)", c->path, text[i], v, a, X, Y);
        break;
      }
      y[(i / 2) * 2 * nb + 2 * a + (i % 2)] = v;
    }
  }
  for (size_t i = 4 * (size_t)nb; i < m->iwhg; i++) /* rate form: F = 1 at t = 0 */
    y[i] = (i % 4 == 0 || i % 4 == 3) ? 1.0 : 0.0;
  y[m->iwhg] = y[m->iwhg + 1] = 0.0;
  for (int i = 0; i < 4; i++)
    sph_expr_free(e[i]);
  if (!rc && m->load)
    sph_load_init_state(m->load, m, y);
  return rc;
}

/* F_a = 1 + sum_b V_b (u_b - u_a) (x) grad W~_b(X_a)  (eq. 8) */
void sph_model_deformation(sph_model *m, const double *u)
{
  const int nb = m->nb;
  if (m->deformation == SPH_DEFORMATION_RATE) {
    memcpy(m->F, u + 4 * nb, 4 * (size_t)nb * sizeof *m->F);
    for (int a = 0; a < 2 * nb; a++)
      m->x[a] = m->lat->X[a] + u[a];
    return;
  }
#pragma omp parallel for schedule(static) if (nb >= SPH_OMP_MIN)
  for (int a = 0; a < nb; a++) {
    double f00 = 0, f01 = 0, f10 = 0, f11 = 0;
    for (int e = m->start[a]; e < m->start[a + 1]; e++) {
      const int b = m->idx[e];
      const double ub0 = u[2 * b], ub1 = u[2 * b + 1], g0 = m->g[2 * e], g1 = m->g[2 * e + 1];
      f00 += ub0 * g0;
      f01 += ub0 * g1;
      f10 += ub1 * g0;
      f11 += ub1 * g1;
    }
    const double ua0 = u[2 * a], ua1 = u[2 * a + 1], s0 = m->S[2 * a], s1 = m->S[2 * a + 1];
    m->x[2 * a] = m->lat->X[2 * a] + ua0;
    m->x[2 * a + 1] = m->lat->X[2 * a + 1] + ua1;
    m->F[4 * a] = 1.0 + f00 - ua0 * s0;
    m->F[4 * a + 1] = f01 - ua0 * s1;
    m->F[4 * a + 2] = f10 - ua1 * s0;
    m->F[4 * a + 3] = 1.0 + f11 - ua1 * s1;
  }
}

/* Pi_a = V_a P(F_a); psi_a when psi is not NULL. Returns SPH_EJAC naming the first bad particle. */
static int model_stress(sph_model *m, double *psi)
{
  const int nb = m->nb;
  int bad = 0;
#pragma omp parallel reduction(max : bad) if (nb >= SPH_OMP_MIN)
  {
#ifdef _OPENMP
    const int nt = omp_get_num_threads(), id = omp_get_thread_num();
#else
    const int nt = 1, id = 0;
#endif
    const int lo = (int)((long)nb * id / nt), hi = (int)((long)nb * (id + 1) / nt);
    const double *st = m->nstate ? m->state + (size_t)m->nstate * lo : NULL;
    const size_t b = sph_material_piola(&m->mat, (size_t)(hi - lo), m->F + 4 * lo, st, m->lat->V + lo,
                                        m->Pi + 4 * lo, psi ? psi + lo : NULL);
    if (b)
      bad = lo + (int)b;
  }
  if (bad) {
    const int a = bad - 1;
    const double *F = m->F + 4 * a;
    m->bad_particle = a;
    return sph_error(SPH_EJAC, "J = %g <= 0 at particle %d, reference position (%g, %g)",
                     F[0] * F[3] - F[1] * F[2], a, m->lat->X[2 * a], m->lat->X[2 * a + 1]);
  }
  return SPH_OK;
}

/* Energy-consistent hourglass penalty: U_hg = 1/2 sum_pairs kp |e_ab|^2, e_ab = 1/2 (F_a + F_b) X_ab - x_ab.
 * Adds dU_hg/dF_a = 1/2 sum_b kp e_ab (x) X_ab to Pi_a, the direct force -dU_hg/dx_a to fdir. */
static void model_penalty(sph_model *m, const double *u)
{
  const int nb = m->nb;
  const double *X = m->lat->X, *F = m->F;
#pragma omp parallel for schedule(static) if (nb >= SPH_OMP_MIN)
  for (int a = 0; a < nb; a++) {
    double q00 = 0, q01 = 0, q10 = 0, q11 = 0, f0 = 0, f1 = 0, en = 0;
    const double *Fa = F + 4 * a;
    for (int e = m->start[a]; e < m->start[a + 1]; e++) {
      const int b = m->idx[e];
      const double *Fb = F + 4 * b;
      const double X0 = X[2 * b] - X[2 * a], X1 = X[2 * b + 1] - X[2 * a + 1];
      const double x0 = X0 + u[2 * b] - u[2 * a], x1 = X1 + u[2 * b + 1] - u[2 * a + 1];
      const double e0 = 0.5 * ((Fa[0] + Fb[0]) * X0 + (Fa[1] + Fb[1]) * X1) - x0;
      const double e1 = 0.5 * ((Fa[2] + Fb[2]) * X0 + (Fa[3] + Fb[3]) * X1) - x1;
      const double k = m->kp[e];
      q00 += 0.5 * k * e0 * X0;
      q01 += 0.5 * k * e0 * X1;
      q10 += 0.5 * k * e1 * X0;
      q11 += 0.5 * k * e1 * X1;
      f0 -= k * e0;
      f1 -= k * e1;
      en += 0.25 * k * (e0 * e0 + e1 * e1);
    }
    m->Pi[4 * a] += q00;
    m->Pi[4 * a + 1] += q01;
    m->Pi[4 * a + 2] += q10;
    m->Pi[4 * a + 3] += q11;
    m->fdir[2 * a] = f0;
    m->fdir[2 * a + 1] = f1;
    m->uhg[a] = en;
  }
}

/* The Ganzenmueller pair scalars s_ca = s_ac (force on c: s_ca x_ca), each pair computed once. */
static void model_hourglass_pairs(sph_model *m)
{
  const int nb = m->nb;
  const double *F = m->F, *x = m->x, *X = m->lat->X;
#pragma omp parallel for schedule(static) if (nb >= SPH_OMP_MIN)
  for (int c = 0; c < nb; c++)
    for (int e = m->upper[c]; e < m->start[c + 1]; e++) {
      const int a = m->idx[e];
      const double s = sph_hourglass_scalar(m->kp[e], F + 4 * c, F + 4 * a, X[2 * a] - X[2 * c], X[2 * a + 1] - X[2 * c + 1],
                                            x[2 * a] - x[2 * c], x[2 * a + 1] - x[2 * c + 1]);
      m->hs[e] = m->hs[m->rev[e]] = s;
    }
}

/* f_c = -sum_a Pi_a grad^T + Pi_c S_c (the adjoint of eq. 8), or with coll the collocation form
 * f_c = V_c sum_a (P_a - P_c) g_ca (V_c Div P at X_c), fused with the Ganzenmueller force when ganz
 * (compile-time constants at each call, so the loop is specialised); writes the accelerations and
 * returns dW_hg/dt = -sum v . f_hg. */
static inline double model_force(sph_model *m, const double *v, double *dydt, const int ganz, const int coll)
{
  const int nb = m->nb;
  double whg = 0.0;
  const double *Pi = m->Pi, *x = m->x;
#pragma omp parallel for schedule(static) reduction(+ : whg) if (nb >= SPH_OMP_MIN)
  for (int c = 0; c < nb; c++) {
    double f0 = 0, f1 = 0, h0 = 0, h1 = 0;
    for (int e = m->start[c]; e < m->start[c + 1]; e++) {
      const int a = m->idx[e];
      const double *Pa = Pi + 4 * a;
      if (coll) {
        const double g0 = m->g[2 * e], g1 = m->g[2 * e + 1], r = m->lat->V[c] / m->lat->V[a];
        f0 += r * (Pa[0] * g0 + Pa[1] * g1);
        f1 += r * (Pa[2] * g0 + Pa[3] * g1);
      } else {
        const double w0 = m->gT[2 * e], w1 = m->gT[2 * e + 1];
        f0 -= Pa[0] * w0 + Pa[1] * w1;
        f1 -= Pa[2] * w0 + Pa[3] * w1;
      }
      if (ganz) {
        h0 += m->hs[e] * (x[2 * a] - x[2 * c]);
        h1 += m->hs[e] * (x[2 * a + 1] - x[2 * c + 1]);
      }
    }
    const double *Pc = Pi + 4 * c, s0 = m->S[2 * c], s1 = m->S[2 * c + 1];
    if (coll) { /* the -P_c term over body neighbours: S_c less the fixed layers' share */
      double b0 = 0, b1 = 0;
      for (int e = m->start[c]; e < m->start[c + 1]; e++) {
        b0 += m->g[2 * e];
        b1 += m->g[2 * e + 1];
      }
      f0 -= Pc[0] * b0 + Pc[1] * b1;
      f1 -= Pc[2] * b0 + Pc[3] * b1;
    } else {
      f0 += Pc[0] * s0 + Pc[1] * s1;
      f1 += Pc[2] * s0 + Pc[3] * s1;
    }
    if (m->hourglass == SPH_HG_PENALTY) {
      f0 += m->fdir[2 * c];
      f1 += m->fdir[2 * c + 1];
    }
    if (m->lat->fixed[c]) {
      dydt[2 * c] = dydt[2 * c + 1] = 0.0;
      dydt[2 * nb + 2 * c] = dydt[2 * nb + 2 * c + 1] = 0.0;
      continue;
    }
    whg -= v[2 * c] * h0 + v[2 * c + 1] * h1; /* dW_hg/dt = -sum v . f_hg */
    dydt[2 * c] = v[2 * c];
    dydt[2 * c + 1] = v[2 * c + 1];
    dydt[2 * nb + 2 * c] = (f0 + h0) / m->m[c];
    dydt[2 * nb + 2 * c + 1] = (f1 + h1) / m->m[c];
  }
  return whg;
}

/* the referential form's right-hand side without external loads */
static int model_rhs_referential(sph_model *m, const double *y, double *dydt)
{
  const int nb = m->nb;
  const double *u = y, *v = y + 2 * nb;
  double t0 = sph_clock();
  sph_model_deformation(m, u);
  double t1 = sph_clock();
  m->timers.F += t1 - t0;
  int rc = model_stress(m, NULL);
  if (rc)
    return rc;
  double t2 = sph_clock();
  m->timers.stress += t2 - t1;
  const int hg = m->hourglass;
  if (hg == SPH_HG_PENALTY)
    model_penalty(m, u);
  else if (hg == SPH_HG_FORCE)
    model_hourglass_pairs(m);
  double t3 = sph_clock();
  m->timers.hg += t3 - t2;
  const int coll = m->force == SPH_FORCE_COLLOCATION;
  const double whg = hg == SPH_HG_FORCE ? (coll ? model_force(m, v, dydt, 1, 1) : model_force(m, v, dydt, 1, 0))
                                        : (coll ? model_force(m, v, dydt, 0, 1) : model_force(m, v, dydt, 0, 0));
  dydt[m->iwhg] = whg;
  m->timers.force += sph_clock() - t3;
  m->timers.rhs_calls++;
  return SPH_OK;
}

int sph_model_rhs(double t, const double *y, double *dydt, void *params)
{
  sph_model *m = params;
  int rc = m->deformation == SPH_DEFORMATION_RATE ? sph_rate_rhs(m, y, dydt) : model_rhs_referential(m, y, dydt);
  double power = 0.0; /* dW_ext/dt = sum_a f_ext,a . v_a */
  if (!rc && m->load)
    rc = sph_load_apply(m->load, m, t, y + 2 * (size_t)m->nb, dydt, &power);
  dydt[m->iwhg + 1] = power;
  return rc;
}

double sph_model_hg_residual(const sph_model *m, const double *u, int a)
{
  /* sqrt(sum_b W_ab |e_ab|^2 / |X_ab|^2 / sum_b W_ab), e_ab = 1/2 (F_a + F_b) X_ab - x_ab: zero for affine
   * motion, O(dx^2) for smooth fields, O(amplitude / dx) for a zero-energy mode */
  const double *X = m->lat->X, *Fa = m->F + 4 * a;
  double num = 0, den = 0;
  for (int e = m->start[a]; e < m->start[a + 1]; e++) {
    const int b = m->idx[e];
    const double *Fb = m->F + 4 * b;
    const double X0 = X[2 * b] - X[2 * a], X1 = X[2 * b + 1] - X[2 * a + 1];
    const double x0 = X0 + u[2 * b] - u[2 * a], x1 = X1 + u[2 * b + 1] - u[2 * a + 1];
    const double r0 = 0.5 * ((Fa[0] + Fb[0]) * X0 + (Fa[1] + Fb[1]) * X1) - x0;
    const double r1 = 0.5 * ((Fa[2] + Fb[2]) * X0 + (Fa[3] + Fb[3]) * X1) - x1;
    const double R2 = X0 * X0 + X1 * X1, w = sph_kernel_w(m->h, sqrt(R2));
    num += w * (r0 * r0 + r1 * r1) / R2;
    den += w;
  }
  return den > 0 ? sqrt(num / den) : 0.0;
}

int sph_model_diagnose(sph_model *m, const double *y, sph_diag *d)
{
  const int nb = m->nb;
  const double *u = y, *v = y + 2 * nb, *X = m->lat->X;
  sph_model_deformation(m, u);
  int rc = model_stress(m, m->psi);
  if (rc)
    return rc;
  if (m->hourglass == SPH_HG_PENALTY)
    model_penalty(m, u);
  double K = 0, U = 0, Uhg = 0, hg = 0, px = 0, py = 0, lz = 0;
  for (int a = 0; a < nb; a++) {
    const double ma = m->m[a];
    K += 0.5 * ma * (v[2 * a] * v[2 * a] + v[2 * a + 1] * v[2 * a + 1]); /* eq. (7) */
    U += m->lat->V[a] * m->psi[a];
    if (m->hourglass == SPH_HG_PENALTY)
      Uhg += m->uhg[a];
    m->res[a] = sph_model_hg_residual(m, u, a);
    hg = fmax(hg, m->res[a]);
    px += ma * v[2 * a];
    py += ma * v[2 * a + 1];
    lz += ma * ((X[2 * a] + u[2 * a]) * v[2 * a + 1] - (X[2 * a + 1] + u[2 * a + 1]) * v[2 * a]);
  }
  d->K = K;
  d->U = U;
  d->Uhg = Uhg;
  d->Whg = y[m->iwhg];
  d->Wext = y[m->iwhg + 1];
  d->E = K + U + Uhg;
  d->hg = hg;
  d->hg_median = gsl_stats_median(m->res, 1, (size_t)nb);
  d->Px = px;
  d->Py = py;
  d->Lz = lz;
  return SPH_OK;
}

int sph_model_update_state(sph_model *m, const double *y, double dt, double *dD)
{
  *dD = 0.0;
  if (!m->nstate)
    return SPH_OK;
  sph_model_deformation(m, y);
  int rc = model_stress(m, m->psi); /* psi at the new F with Ci(n) */
  if (rc)
    return rc;
  const int nb = m->nb;
  double d = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : d) if (nb >= SPH_OMP_MIN)
  for (int a = 0; a < nb; a++) {
    double *q = m->state + (size_t)m->nstate * a;
    sph_material_update(&m->mat, dt, m->F + 4 * a, q);
    m->psi_new[a] = sph_material_energy(&m->mat, m->F + 4 * a, q);
    d += m->lat->V[a] * (m->psi[a] - m->psi_new[a]); /* dD = sum V [psi(F, Ci(n)) - psi(F, Ci(n+1))] */
  }
  *dD = d;
  return SPH_OK;
}
