#include "sph_rate.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sph_cells.h"
#include "sph_clock.h"
#include "sph_error.h"
#include "sph_expm.h"
#include "sph_hourglass.h"
#include "sph_kernel.h"
#include "sph_rk3.h"

void sph_rate_free(sph_model *m)
{
  free(m->vl_start);
  free(m->vl_idx);
  free(m->vl_tr);
  free(m->vl_g);
  free(m->vl_x);
  free(m->Scur);
  free(m->L);
  free(m->Vcur);
  free(m->Sig);
  free(m->pos);
}

int sph_rate_alloc(sph_model *m, double skin)
{
  const size_t nb = (size_t)m->nb;
  m->skin = skin * m->h;
  m->vl_start = malloc((nb + 1) * sizeof *m->vl_start);
  m->vl_x = malloc(2 * nb * sizeof *m->vl_x);
  m->Scur = malloc(2 * nb * sizeof *m->Scur);
  m->L = malloc(4 * nb * sizeof *m->L);
  m->Vcur = malloc((size_t)m->lat->n * sizeof *m->Vcur);
  m->Sig = malloc(4 * nb * sizeof *m->Sig);
  m->pos = malloc(2 * (size_t)m->lat->n * sizeof *m->pos);
  if (!m->vl_start || !m->vl_x || !m->Scur || !m->L || !m->Vcur || !m->Sig || !m->pos)
    return sph_error(SPH_ENOMEM, "out of memory for the rate form");
  memcpy(m->Vcur, m->lat->V, (size_t)m->lat->n * sizeof *m->Vcur);
  return SPH_OK;
}

/* Verlet list: every lattice point within 2h + skin of body particle a at the current positions
 * (the particle itself included: it enters the kernel sums), and the reverse-entry index. */
static int rate_build(sph_model *m, const double *pos)
{
  const int nb = m->nb, n = m->lat->n;
  sph_cells *cells = sph_cells_alloc((size_t)n, pos, SPH_KERNEL_SUPPORT * m->h + m->skin);
  if (!cells)
    return sph_error(SPH_ENOMEM, "out of memory building the Verlet list");
  size_t total = 0;
  for (int a = 0; a < nb; a++) {
    m->vl_start[a] = (int)total;
    total += sph_cells_query(cells, pos + 2 * a, 0, NULL);
  }
  m->vl_start[nb] = (int)total;
  if (total > m->vl_cap) {
    free(m->vl_idx);
    free(m->vl_tr);
    free(m->vl_g);
    m->vl_cap = total + total / 4;
    m->vl_idx = malloc(m->vl_cap * sizeof *m->vl_idx);
    m->vl_tr = malloc(m->vl_cap * sizeof *m->vl_tr);
    m->vl_g = malloc(2 * m->vl_cap * sizeof *m->vl_g);
    if (!m->vl_idx || !m->vl_tr || !m->vl_g) {
      sph_cells_free(cells);
      m->vl_cap = 0;
      return sph_error(SPH_ENOMEM, "out of memory for the Verlet list");
    }
  }
  for (int a = 0; a < nb; a++)
    sph_cells_query(cells, pos + 2 * a, (size_t)(m->vl_start[a + 1] - m->vl_start[a]), m->vl_idx + m->vl_start[a]);
  sph_cells_free(cells);
  /* each list in index order, so that the sums over pairs within 2h do not depend on the skin */
  for (int a = 0; a < nb; a++) {
    int *l = m->vl_idx + m->vl_start[a];
    const int len = m->vl_start[a + 1] - m->vl_start[a];
    for (int i = 1; i < len; i++)
      for (int j = i; j > 0 && l[j - 1] > l[j]; j--) {
        const int t = l[j];
        l[j] = l[j - 1];
        l[j - 1] = t;
      }
  }
  for (int a = 0; a < nb; a++)
    for (int e = m->vl_start[a]; e < m->vl_start[a + 1]; e++) {
      const int b = m->vl_idx[e];
      int f = -1;
      if (b < nb)
        for (f = m->vl_start[b]; f < m->vl_start[b + 1] && m->vl_idx[f] != a; f++)
          ;
      m->vl_tr[e] = f;
    }
  memcpy(m->vl_x, pos, 2 * (size_t)nb * sizeof *pos);
  m->rebuilds++;
  return SPH_OK;
}

