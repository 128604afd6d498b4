#include "sph_run.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sph_cells.h"
#include "sph_clock.h"
#include "sph_error.h"
#include "sph_kernel.h"
#include "sph_parallel.h"
#include "sph_rk3.h"
#include "sph_system.h"

#ifdef _OPENMP
#include <omp.h>
#endif

const char *const sph_col_names[SPH_NCOL] = {
    "t", "ux", "uy", "sxx", "syy", "sxy", "szz", "K", "U", "D", "Whg", "E", "hg", "hg_median", "Uhg", "Px", "Py", "Lz",
    "Wext", "eu_l2", "eu_max", "ev_l2", "ev_max", "es_l2", "es_max", "nu_l2", "nu_max", "nv_l2", "nv_max", "ns_l2",
    "ns_max"};

/* A probe: the particle at the point, or the corrected-kernel interpolant sum_b V_b W~_b(p) f_b. */
typedef struct {
  int n;
  int *idx;
  double *w;
} probe;

static int probe_build(const sph_model *m, const double p[2], probe *pr, char *desc, size_t len)
{
  const sph_lattice *l = m->lat;
  const int a = sph_lattice_find(l, p);
  if (a >= 0) {
    pr->n = 1;
    pr->idx = malloc(sizeof *pr->idx);
    pr->w = malloc(sizeof *pr->w);
    if (!pr->idx || !pr->w)
      return sph_error(SPH_ENOMEM, "out of memory");
    pr->idx[0] = a;
    pr->w[0] = 1.0;
    snprintf(desc, len, "particle %d at (%.6g, %.6g)", a, l->X[2 * a], l->X[2 * a + 1]);
    return SPH_OK;
  }
  sph_cells *cells = sph_cells_alloc((size_t)m->nb, l->X, m->p.kernel_function->support * m->h);
  if (!cells)
    return sph_error(SPH_ENOMEM, "out of memory");
  size_t k = sph_cells_query(cells, p, 0, NULL);
  pr->idx = malloc((k + 1) * sizeof *pr->idx);
  pr->w = malloc((k + 1) * sizeof *pr->w);
  double *xb = malloc(2 * (k + 1) * sizeof *xb), *Vb = malloc((k + 1) * sizeof *Vb), *g = malloc(2 * (k + 1) * sizeof *g);
  int rc = (!pr->idx || !pr->w || !xb || !Vb || !g) ? sph_error(SPH_ENOMEM, "out of memory") : SPH_OK;
  if (!rc) {
    sph_cells_query(cells, p, k, pr->idx);
    for (size_t i = 0; i < k; i++) {
      xb[2 * i] = l->X[2 * pr->idx[i]];
      xb[2 * i + 1] = l->X[2 * pr->idx[i] + 1];
      Vb[i] = l->V[pr->idx[i]];
    }
    rc = sph_correct_eval(SPH_KERNEL_CORRECTED, m->p.kernel_function, m->h, 0.0, p, k, xb, Vb, pr->w, g);
    for (size_t i = 0; i < k && !rc; i++)
      pr->w[i] *= Vb[i];
    pr->n = (int)k;
    snprintf(desc, len, "corrected-kernel interpolant of %zu particles at (%.6g, %.6g)", k, p[0], p[1]);
  }
  free(xb);
  free(Vb);
  free(g);
  sph_cells_free(cells);
  return rc;
}

static void probe_free(probe *p)
{
  free(p->idx);
  free(p->w);
}

static void record(const sph_model *m, const sph_load *load, const probe *pu, const probe *ps, const double *y,
                   double t, const sph_diag *d, double D, double *row)
{
  const double *u = y;
  memset(row, 0, SPH_NCOL * sizeof *row);
  row[SPH_T] = t;
  for (int i = 0; i < pu->n; i++) {
    row[SPH_UX] += pu->w[i] * u[2 * pu->idx[i]];
    row[SPH_UY] += pu->w[i] * u[2 * pu->idx[i] + 1];
  }
  for (int i = 0; i < ps->n; i++) {
    double s[4];
    sph_model_cauchy(m, ps->idx[i], s);
    row[SPH_SXX] += ps->w[i] * s[0];
    row[SPH_SYY] += ps->w[i] * s[1];
    row[SPH_SXY] += ps->w[i] * s[2];
    row[SPH_SZZ] += ps->w[i] * s[3];
  }
  row[SPH_K] = d->K;
  row[SPH_U] = d->U + d->Uhg; /* the penalty's energy is counted in U */
  row[SPH_D] = D;
  row[SPH_WHG] = d->Whg;
  row[SPH_E] = d->K + d->U + d->Uhg;
  row[SPH_HGMAX] = d->hg_max;
  row[SPH_HGMED] = d->hg_median;
  row[SPH_UHG] = d->Uhg;
  row[SPH_PX] = d->Px;
  row[SPH_PY] = d->Py;
  row[SPH_LZ] = d->Lz;
  row[SPH_WEXT] = d->Wext;
  if (load)
    sph_load_errors(load, m, y, t, row + SPH_EU_L2);
}

