#include "sph_expm.h"

#include <math.h>

/* A = t 1 + B with tr B = 0, B^2 = d 1 (d = -det B): exp(A) = e^t [c(d) 1 + s(d) B],
 * c = cosh sqrt(d), s = sinh sqrt(d) / sqrt(d) for d > 0, cos / sin for d < 0 */
void sph_expm2(const double A[4], double E[4])
{
  const double t = 0.5 * (A[0] + A[3]);
  const double b0 = A[0] - t, b1 = A[1], b2 = A[2], b3 = A[3] - t;
  const double d = b0 * b0 + b1 * b2; /* -det B */
  double c, s;
  if (fabs(d) < 1e-6) { /* series: c = 1 + d/2 + d^2/24 + d^3/720, s = 1 + d/6 + d^2/120 + d^3/5040; next terms < 1e-26 */
    c = 1.0 + d * (0.5 + d * (1.0 / 24.0 + d / 720.0));
    s = 1.0 + d * (1.0 / 6.0 + d * (1.0 / 120.0 + d / 5040.0));
  } else if (d > 0) {
    const double r = sqrt(d);
    c = cosh(r);
    s = sinh(r) / r;
  } else {
    const double r = sqrt(-d);
    c = cos(r);
    s = sin(r) / r;
  }
  const double e = exp(t);
  E[0] = e * (c + s * b0);
  E[1] = e * s * b1;
  E[2] = e * s * b2;
  E[3] = e * (c + s * b3);
}
