#include "sph_correct.h"

#include <math.h>

#include "sph_error.h"
#include "sph_kernel.h"

/* One neighbour's share of the moment sums of eq. (2): M += vw r r^T, m -= vw r, r = x - x_b */
static inline void correct_moments_add(double vw, double r0, double r1, double M[3], double m[2])
{
  M[0] += vw * r0 * r0;
  M[1] += vw * r0 * r1;
  M[2] += vw * r1 * r1;
  m[0] -= vw * r0;
  m[1] -= vw * r1;
}

/* beta = M^-1 m (eq. 2) and det M; SPH_ESING if M is singular */
static int correct_solve(const double M[3], const double m[2], const double x[2], double beta[2], double *det_out)
{
  const double det = M[0] * M[2] - M[1] * M[1];
  if (!(fabs(det) > 1e-14 * (M[0] * M[2] + M[1] * M[1]) && det != 0.0))
    return sph_error(SPH_ESING, "singular kernel moment matrix at (%g, %g): too few neighbours", x[0], x[1]);
  beta[0] = (M[2] * m[0] - M[1] * m[1]) / det;
  beta[1] = (M[0] * m[1] - M[1] * m[0]) / det;
  *det_out = det;
  return SPH_OK;
}

/* Moment sums at x: M = sum V r(x)r W, m = -sum V r W with r = x - x_b (eq. 2); beta = M^-1 m. */
static int correct_beta(const sph_kernel_type *kf, double h, const double x[2], size_t nb, const double *xb, const double *Vb, double beta[2])
{
  double M[3] = {0, 0, 0}, m[2] = {0, 0}, det;
  for (size_t b = 0; b < nb; b++) {
    const double r0 = x[0] - xb[2 * b], r1 = x[1] - xb[2 * b + 1];
    correct_moments_add(Vb[b] * sph_kernel_w(kf, h, hypot(r0, r1)), r0, r1, M, m);
  }
  return correct_solve(M, m, x, beta, &det);
}

/* alpha(x) = 1 / sum V [1 + beta.(x - x_b)] W (eq. 3); W~_b = alpha W_b [1 + beta.r] (eq. 1) */
static int correct_alpha(const sph_kernel_type *kf, double h, const double x[2], size_t nb, const double *xb, const double *Vb,
                         double beta[2], double *alpha)
{
  double s = 0;
  int rc = correct_beta(kf, h, x, nb, xb, Vb, beta);
  if (rc)
    return rc;
  for (size_t b = 0; b < nb; b++) {
    const double r0 = x[0] - xb[2 * b], r1 = x[1] - xb[2 * b + 1];
    s += Vb[b] * sph_kernel_w(kf, h, hypot(r0, r1)) * (1.0 + beta[0] * r0 + beta[1] * r1);
  }
  *alpha = 1.0 / s;
  return SPH_OK;
}

static double correct_value(const sph_kernel_type *kf, double h, const double x[2], const double xb[2], const double beta[2],
                            double alpha)
{
  const double r0 = x[0] - xb[0], r1 = x[1] - xb[1];
  return alpha * sph_kernel_w(kf, h, hypot(r0, r1)) * (1.0 + beta[0] * r0 + beta[1] * r1);
}

/* Exact derivative of eqs. (1)-(3): d beta = M^-1 (dm - dM beta), d alpha = -alpha^2 ds, given the
 * spline's W_b(x) in Wt and grad W_b(x) in gWt (overwritten by W~_b, grad W~_b). */