int sph_run_scan(const sph_model *m, const sph_rk3_split *sp, const double *y, double *vmax, int *fastest, int *bad)
{
  const int nb = m->nb;
  double v2 = -1.0;
  int first_fast = 0, first_bad = nb;
#pragma omp parallel if (nb >= SPH_OMP_MIN)
  {
    double v2_t = -1.0;
    int fast_t = 0, bad_t = nb;
#pragma omp for schedule(static) nowait
    for (long unit = 0; unit < sp->units; unit++) {
      const long a0 = unit * sp->per_unit; /* the last unit to nb: every particle, whatever the split */
      const long a1 = unit == sp->units - 1 || a0 + sp->per_unit > nb ? nb : a0 + sp->per_unit;
      for (long a = a0; a < a1 && bad_t == nb; a++) {
        const double *ua = y + 2 * a, *va = y + 2 * (size_t)nb + 2 * a;
        if (!isfinite(ua[0] + ua[1] + va[0] + va[1])) {
          bad_t = (int)a;
          break;
        }
        const double w2 = va[0] * va[0] + va[1] * va[1];
        if (w2 > v2_t) {
          v2_t = w2;
          fast_t = (int)a;
        }
      }
    }
#pragma omp critical(sph_run_state_scan)
    {
      if (v2_t > v2 || (v2_t == v2 && fast_t < first_fast))
        v2 = v2_t, first_fast = fast_t;
      first_bad = bad_t < first_bad ? bad_t : first_bad;
    }
  }
  *fastest = first_fast;
  *vmax = sqrt(v2 > 0.0 ? v2 : 0.0);
  *bad = first_bad < nb ? first_bad : -1;
  return first_bad < nb ? SPH_ENAN : SPH_OK;
}

/* kernel neighbours within radius r dx of a lattice point: the lattice points of a disc, pi r^2 and
 * a margin of its order-r error term */
static double lattice_disc(double r) { return M_PI * r * r + 2.0 * r + 1.0; }

double sph_run_bytes(const sph_case *c, int nx, int ny)
{
  const sph_kernel_type *kf = sph_kernel_type_find(c->kernel_function); /* NULL: sph_run_physics rejects the case */
  const double n = (double)nx * ny, support = (kf ? kf->support : 0.0) * c->kh;
  const int rate = c->deformation == SPH_DEFORMATION_RATE || c->deformation == SPH_DEFORMATION_UPDATED;
  /* reference operator: index, g, g^T, stiffness, reverse index, pair scalar per entry (~64 bytes);
   * the rate and updated forms' Verlet list adds index, reverse index, g and g^T and the build's copy of
   * the index (44 bytes) per entry within the support + skin */
  double per = 64.0 * lattice_disc(support);
  if (rate)
    per += 44.0 * lattice_disc(support + c->skin * c->kh) + 48.0 * 8;
  per += (4 + 2 + 8 + 4 + 8) * 8.0 + 3 * 8.0 * (rate ? 8 : 4) + 256; /* particle arrays, RK3 stages, cells */
  const double rows = (c->t_end / c->dt_out + 1) * SPH_NCOL * 8.0;
  return n * per + rows;
}

int sph_run_check(const sph_case *c, int nx, int ny)
{
  const double bytes = sph_run_bytes(c, nx, ny);
  const double phys = (double)sysconf(_SC_PHYS_PAGES) * (double)sysconf(_SC_PAGE_SIZE);
  if (phys > 0 && bytes > 0.8 * phys)
    return sph_error(SPH_ERESOURCE, "%s: %d x %d particles need about %.3g GiB, more than 80 %% of this machine's %.3g GiB",
                     c->path, nx, ny, bytes / 1073741824.0, phys / 1073741824.0);
  sph_physics p;
  int rc = sph_run_physics(c, &p);
  if (rc)
    return rc;
  const double cs = sph_material_wave_speed(&p.mat, c->rho0);
  const double dx = c->W / (nx - 1), dt = c->dt_fixed > 0 ? c->dt_fixed : c->cfl * c->kh * dx / cs;
  const double steps = c->t_end / dt;
  if (!(steps <= SPH_RUN_MAX_STEPS))
    return sph_error(SPH_ERESOURCE, "%s: dt = %g over [0, %g] is %.3g steps, more than %g (%s)", c->path, dt, c->t_end,
                     steps, (double)SPH_RUN_MAX_STEPS, c->dt_fixed > 0 ? "[time] dt" : "the CFL step");
  return SPH_OK;
}