/* Positions of all lattice points: body X + u, fixed layers at X. */
static void rate_positions(sph_model *m, const double *u, double *pos)
{
  const int nb = m->nb, n = m->lat->n;
  for (int a = 0; a < nb; a++) {
    pos[2 * a] = m->lat->X[2 * a] + u[2 * a];
    pos[2 * a + 1] = m->lat->X[2 * a + 1] + u[2 * a + 1];
  }
  memcpy(pos + 2 * nb, m->lat->X + 2 * nb, 2 * (size_t)(n - nb) * sizeof *pos);
}

/* Corrected kernel gradients at the current x_a with current volumes: vl_g and S_a. */
static int rate_gradients(sph_model *m, const double *pos, double fd_dh)
{
  const int nb = m->nb;
  int rc = SPH_OK;
#pragma omp parallel reduction(max : rc) if (nb >= SPH_OMP_MIN)
  {
    size_t cap = 0;
    double *xb = NULL, *Vb = NULL, *Wt = NULL, *gW = NULL;
    int *map = NULL;
#pragma omp for schedule(static)
    for (int a = 0; a < nb; a++) {
      const int e0 = m->vl_start[a], ne = m->vl_start[a + 1] - e0;
      if ((size_t)ne > cap) {
        cap = (size_t)ne;
        free(xb), free(Vb), free(Wt), free(gW), free(map);
        xb = malloc(2 * cap * sizeof *xb), Vb = malloc(cap * sizeof *Vb), Wt = malloc(cap * sizeof *Wt);
        gW = malloc(2 * cap * sizeof *gW), map = malloc(cap * sizeof *map);
      }
      if (!xb || !Vb || !Wt || !gW || !map) {
        rc = SPH_ENOMEM;
        continue;
      }
      size_t k = 0;
      const double R2 = 4.0 * m->h * m->h;
      for (int e = e0; e < e0 + ne; e++) {
        const int b = m->vl_idx[e];
        const double d0 = pos[2 * b] - pos[2 * a], d1 = pos[2 * b + 1] - pos[2 * a + 1];
        m->vl_g[2 * e] = m->vl_g[2 * e + 1] = 0.0;
        if (d0 * d0 + d1 * d1 >= R2)
          continue;
        xb[2 * k] = pos[2 * b];
        xb[2 * k + 1] = pos[2 * b + 1];
        Vb[k] = m->Vcur[b];
        map[k++] = e;
      }
      if (sph_correct_eval(m->kernel, m->h, fd_dh, pos + 2 * a, k, xb, Vb, Wt, gW)) {
        rc = SPH_ESING;
        continue;
      }
      double s0 = 0, s1 = 0;
      for (size_t i = 0; i < k; i++) {
        const int e = map[i];
        if (m->vl_idx[e] == a)
          continue;
        m->vl_g[2 * e] = Vb[i] * gW[2 * i];
        m->vl_g[2 * e + 1] = Vb[i] * gW[2 * i + 1];
        s0 += m->vl_g[2 * e];
        s1 += m->vl_g[2 * e + 1];
      }
      m->Scur[2 * a] = s0;
      m->Scur[2 * a + 1] = s1;
    }
    free(xb), free(Vb), free(Wt), free(gW), free(map);
  }
  if (rc == SPH_ENOMEM)
    return sph_error(rc, "out of memory in the rate form");
  if (rc)
    return sph_error(rc, "singular kernel correction in the current configuration (particles too far apart)");
  return SPH_OK;
}

