#include "sph_correct.h"

#include <math.h>

#include "sph_error.h"
#include "sph_parallel.h"
#include "sph_kernel.h"

/* One neighbour's share of the moment sums of eq. (2): M += vw r r^T, m -= vw r, r = x - x_b; M at a[0],
 * a[st], a[2 st], m at a[3 st], a[4 st] */
static inline void correct_moments_add(double vw, double r0, double r1, double *a, size_t st)
{
  a[0] += vw * r0 * r0;
  a[st] += vw * r0 * r1;
  a[2 * st] += vw * r1 * r1;
  a[3 * st] -= vw * r0;
  a[4 * st] -= vw * r1;
}

/* beta = M^-1 m (eq. 2) from the sums M at a[0], a[st], a[2 st] and m at a[3 st], a[4 st]
 * (correct_moments_add) into beta[0], beta[bs], det M into *det; returns 1 if M is singular (beta then
 * meaningless) */
static inline int correct_beta_of(const double *a, size_t st, double *beta, size_t bs, double *det)
{
  const double M0 = a[0], M1 = a[st], M2 = a[2 * st], m0 = a[3 * st], m1 = a[4 * st];
  const double d = M0 * M2 - M1 * M1;
  *det = d;
  beta[0] = (M2 * m0 - M1 * m1) / d;
  beta[bs] = (M0 * m1 - M1 * m0) / d;
  return !(fabs(d) > 1e-14 * (M0 * M2 + M1 * M1)) | (d == 0.0);
}

/* the message of a singular moment matrix at x */
static int correct_singular(const double x[2])
{
  return sph_error(SPH_ESING, "singular kernel moment matrix at (%g, %g): too few neighbours", x[0], x[1]);
}