int sph_run_physics(const sph_case *c, sph_physics *p)
{
  memset(p, 0, sizeof *p);
  p->W = c->W;
  p->H = c->H;
  memcpy(p->clamped, c->clamped, sizeof p->clamped);
  p->clamp_layers = c->clamp_layers;
  p->rho0 = c->rho0;
  p->mat.type = sph_material_type_find(c->model_str);
  p->mat.mu = c->mu;
  p->mat.k = c->k;
  p->mat.eta = c->eta;
  p->kernel = c->kernel;
  p->kernel_function = sph_kernel_type_find(c->kernel_function);
  p->kh = c->kh;
  p->fd_dh = c->fd_dh;
  p->hourglass = c->hourglass;
  p->hg_coeff = c->hg_coeff;
  p->form = c->deformation == SPH_DEFORMATION_UPDATED ? &sph_form_updated
            : c->deformation != SPH_DEFORMATION_RATE  ? &sph_form_referential
            : c->rate_exp                             ? &sph_form_rate_exp
                                                      : &sph_form_rate;
  p->force = c->force;
  p->skin = c->skin;
  p->update_stretch = c->update_stretch;
  p->rate_kernels_step = c->rate_kernels_step;
  p->rate_scatter_min = SPH_RATE_SCATTER_MIN;
  p->operator_general = c->operator_general;
  p->smoothing = c->smoothing;
  p->referential_band = c->referential_band;
  p->referential_band_corners = c->referential_band_corners;
  p->referential_band_length = c->referential_band_length;
  if (!p->mat.type)
    return sph_error(SPH_EINVAL, "%s: [material] model = %s is not a material of the solver", c->path, c->model_str);
  if (!p->kernel_function)
    return sph_error(SPH_EINVAL, "%s: [sph] kernel_function = %s is not a kernel function of the solver", c->path,
                     c->kernel_function);
  const char *refused = sph_case_refusal(c->deformation_str, c->force_str, p->referential_band > 0, c->hourglass_str);
  if (refused)
    return sph_error(SPH_EINVAL, "%s: %s", c->path, refused);
  return SPH_OK;
}

int sph_run_initial_state(const sph_case *c, const sph_model *m, const sph_load *l, double *y)
{
  sph_model_init_state(m, y);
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
  for (int i = 0; i < 4; i++)
    sph_expr_free(e[i]);
  if (!rc && l)
    sph_load_init_state(l, m, y);
  return rc;
}

void sph_series_free(sph_series *s)
{
  free(s->rows);
  s->rows = NULL;
}

