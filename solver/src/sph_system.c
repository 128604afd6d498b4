#include "sph_system.h"

#include "sph_error.h"

int sph_system_rhs(double t, const double *y, double *dydt, void *params)
{
  const sph_system *s = params;
  sph_model *m = s->model;
  int rc = sph_model_rhs(t, y, dydt, m);
  double power = 0.0; /* dW_ext/dt = sum_a f_ext,a . v_a */
  if (!rc && s->load)
    rc = sph_load_apply(s->load, m, t, y + 2 * (size_t)m->nb, dydt, &power);
#pragma omp master /* the integrator's team (sph_rk3_split.team, never with loads): thread 0 */
  dydt[m->whg_index + 1] = power;
  return rc;
}

static void system_euler(double dt, const double *y, const double *k, double *out, void *params)
{
  const sph_system *s = params;
  sph_model_euler(s->model)(dt, y, k, out, s->model);
}

sph_euler_fn sph_system_euler(const sph_system *s) { return sph_model_euler(s->model) ? system_euler : NULL; }

sph_rk3_split sph_system_split(const sph_system *s)
{
  const sph_model *m = s->model;
  const int rows = m->p.form == &sph_form_referential && m->form_data;
  sph_rk3_split sp = {.units = rows ? m->lat->ny : m->nb,
                      .per_unit = rows ? m->lat->nx : 1,
                      .nseg = 2,
                      .width = {2, 2},
                      .team = rows && !s->load && m->nb >= SPH_OMP_MIN};
  if (m->p.form->nF)
    sp.width[sp.nseg++] = m->p.form->nF;
  return sp;
}
