#include "sph_kernel.h"

#include <math.h>
#include <string.h>

/* s w(q) of the cubic spline, w = {1 - 3/2 q^2 + 3/4 q^3; 1/4 (2-q)^3; 0} (Monaghan 1992; paper,
 * section 2), s applied in this order: sph_kernel_w with s = norm / h^2 */
static double cubic_sw(double s, double q)
{
  if (q < 1.0)
    return s * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
  if (q < 2.0) {
    const double t = 2.0 - q;
    return s * 0.25 * t * t * t;
  }
  return 0.0;
}

/* s dw/dq of the cubic spline, dw/dq = {-3 q + 9/4 q^2; -3/4 (2-q)^2; 0} */
static double cubic_sdw(double s, double q)
{
  if (q < 1.0)
    return s * (-3.0 * q + 2.25 * q * q);
  if (q < 2.0) {
    const double t = 2.0 - q;
    return -s * 0.75 * t * t;
  }
  return 0.0;
}

static double cubic_w(double q) { return cubic_sw(1.0, q); }
static double cubic_dw(double q) { return cubic_sdw(1.0, q); }
static double cubic_dwq(double q) { return q < 1.0 ? -3.0 + 2.25 * q : q < 2.0 ? -0.75 * (2.0 - q) * (2.0 - q) / q : 0.0; }

/* Wendland C2 (Wendland 1995): w = (1 - q/2)^4 (2q + 1), dw/dq = -5 q (1 - q/2)^3, q < 2 */
static double wc2_w(double q)
{
  const double t = q < 2.0 ? 1.0 - 0.5 * q : 0.0, t2 = t * t;
  return t2 * t2 * (2.0 * q + 1.0);
}
static double wc2_dwq(double q)
{
  const double t = q < 2.0 ? 1.0 - 0.5 * q : 0.0;
  return -5.0 * t * t * t;
}
static double wc2_dw(double q) { return q * wc2_dwq(q); }

/* Wendland C4 (Wendland 1995; Dehnen and Aly 2012): w = (1 - q/2)^6 (35/12 q^2 + 3q + 1),
 * dw/dq = -14/3 q (1 - q/2)^5 (1 + 5/2 q), q < 2 */
static double wc4_w(double q)
{
  const double t = q < 2.0 ? 1.0 - 0.5 * q : 0.0, t3 = t * t * t;
  return t3 * t3 * ((35.0 / 12.0) * q * q + 3.0 * q + 1.0);
}
static double wc4_dwq(double q)
{
  const double t = q < 2.0 ? 1.0 - 0.5 * q : 0.0, t2 = t * t;
  return (-14.0 / 3.0) * t2 * t2 * t * (1.0 + 2.5 * q);
}
static double wc4_dw(double q) { return q * wc4_dwq(q); }

/* quintic spline (Morris 1996): w = (3-q)^5 - 6 (2-q)^5 + 15 (1-q)^5, each term while positive */
static double p5(double t) { return t > 0.0 ? t * t * t * t * t : 0.0; }
static double p4(double t) { return t > 0.0 ? t * t * t * t : 0.0; }
static double quintic_w(double q) { return p5(3.0 - q) - 6.0 * p5(2.0 - q) + 15.0 * p5(1.0 - q); }
/* dw/dq = -5 [(3-q)^4 - 6 (2-q)^4 + 15 (1-q)^4]; on q < 1 the bracket is 24 q - 24 q^3 + 10 q^4,
 * (dw/dq) / q = -120 + 120 q^2 - 50 q^3 (no cancellation of 81 - 96 + 15 at small q) */
static double quintic_dwq_inner(double q) { return -120.0 + q * q * (120.0 - 50.0 * q); }
static double quintic_dw(double q)
{
  return q < 1.0 ? q * quintic_dwq_inner(q) : -5.0 * (p4(3.0 - q) - 6.0 * p4(2.0 - q) + 15.0 * p4(1.0 - q));
}
static double quintic_dwq(double q) { return q < 1.0 ? quintic_dwq_inner(q) : quintic_dw(q) / q; }

const sph_kernel_type sph_kernel_cubic = {"cubic", 2.0, 10.0 / (7.0 * M_PI), cubic_w, cubic_dw, cubic_dwq};
const sph_kernel_type sph_kernel_wendland_c2 = {"wendland-c2", 2.0, 7.0 / (4.0 * M_PI), wc2_w, wc2_dw, wc2_dwq};
const sph_kernel_type sph_kernel_wendland_c4 = {"wendland-c4", 2.0, 9.0 / (4.0 * M_PI), wc4_w, wc4_dw, wc4_dwq};
const sph_kernel_type sph_kernel_quintic = {"quintic", 3.0, 7.0 / (478.0 * M_PI), quintic_w, quintic_dw, quintic_dwq};

const sph_kernel_type *const sph_kernel_types[] = {&sph_kernel_cubic, &sph_kernel_wendland_c2, &sph_kernel_wendland_c4,
                                                   &sph_kernel_quintic, NULL};

const sph_kernel_type *sph_kernel_type_find(const char *name)
{
  for (int i = 0; sph_kernel_types[i]; i++)
    if (!strcmp(sph_kernel_types[i]->name, name))
      return sph_kernel_types[i];
  return NULL;
}

/* W = norm / h^2 w(r / h); the cubic spline by its own pieces with s applied first, the order of
 * the default's operations (its runs unchanged to the last bit) */
double sph_kernel_w(const sph_kernel_type *k, double h, double r)
{
  const double q = r / h, s = k->norm / (h * h);
  if (k == &sph_kernel_cubic)
    return cubic_sw(s, q);
  return q < k->support ? s * k->w(q) : 0.0;
}

/* dW/dr = norm / h^3 (dw/dq)(r / h), the cubic spline as in sph_kernel_w */
double sph_kernel_dw(const sph_kernel_type *k, double h, double r)
{
  const double q = r / h, s = k->norm / (h * h * h);
  if (k == &sph_kernel_cubic)
    return cubic_sdw(s, q);
  return q < k->support ? s * k->dw(q) : 0.0;
}

void sph_kernel_grad(const sph_kernel_type *k, double h, const double d[2], double g[2])
{
  const double r = hypot(d[0], d[1]);
  if (r == 0.0) {
    g[0] = g[1] = 0.0;
    return;
  }
  const double f = sph_kernel_dw(k, h, r) / r;
  g[0] = f * d[0];
  g[1] = f * d[1];
}