int sph_run(const sph_case *c, int nx, int ny, const sph_run_opts *o, sph_series *s)
{
  const double t_start = sph_clock();
  memset(s, 0, sizeof *s);
  s->nx = nx;
  s->ny = ny;
#ifdef _OPENMP
  s->threads = omp_get_max_threads();
#else
  s->threads = 1;
#endif
  sph_physics p;
  sph_model *m = NULL;
  sph_load *load = NULL;
  if (sph_run_physics(c, &p) || !(m = sph_model_alloc(&p, nx, ny)) ||
      (c->exact_modes && !(load = sph_load_alloc(c, m))) || (p.form->release && p.form->release(m))) {
    sph_load_free(load);
    sph_model_free(m);
    return sph_error(SPH_EINVAL, "%s at %d x %d particles: %s", c->path, nx, ny, sph_error_message());
  }
  sph_system sys = {m, load};
  const size_t n = sph_model_state_size(m);
  double *y = malloc(n * sizeof *y);
  sph_rk3_workspace *w = sph_rk3_alloc(n);
  const int nout = (int)lround(c->t_end / c->dt_out) + 1;
  s->rows = malloc((size_t)nout * SPH_NCOL * sizeof *s->rows);
  probe pu = {0}, ps = {0};
  sph_rk3_split split = {0};
  int rc = (!y || !w || !s->rows) ? sph_error(SPH_ENOMEM, "out of memory") : SPH_OK;
  if (!rc) {
    split = sph_system_split(&sys);
    rc = sph_rk3_split_set(w, &split);
  }
  if (!rc)
    rc = sph_run_initial_state(c, m, load, y);
  s->ncol = load ? SPH_NCOL : SPH_NCOL_BASE;
  if (!rc)
    rc = probe_build(m, c->probe_u, &pu, s->probe_u, sizeof s->probe_u);
  if (!rc)
    rc = probe_build(m, c->probe_s, &ps, s->probe_s, sizeof s->probe_s);
  const double cs = sph_material_wave_speed(&m->p.mat, c->rho0);
  s->dt_nominal = c->dt_fixed > 0 ? c->dt_fixed : c->cfl * m->h / cs;
  s->dt_min = HUGE_VAL;
  s->dt_max = 0.0;
  double t = 0.0, D = 0.0, last_progress = t_start;
  for (int k = 0; k < nout && !rc; k++) {
    const double t_out = k * c->dt_out;
    while (t < t_out && !rc) {
      double vmax;
      int bad, fastest;
      rc = sph_run_scan(m, &split, y, &vmax, &fastest, &bad);
      if (rc) {
        rc = sph_error(SPH_ENAN, "NaN/Inf in the solution at particle %d (%g, %g), step %ld, t = %g", bad,
                       m->lat->X[2 * bad], m->lat->X[2 * bad + 1], s->steps, t);
        break;
      }
      /* dt = CFL h / max(c, max|v|) (SPEC section 4), shortened onto the output time */
      double dt = c->dt_fixed > 0 ? c->dt_fixed : c->cfl * m->h / fmax(cs, vmax);
      if (dt < SPH_RUN_DT_FLOOR * s->dt_nominal) {
        rc = sph_error(SPH_EFAIL, "step %ld, t = %g: the time step fell to %g, below %g of the initial %g: "
                       "|v| = %g at particle %d (%g, %g)", s->steps + 1, t, dt, SPH_RUN_DT_FLOOR, s->dt_nominal,
                       vmax, fastest, m->lat->X[2 * fastest], m->lat->X[2 * fastest + 1]);
        break;
      }
      if (t + dt >= t_out - 1e-12 * c->dt_out)
        dt = t_out - t;
      const double t0 = sph_clock();
      rc = sph_rk3_step(w, sph_system_rhs, sph_system_euler(&sys), &sys, t, dt, y);
      m->timers.step += sph_clock() - t0;
      double dD = 0.0;
      if (!rc)
        rc = sph_model_update_state(m, y, dt, &dD);
      D += dD;
      if (rc) {
        rc = sph_error(rc == SPH_ESING ? SPH_EFAIL : rc, "step %ld, t = %g: %s", s->steps + 1, t, sph_error_message());
        break;
      }
      t = (t + dt >= t_out - 1e-12 * c->dt_out) ? t_out : t + dt;
      s->steps++;
      s->dt_min = fmin(s->dt_min, dt);
      s->dt_max = fmax(s->dt_max, dt);
      if (o && o->progress && sph_clock() - last_progress > 2.0) {
        last_progress = sph_clock();
        fprintf(stderr, "sphsolid: %s %dx%d t = %.4g / %g (%.0f %%), step %ld, %.1f s\n", c->name, nx, ny, t,
                c->t_end, 100.0 * t / c->t_end, s->steps, last_progress - t_start);
      }
    }
    if (rc)
      break;
    sph_diag d;
    rc = sph_model_diagnose(m, y, &d);
    if (rc) {
      rc = sph_error(rc, "output at t = %g (step %ld): %s", t, s->steps, sph_error_message());
      break;
    }
    record(m, load, &pu, &ps, y, t_out, &d, D, s->rows + (size_t)k * SPH_NCOL);
    s->nrows = k + 1;
    if (o && o->fields)
      rc = o->fields(o->fields_ctx, k, m, y, t_out);
    if (!rc && o && o->snapshot && k % (o->snapshot_every > 0 ? o->snapshot_every : 1) == 0)
      rc = o->snapshot(o->snapshot_ctx, k, m, y, t_out);
  }
  s->wall = sph_clock() - t_start;
  s->timers = m->timers;
  s->rebuilds = m->timers.rebuilds;
  s->reference_updates = m->timers.reference_updates;
  if (o && o->progress && !rc)
    fprintf(stderr, "sphsolid: %s %dx%d done, %ld steps, %.2f s\n", c->name, nx, ny, s->steps, s->wall);
  probe_free(&pu);
  probe_free(&ps);
  sph_rk3_free(w);
  free(y);
  sph_load_free(load);
  sph_model_free(m);
  return rc;
}
