#include "sph_model.h"

#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sph_error.h"
#include "sph_parallel.h"

void sph_model_free(sph_model *m)
{
  if (!m)
    return;
  if (m->form_data)
    m->p.form->free(m->form_data);
  sph_hourglass_free(m->hourglass);
  sph_operator_free(m->ref);
  sph_lattice_free(m->lat);
  free(m->mass);
  free(m->F);
  free(m->x);
  free(m->Pi);
  free(m->psi);
  free(m->state);
  free(m->psi_new);
  free(m);
}

sph_model *sph_model_alloc(const sph_physics *p, int nx, int ny)
{
  if (p->hourglass == SPH_HG_PENALTY && (p->form != &sph_form_referential || p->force == SPH_FORCE_COLLOCATION)) {
    sph_error(SPH_EINVAL, "hourglass = penalty needs deformation = referential and force = adjoint");
    return NULL;
  }
  sph_model *m = calloc(1, sizeof *m);
  if (!m) {
    sph_error(SPH_ENOMEM, "out of memory");
    return NULL;
  }
  m->p = *p;
  m->lat = sph_lattice_alloc(p->W, p->H, nx, ny, p->clamped, p->clamp_layers);
  if (!m->lat) {
    sph_error(SPH_ENOMEM, "out of memory for %d x %d particles", nx, ny);
    free(m);
    return NULL;
  }
  m->nb = m->lat->n_body;
  m->h = p->kh * m->lat->dx;
  m->whg_index = (size_t)(4 + p->form->nF) * (size_t)m->nb;
  const size_t nb = (size_t)m->nb;
  m->mass = malloc(nb * sizeof *m->mass);
  m->F = malloc(4 * nb * sizeof *m->F);
  m->x = malloc(2 * nb * sizeof *m->x);
  m->Pi = malloc(4 * nb * sizeof *m->Pi);
  m->psi = malloc(nb * sizeof *m->psi);
  m->nstate = sph_material_nstate(&m->p.mat);
  m->state = m->nstate ? malloc((size_t)m->nstate * nb * sizeof *m->state) : NULL;
  m->psi_new = m->nstate ? malloc(nb * sizeof *m->psi_new) : NULL;
  if (!m->mass || !m->F || !m->x || !m->Pi || !m->psi || (m->nstate && (!m->state || !m->psi_new))) {
    sph_error(SPH_ENOMEM, "out of memory for %zu particles", nb);
    sph_model_free(m);
    return NULL;
  }
  for (size_t a = 0; a < nb; a++)
    m->mass[a] = p->rho0 * m->lat->V[a];
  for (size_t a = 0; a < nb && m->nstate; a++)
    memcpy(m->state + (size_t)m->nstate * a, p->mat.type->state0, (size_t)m->nstate * sizeof *m->state);
  /* the referential form's lattice path keeps the transposed entries of a few rows only (sph_stencil_release):
   * the full g_transposed is stored only if the form takes the general rows */
  const int lattice = p->form == &sph_form_referential && !p->operator_general;
  m->ref = sph_operator_reference_alloc(m->lat, p->kernel, p->kernel_function, m->h, p->fd_dh, !lattice);
  if (m->ref)
    m->hourglass = sph_hourglass_alloc(m->lat, m->ref, p->kernel_function, m->h, p->hg_coeff * sph_material_young(&p->mat));
  if (!m->ref || !m->hourglass || p->form->alloc(m) || (!m->form_data && sph_operator_transpose(m->ref))) {
    sph_model_free(m);
    return NULL;
  }
  return m;
}

size_t sph_model_state_size(const sph_model *m) { return m->whg_index + 2; }

void sph_model_init_state(const sph_model *m, double *y)
{
  memset(y, 0, 4 * (size_t)m->nb * sizeof *y);
  for (size_t i = 4 * (size_t)m->nb; i < m->whg_index; i++) /* F = 1 */
    y[i] = (i % 4 == 0 || i % 4 == 3) ? 1.0 : 0.0;
  y[m->whg_index] = y[m->whg_index + 1] = 0.0;
}

int sph_model_rhs(double t, const double *y, double *dydt, void *params)
{
  (void)t;
  sph_model *m = params;
#pragma omp master /* in the integrator's team (sph_rk3_split.team): thread 0 writes the scalars */
  dydt[m->whg_index + 1] = 0.0;
  return m->p.form->rhs(m, y, dydt);
}

static void model_euler(double dt, const double *y, const double *k, double *out, void *params)
{
  sph_model *m = params;
  m->p.form->euler(m, dt, y, k, out);
}

sph_model_euler_fn sph_model_euler(const sph_model *m) { return m->p.form->euler ? model_euler : NULL; }

void sph_model_deformation(sph_model *m, const double *y) { m->p.form->deformation(m, y); }