/* Moment sums at x: M = sum V r(x)r W, m = -sum V r W with r = x - x_b (eq. 2); beta = M^-1 m. */
static int correct_beta(const sph_kernel_type *kf, double h, const double x[2], size_t nb, const double *xb, const double *Vb, double beta[2])
{
  double a[5] = {0, 0, 0, 0, 0}, det; /* M, m */
  for (size_t b = 0; b < nb; b++) {
    const double r0 = x[0] - xb[2 * b], r1 = x[1] - xb[2 * b + 1];
    correct_moments_add(Vb[b] * sph_kernel_w(kf, h, hypot(r0, r1)), r0, r1, a, 1);
  }
  return correct_beta_of(a, 1, beta, 1, &det) ? correct_singular(x) : SPH_OK;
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

/* The moment sums of the analytic gradient, in a[CORRECT_SUMS]: M (3) and m (2) of eq. (2), then
 * d/dx_0 of M (3) and m (2), then d/dx_1 of M (3) and m (2) */
#define CORRECT_SUMS 15

/* One neighbour's terms of those sums (sum q at a[q st]): r = x - x_b, vw = V_b W_b, vg = V_b grad W_b;
 * dr/dx_k = e_k */
static inline void correct_pair_moments(double r0, double r1, double vw, double vg0, double vg1, double *a, size_t st)
{
  correct_moments_add(vw, r0, r1, a, st);
  a[5 * st] += 2.0 * r0 * vw + r0 * r0 * vg0;
  a[6 * st] += r1 * vw + r0 * r1 * vg0;
  a[7 * st] += r1 * r1 * vg0;
  a[8 * st] -= vw + r0 * vg0;
  a[9 * st] -= r1 * vg0;
  a[10 * st] += r0 * r0 * vg1;
  a[11 * st] += r0 * vw + r0 * r1 * vg1;
  a[12 * st] += 2.0 * r1 * vw + r1 * r1 * vg1;
  a[13 * st] -= r0 * vg1;
  a[14 * st] -= vw + r1 * vg1;
}

/* c = (beta, d beta / dx_0, d beta / dx_1), coefficient q at c[q cs]: beta = M^-1 m (eq. 2) and
 * d beta / dx_k = M^-1 (dm - dM beta) from the sums q at a[q st] (CORRECT_SUMS of them); returns 1 if M
 * is singular (strides: the lanes of sph_correct_given_lanes side by side, or 1) */
static inline int correct_coefficients_of(const double *a, size_t st, double *c, size_t cs)
{
  double det;
  const int singular = correct_beta_of(a, st, c, cs, &det);
  const double M0 = a[0], M1 = a[st], M2 = a[2 * st], b0 = c[0], b1 = c[cs];
  for (size_t k = 0; k < 2; k++) {
    const double dM0 = a[(5 + 5 * k) * st], dM1 = a[(6 + 5 * k) * st], dM2 = a[(7 + 5 * k) * st];
    const double q0 = a[(8 + 5 * k) * st] - (dM0 * b0 + dM1 * b1);
    const double q1 = a[(9 + 5 * k) * st] - (dM1 * b0 + dM2 * b1);
    c[(2 + 2 * k) * cs] = (M2 * q0 - M1 * q1) / det;
    c[(3 + 2 * k) * cs] = (M0 * q1 - M1 * q0) / det;
  }
  return singular;
}

/* One neighbour of eq. (1) before alpha: c = 1 + beta.r, *w <- c W_b, g <- d(c W_b)/dx = dc W_b + c grad W_b;
 * the sums s = sum V c W and ds = sum V d(c W)/dx of eq. (3). db = (beta, d beta/dx_0, d beta/dx_1). */
static inline void correct_pair_linear(double r0, double r1, double V, double b0, double b1, double d00, double d01,
                                       double d10, double d11, double *w, double *g0, double *g1, double *s, double *ds0,
                                       double *ds1)
{
  const double c = 1.0 + b0 * r0 + b1 * r1;
  *s += V * c * *w;
  const double dc0 = d00 * r0 + d01 * r1 + b0, dc1 = d10 * r0 + d11 * r1 + b1;
  *g0 = dc0 * *w + c * *g0;
  *ds0 += V * *g0;
  *g1 = dc1 * *w + c * *g1;
  *ds1 += V * *g1;
  *w = c * *w;
}

/* alpha = 1 / s (eq. 3) applied: W~ = alpha c W, grad W~ = alpha d(c W)/dx - alpha^2 ds c W */
static inline void correct_pair_alpha(double alpha, double ds0, double ds1, double *w, double *g0, double *g1)
{
  *g0 = alpha * *g0 - alpha * alpha * ds0 * *w;
  *g1 = alpha * *g1 - alpha * alpha * ds1 * *w;
  *w *= alpha;
}

/* Exact derivative of eqs. (1)-(3): d beta = M^-1 (dm - dM beta), d alpha = -alpha^2 ds, given the
 * spline's W_b(x) in Wt and grad W_b(x) in gWt (overwritten by W~_b, grad W~_b). */
static int correct_analytic_given(const double x[2], size_t nb, const double *xb, const double *Vb, double *Wt,
                                  double *gWt)
{
  double a[CORRECT_SUMS] = {0};
  for (size_t b = 0; b < nb; b++)
    correct_pair_moments(x[0] - xb[2 * b], x[1] - xb[2 * b + 1], Vb[b] * Wt[b], Vb[b] * gWt[2 * b],
                         Vb[b] * gWt[2 * b + 1], a, 1);
  double c[6];
  if (correct_coefficients_of(a, 1, c, 1))
    return correct_singular(x);
  double s = 0, ds0 = 0, ds1 = 0;
  for (size_t b = 0; b < nb; b++)
    correct_pair_linear(x[0] - xb[2 * b], x[1] - xb[2 * b + 1], Vb[b], c[0], c[1], c[2], c[3], c[4], c[5], &Wt[b],
                        &gWt[2 * b], &gWt[2 * b + 1], &s, &ds0, &ds1);
  const double alpha = 1.0 / s;
  for (size_t b = 0; b < nb; b++)
    correct_pair_alpha(alpha, ds0, ds1, &Wt[b], &gWt[2 * b], &gWt[2 * b + 1]);
  return SPH_OK;
}

int sph_correct_given_lanes(int rows, const double *x, size_t K, const double *r0, const double *r1, const double *Vb,
                            double *Wt, double *g0, double *g1, int bad[SPH_CORRECT_LANES])
{
  enum { L = SPH_CORRECT_LANES };
  double a[CORRECT_SUMS * L] = {0}; /* sum q of lane l at L q + l */
  for (size_t i = 0; i < K; i++) /* the lanes' sums side by side, each in its entries' order */
SPH_SIMD
    for (int l = 0; l < L; l++) {
      const size_t m = L * i + (size_t)l;
      correct_pair_moments(r0[m], r1[m], Vb[m] * Wt[m], Vb[m] * g0[m], Vb[m] * g1[m], a + l, L);
    }
  double c[6][L]; /* beta, d beta/dx_0, d beta/dx_1 per lane */
  int singular[L];
SPH_SIMD
  for (int l = 0; l < L; l++)
    singular[l] = correct_coefficients_of(a + l, L, &c[0][l], L);
  int nbad = 0;
  for (int l = 0; l < L; l++) {
    bad[l] = l < rows && singular[l];
    nbad += bad[l];
    if (bad[l])
      correct_singular(x + 2 * l);
    for (int q = 0; l >= rows && q < 6; q++) /* a padding lane */
      c[q][l] = 0.0;
  }
  if (nbad)
    return SPH_ESING;
  double s[L] = {0}, ds0[L] = {0}, ds1[L] = {0};
  for (size_t i = 0; i < K; i++)
SPH_SIMD
    for (int l = 0; l < L; l++) {
      const size_t m = L * i + (size_t)l;
      correct_pair_linear(r0[m], r1[m], Vb[m], c[0][l], c[1][l], c[2][l], c[3][l], c[4][l], c[5][l], &Wt[m], &g0[m],
                          &g1[m], &s[l], &ds0[l], &ds1[l]);
    }
  double alpha[L];
  for (int l = 0; l < L; l++)
    alpha[l] = 1.0 / s[l];
  for (size_t i = 0; i < K; i++)
SPH_SIMD
    for (int l = 0; l < L; l++) {
      const size_t m = L * i + (size_t)l;
      correct_pair_alpha(alpha[l], ds0[l], ds1[l], &Wt[m], &g0[m], &g1[m]);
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