int sph_rate_rhs(sph_model *m, const double *y, double *dydt)
{
  const int nb = m->nb;
  const double *u = y, *v = y + 2 * nb, *Fs = y + 4 * nb;
  const double t0 = sph_clock();
  double *pos = m->pos;
  rate_positions(m, u, pos);
  double mv = 0;
  for (int a = 0; a < nb; a++)
    mv = fmax(mv, hypot(pos[2 * a] - m->vl_x[2 * a], pos[2 * a + 1] - m->vl_x[2 * a + 1]));
  int rc = (m->rebuilds == 0 || mv > 0.5 * m->skin) ? rate_build(m, pos) : SPH_OK;
  if (rc)
    return rc;
  sph_model_deformation(m, y); /* m->F and m->x from the state */
  for (int a = 0; a < nb; a++)
    m->Vcur[a] = m->lat->V[a] * (Fs[4 * a] * Fs[4 * a + 3] - Fs[4 * a + 1] * Fs[4 * a + 2]); /* V = J V0 */
  rc = rate_gradients(m, pos, m->fd_dh);
  if (rc)
    return rc;
  /* L_a = sum_b V_b (v_b - v_a) (x) grad W~_b(x_a)  (eq. 6, layers at rest) */
#pragma omp parallel for schedule(static) if (nb >= SPH_OMP_MIN)
  for (int a = 0; a < nb; a++) {
    double l00 = 0, l01 = 0, l10 = 0, l11 = 0;
    for (int e = m->vl_start[a]; e < m->vl_start[a + 1]; e++) {
      const int b = m->vl_idx[e];
      if (b >= nb)
        continue;
      const double g0 = m->vl_g[2 * e], g1 = m->vl_g[2 * e + 1];
      l00 += v[2 * b] * g0;
      l01 += v[2 * b] * g1;
      l10 += v[2 * b + 1] * g0;
      l11 += v[2 * b + 1] * g1;
    }
    const double s0 = m->Scur[2 * a], s1 = m->Scur[2 * a + 1];
    m->L[4 * a] = l00 - v[2 * a] * s0;
    m->L[4 * a + 1] = l01 - v[2 * a] * s1;
    m->L[4 * a + 2] = l10 - v[2 * a + 1] * s0;
    m->L[4 * a + 3] = l11 - v[2 * a + 1] * s1;
  }
  const double t1 = sph_clock();
  m->timers.F += t1 - t0;
  /* V_a sigma_a = V0_a P_a F_a^T (the Kirchhoff stress times V0) */
  const double *st = m->nstate ? m->state : NULL;
  const size_t bad = sph_material_piola(&m->mat, (size_t)nb, m->F, st, m->lat->V, m->Pi, NULL);
  if (bad) {
    const int a = (int)bad - 1;
    return sph_error(SPH_EJAC, "J <= 0 at particle %d, reference position (%g, %g)", a, m->lat->X[2 * a],
                     m->lat->X[2 * a + 1]);
  }
  for (int a = 0; a < nb; a++) {
    const double *P = m->Pi + 4 * a, *F = m->F + 4 * a;
    double *S = m->Sig + 4 * a;
    S[0] = P[0] * F[0] + P[1] * F[1];
    S[1] = P[0] * F[2] + P[1] * F[3];
    S[2] = P[2] * F[0] + P[3] * F[1];
    S[3] = P[2] * F[2] + P[3] * F[3];
  }
  const double t2 = sph_clock();
  m->timers.stress += t2 - t1;
  double whg = 0.0;
  const int ganz = m->hourglass == SPH_HG_FORCE, coll = m->force == SPH_FORCE_COLLOCATION;
  const double *Sig = m->Sig, *x = m->x, *F = m->F;
#pragma omp parallel for schedule(static) reduction(+ : whg) if (nb >= SPH_OMP_MIN)
  for (int c = 0; c < nb; c++) {
    double f0 = 0, f1 = 0, h0 = 0, h1 = 0, sb0 = 0, sb1 = 0;
    const double *Sc = Sig + 4 * c;
    for (int e = m->vl_start[c]; e < m->vl_start[c + 1]; e++) {
      const int a = m->vl_idx[e];
      if (a >= nb)
        continue;
      const double *Sa = Sig + 4 * a;
      if (coll) { /* f_c = V_c sum_a (sigma_a - sigma_c) g_ca over body neighbours: V_c div sigma(x_c) */
        const double g0 = m->vl_g[2 * e], g1 = m->vl_g[2 * e + 1], Va = m->Vcur[a];
        f0 += (Sa[0] * g0 + Sa[1] * g1) / Va;
        f1 += (Sa[2] * g0 + Sa[3] * g1) / Va;
        sb0 += g0;
        sb1 += g1;
      } else { /* f_c = -sum_a V_a sigma_a g_ac + V_c sigma_c S_c: the adjoint of eq. (6) */
        const int tr = m->vl_tr[e];
        const double w0 = m->vl_g[2 * tr], w1 = m->vl_g[2 * tr + 1];
        f0 -= Sa[0] * w0 + Sa[1] * w1;
        f1 -= Sa[2] * w0 + Sa[3] * w1;
      }
    }
    const double s0 = m->Scur[2 * c], s1 = m->Scur[2 * c + 1];
    if (coll) {
      const double Vc = m->Vcur[c];
      f0 = Vc * f0 - (Sc[0] * sb0 + Sc[1] * sb1);
      f1 = Vc * f1 - (Sc[2] * sb0 + Sc[3] * sb1);
    } else {
      f0 += Sc[0] * s0 + Sc[1] * s1;
      f1 += Sc[2] * s0 + Sc[3] * s1;
    }
    if (ganz)
      for (int e = m->start[c]; e < m->start[c + 1]; e++) {
        const int a = m->idx[e];
        const double x0 = x[2 * a] - x[2 * c], x1 = x[2 * a + 1] - x[2 * c + 1];
        const double *X = m->lat->X;
        const double s = sph_hourglass_scalar(m->kp[e], F + 4 * c, F + 4 * a, X[2 * a] - X[2 * c],
                                              X[2 * a + 1] - X[2 * c + 1], x0, x1);
        h0 += s * x0;
        h1 += s * x1;
      }
    const double *Fc = F + 4 * c, *L = m->L + 4 * c;
    double *dF = dydt + 4 * nb + 4 * c; /* dF/dt = L F */
    dF[0] = L[0] * Fc[0] + L[1] * Fc[2];
    dF[1] = L[0] * Fc[1] + L[1] * Fc[3];
    dF[2] = L[2] * Fc[0] + L[3] * Fc[2];
    dF[3] = L[2] * Fc[1] + L[3] * Fc[3];
    if (m->lat->fixed[c]) {
      dydt[2 * c] = dydt[2 * c + 1] = 0.0;
      dydt[2 * nb + 2 * c] = dydt[2 * nb + 2 * c + 1] = 0.0;
      continue;
    }
    whg -= v[2 * c] * h0 + v[2 * c + 1] * h1;
    dydt[2 * c] = v[2 * c];
    dydt[2 * c + 1] = v[2 * c + 1];
    dydt[2 * nb + 2 * c] = (f0 + h0) / m->m[c];
    dydt[2 * nb + 2 * c + 1] = (f1 + h1) / m->m[c];
  }
  dydt[m->iwhg] = whg;
  m->timers.force += sph_clock() - t2;
  m->timers.rhs_calls++;
  return SPH_OK;
}