int sph_model_stress(sph_model *m, double *psi, int *bad_particle)
{
  const int nb = m->nb;
  int first = nb; /* the first particle with J <= 0 (each thread's first, the least of them) */
#pragma omp parallel reduction(min : first) if (nb >= SPH_OMP_MIN)
  {
    int lo, hi;
    sph_parallel_range(nb, &lo, &hi);
    const double *st = m->nstate ? m->state + (size_t)m->nstate * lo : NULL;
    const size_t b = sph_material_piola(&m->p.mat, (size_t)(hi - lo), m->F + 4 * lo, st, m->lat->V + lo,
                                        m->Pi + 4 * lo, psi ? psi + lo : NULL);
    if (b)
      first = lo + (int)b - 1;
  }
  if (first < nb) {
    const int a = first;
    const double *F = m->F + 4 * a;
    if (bad_particle)
      *bad_particle = a;
    return sph_error(SPH_EJAC, "J = %g <= 0 at particle %d, reference position (%g, %g)",
                     F[0] * F[3] - F[1] * F[2], a, m->lat->X[2 * a], m->lat->X[2 * a + 1]);
  }
  return SPH_OK;
}

double sph_model_hg_residual(const sph_model *m, const double *u, int a)
{
  return sph_hourglass_residual(m->lat, m->ref, m->p.kernel_function, m->h, m->F, u, a);
}

sph_stencil *sph_model_stencil_alloc(sph_model *m, int *rc)
{
  int applies;
  sph_stencil *st =
      sph_stencil_alloc(m->lat, m->ref, m->hourglass->stiffness, m->p.kernel_function->support * m->h, &applies);
  *rc = !st && applies ? SPH_ENOMEM : SPH_OK;
  if (st && m->p.hourglass == SPH_HG_FORCE && (*rc = sph_hourglass_use_lattice(m->hourglass, st->Kh))) {
    sph_stencil_free(st);
    return NULL;
  }
  return st;
}

int sph_model_stencil_release(sph_model *m, sph_stencil *st, const unsigned char *keep)
{
  return sph_stencil_release(st, m->ref, &m->hourglass->stiffness, keep);
}

int sph_model_diagnose(sph_model *m, const double *y, sph_diag *d)
{
  const int nb = m->nb;
  const double *u = y, *v = y + 2 * nb, *X = m->lat->X;
  const int penalty = m->p.hourglass == SPH_HG_PENALTY;
  sph_model_deformation(m, y);
  int rc = sph_model_stress(m, m->psi, NULL);
  if (rc)
    return rc;
  if (penalty)
    sph_hourglass_penalty(m->hourglass, m->lat, m->ref, m->F, u, m->Pi);
  double K = 0, U = 0, Uhg = 0, res_max = 0, px = 0, py = 0, lz = 0;
  double *res = m->hourglass->residual;
  for (int a = 0; a < nb; a++) {
    const double ma = m->mass[a];
    K += 0.5 * ma * (v[2 * a] * v[2 * a] + v[2 * a + 1] * v[2 * a + 1]); /* eq. (7) */
    U += m->lat->V[a] * m->psi[a];
    if (penalty)
      Uhg += m->hourglass->energy[a];
    res[a] = sph_model_hg_residual(m, u, a);
    res_max = fmax(res_max, res[a]);
    px += ma * v[2 * a];
    py += ma * v[2 * a + 1];
    lz += ma * ((X[2 * a] + u[2 * a]) * v[2 * a + 1] - (X[2 * a + 1] + u[2 * a + 1]) * v[2 * a]);
  }
  d->K = K;
  d->U = U;
  d->Uhg = Uhg;
  d->Whg = y[m->whg_index];
  d->Wext = y[m->whg_index + 1];
  d->E = K + U + Uhg;
  d->hg_max = res_max;
  d->hg_median = gsl_stats_median(res, 1, (size_t)nb);
  d->Px = px;
  d->Py = py;
  d->Lz = lz;
  return SPH_OK;
}

static int model_material_update(sph_model *m, const double *y, double dt, double *dD)
{
  sph_model_deformation(m, y);
  int rc = sph_model_stress(m, m->psi, NULL); /* psi at the new F with the state of step n */
  if (rc)
    return rc;
  const int nb = m->nb;
  double d = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : d) if (nb >= SPH_OMP_MIN)
  for (int a = 0; a < nb; a++) {
    double *q = m->state + (size_t)m->nstate * a;
    sph_material_update(&m->p.mat, dt, m->F + 4 * a, q);
    m->psi_new[a] = sph_material_energy(&m->p.mat, m->F + 4 * a, q);
    d += m->lat->V[a] * (m->psi[a] - m->psi_new[a]); /* dD = sum V [psi(F, q(n)) - psi(F, q(n+1))] */
  }
  *dD = d;
  return SPH_OK;
}

int sph_model_update_state(sph_model *m, const double *y, double dt, double *dD)
{
  *dD = 0.0;
  int rc = m->nstate ? model_material_update(m, y, dt, dD) : SPH_OK;
  if (!rc && m->p.form->step)
    rc = m->p.form->step(m, y);
  return rc;
}