static int correct_analytic_given(const double x[2], size_t nb, const double *xb, const double *Vb, double *Wt,
                                  double *gWt)
{
  double M[3] = {0, 0, 0}, mv[2] = {0, 0}, dM[2][3] = {{0}}, dm[2][2] = {{0}};
  for (size_t b = 0; b < nb; b++) {
    const double r0 = x[0] - xb[2 * b], r1 = x[1] - xb[2 * b + 1];
    const double vw = Vb[b] * Wt[b], vg0 = Vb[b] * gWt[2 * b], vg1 = Vb[b] * gWt[2 * b + 1];
    correct_moments_add(vw, r0, r1, M, mv);
    /* d/dx_k of M = sum V r r^T W and m = -sum V r W, dr/dx_k = e_k, written out per k */
    dM[0][0] += 2.0 * r0 * vw + r0 * r0 * vg0;
    dM[0][1] += r1 * vw + r0 * r1 * vg0;
    dM[0][2] += r1 * r1 * vg0;
    dm[0][0] -= vw + r0 * vg0;
    dm[0][1] -= r1 * vg0;
    dM[1][0] += r0 * r0 * vg1;
    dM[1][1] += r0 * vw + r0 * r1 * vg1;
    dM[1][2] += 2.0 * r1 * vw + r1 * r1 * vg1;
    dm[1][0] -= r0 * vg1;
    dm[1][1] -= vw + r1 * vg1;
  }
  double beta[2] = {0, 0}, det = 0; /* set by correct_solve */
  const int rc = correct_solve(M, mv, x, beta, &det);
  if (rc)
    return rc;
  double dbeta[2][2];
  for (int k = 0; k < 2; k++) {
    const double q0 = dm[k][0] - (dM[k][0] * beta[0] + dM[k][1] * beta[1]);
    const double q1 = dm[k][1] - (dM[k][1] * beta[0] + dM[k][2] * beta[1]);
    dbeta[k][0] = (M[2] * q0 - M[1] * q1) / det;
    dbeta[k][1] = (M[0] * q1 - M[1] * q0) / det;
  }
  double s = 0, ds[2] = {0, 0};
  for (size_t b = 0; b < nb; b++) {
    const double r[2] = {x[0] - xb[2 * b], x[1] - xb[2 * b + 1]};
    const double w = Wt[b], c = 1.0 + beta[0] * r[0] + beta[1] * r[1];
    s += Vb[b] * c * w;
    for (int k = 0; k < 2; k++) {
      const double dc = dbeta[k][0] * r[0] + dbeta[k][1] * r[1] + beta[k];
      gWt[2 * b + k] = dc * w + c * gWt[2 * b + k]; /* d(W c), alpha applied below */
      ds[k] += Vb[b] * gWt[2 * b + k];
    }
    Wt[b] = c * w;
  }
  const double alpha = 1.0 / s;
  for (size_t b = 0; b < nb; b++) {
    for (int k = 0; k < 2; k++)
      gWt[2 * b + k] = alpha * gWt[2 * b + k] - alpha * alpha * ds[k] * Wt[b];
    Wt[b] *= alpha;
  }
  return SPH_OK;
}

/* eqs. (1)-(3) at x: the spline W_b(x) and its gradient, then their correction */
static int correct_analytic(const sph_kernel_type *kf, double h, const double x[2], size_t nb, const double *xb, const double *Vb, double *Wt,
                            double *gWt)
{
  for (size_t b = 0; b < nb; b++) {
    const double r[2] = {x[0] - xb[2 * b], x[1] - xb[2 * b + 1]};
    Wt[b] = sph_kernel_w(kf, h, hypot(r[0], r[1]));
    sph_kernel_grad(kf, h, r, gWt + 2 * b);
  }
  return correct_analytic_given(x, nb, xb, Vb, Wt, gWt);
}

int sph_correct_given(const double x[2], size_t nb, const double *xb, const double *Vb, double *Wt, double *gWt)
{
  return correct_analytic_given(x, nb, xb, Vb, Wt, gWt);
}

/* Forward difference of eq. (4): (W~_b(x + dh e_k) - W~_b(x)) / dh, dh = fd_dh h. */
static int correct_fd(const sph_kernel_type *kf, double h, double fd_dh, const double x[2], size_t nb, const double *xb,
                      const double *Vb, double *Wt, double *gWt)
{
  const double dh = fd_dh * h;
  double beta[2], alpha;
  int rc = correct_alpha(kf, h, x, nb, xb, Vb, beta, &alpha);
  if (rc)
    return rc;
  for (size_t b = 0; b < nb; b++)
    Wt[b] = correct_value(kf, h, x, xb + 2 * b, beta, alpha);
  for (int k = 0; k < 2; k++) {
    double xs[2] = {x[0], x[1]}, bs[2], as;
    xs[k] += dh;
    rc = correct_alpha(kf, h, xs, nb, xb, Vb, bs, &as);
    if (rc)
      return rc;
    for (size_t b = 0; b < nb; b++)
      gWt[2 * b + k] = (correct_value(kf, h, xs, xb + 2 * b, bs, as) - Wt[b]) / dh;
  }
  return SPH_OK;
}

int sph_correct_eval(enum sph_kernel_mode mode, const sph_kernel_type *kf, double h, double fd_dh, const double x[2],
                     size_t nb, const double *xb, const double *Vb, double *Wt, double *gWt)
{
  switch (mode) {
  case SPH_KERNEL_STANDARD:
    for (size_t b = 0; b < nb; b++) {
      const double r[2] = {x[0] - xb[2 * b], x[1] - xb[2 * b + 1]};
      Wt[b] = sph_kernel_w(kf, h, hypot(r[0], r[1]));
      sph_kernel_grad(kf, h, r, gWt + 2 * b);
    }
    return SPH_OK;
  case SPH_KERNEL_CORRECTED:
    return correct_analytic(kf, h, x, nb, xb, Vb, Wt, gWt);
  case SPH_KERNEL_CORRECTED_FD:
    return correct_fd(kf, h, fd_dh, x, nb, xb, Vb, Wt, gWt);
  }
  return sph_error(SPH_EINVAL, "unknown kernel mode %d", (int)mode);
}