void sph_rate_euler(double dt, const double *y, const double *k, double *out, void *params)
{
  sph_model *m = params;
  const int nb = m->nb;
#pragma omp parallel for schedule(static) if (nb >= SPH_OMP_MIN)
  for (long i = 0; i < 4L * nb; i++)
    out[i] = y[i] + dt * k[i];
  out[m->iwhg] = y[m->iwhg] + dt * k[m->iwhg];
  out[m->iwhg + 1] = y[m->iwhg + 1] + dt * k[m->iwhg + 1];
#pragma omp parallel for schedule(static) if (nb >= SPH_OMP_MIN)
  for (int a = 0; a < nb; a++) { /* F <- exp(dt L) F  (eq. 9) */
    const double *L = m->L + 4 * a, *F = y + 4 * nb + 4 * a;
    const double A[4] = {dt * L[0], dt * L[1], dt * L[2], dt * L[3]};
    double E[4];
    sph_expm2(A, E);
    double *Fo = out + 4 * nb + 4 * a;
    Fo[0] = E[0] * F[0] + E[1] * F[2];
    Fo[1] = E[0] * F[1] + E[1] * F[3];
    Fo[2] = E[2] * F[0] + E[3] * F[2];
    Fo[3] = E[2] * F[1] + E[3] * F[3];
  }
}
