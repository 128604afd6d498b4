/* Kernel functions in 2D (paper section 2; [sph] kernel_function): a type table per family (like
 * GSL's gsl_interp_type), W(r, h) = norm / h^2 w(q), q = r / h, w = 0 for q >= support. Pure maths,
 * no state. */
#ifndef SPH_KERNEL_H
#define SPH_KERNEL_H

#include <math.h>

typedef struct {
  const char *name; /* as in [sph] kernel_function */
  double support;   /* W vanishes for q >= support */
  double norm;      /* sigma_2: the integral of W over the plane is 1 */
  double (*w)(double q);   /* the shape w(q), 0 for q >= support */
  double (*dw)(double q);  /* dw/dq */
  double (*dwq)(double q); /* (dw/dq) / q, finite at q = 0: grad W = norm / h^4 dwq(q) (x - x_b) */
} sph_kernel_type;

/* cubic B-spline, support 2h (Monaghan 1992): the paper's kernel, the default */
extern const sph_kernel_type sph_kernel_cubic;
/* Wendland C2, support 2h (Wendland 1995) */
extern const sph_kernel_type sph_kernel_wendland_c2;
/* Wendland C4, support 2h (Wendland 1995; Dehnen and Aly 2012) */
extern const sph_kernel_type sph_kernel_wendland_c4;
/* quintic B-spline, support 3h (Morris 1996) */
extern const sph_kernel_type sph_kernel_quintic;
/* Every kernel function, NULL-terminated. */
extern const sph_kernel_type *const sph_kernel_types[];

/* The type named name, NULL if none. */
const sph_kernel_type *sph_kernel_type_find(const char *name);

/* W(h, r). */
double sph_kernel_w(const sph_kernel_type *k, double h, double r);
/* dW/dr. */
double sph_kernel_dw(const sph_kernel_type *k, double h, double r);
/* grad_x W(|x - xb|) = dW/dr (x - xb)/r, zero at r = 0. */
void sph_kernel_grad(const sph_kernel_type *k, double h, const double d[2], double g[2]);

/* W(h, r) and (dW/dr) / r of the cubic spline in one evaluation from hinv = 1 / h, finite at r = 0 (grad W = (dW/dr / r) d); both 0 for r >= 2h. */
static inline void sph_kernel_cubic_w_dwr(double hinv, double r, double *w, double *dwr)
{
  /* both pieces computed, then selected: no branch, so a loop over pairs vectorises (the outer piece's
   * division by r = 0 is never selected) */
  const double q = r * hinv, s = (10.0 / (7.0 * M_PI)) * hinv * hinv, t = 2.0 - q;
  const double w_in = s * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
  const double d_in = s * hinv * hinv * (-3.0 + 2.25 * q); /* (-3 q + 9/4 q^2) / (h q) */
  const double w_out = s * 0.25 * t * t * t;
  const double d_out = -s * hinv * 0.75 * t * t / r;
  *w = q < 1.0 ? w_in : q < 2.0 ? w_out : 0.0;
  *dwr = q < 1.0 ? d_in : q < 2.0 ? d_out : 0.0;
}

/* The same for any kernel function; the cubic spline inline, the others through their table.
 * Inline: the rate form builds its kernels at every right-hand side. */
static inline void sph_kernel_w_dwr(const sph_kernel_type *k, double hinv, double r, double *w, double *dwr)
{
  if (k == &sph_kernel_cubic) {
    sph_kernel_cubic_w_dwr(hinv, r, w, dwr);
    return;
  }
  const double q = r * hinv, s = k->norm * hinv * hinv;
  if (q < k->support) {
    *w = s * k->w(q);
    *dwr = s * hinv * hinv * k->dwq(q);
  } else
    *w = *dwr = 0.0;
}

#endif
