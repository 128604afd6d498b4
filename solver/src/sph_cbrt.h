/* The inverse cube root x^(-1/3) of a positive finite double, without branches or calls, so that a loop
 * of them vectorises (the stress's J^(-2/3)). Pure maths, no state. */
#ifndef SPH_CBRT_H
#define SPH_CBRT_H

#include <stdint.h>
#include <string.h>

/* Within 2 ulp of x^(-1/3) for 0 < x <= DBL_MAX, subnormal x included (test_cbrt_inverse in
 * test_material.c); NaN for x <= 0, x = inf or NaN. Start: the exponent divided by 3 on the high
 * word, y0 = x^(-1/3) (1 + d), |d| <= 0.035; then twice y <- y (1 + e/3 + 2e^2/9 + 14e^3/81),
 * e = 1 - x y^3: the series of (1 - e)^(-1/3) to e^3, so d <- about 12 d^4 (4e-19 after two steps);
 * the last e carries the rounding of x y^3. */
static inline double sph_cbrt_inverse(double x)
{
  int64_t xb;
  memcpy(&xb, &x, sizeof xb);
  /* x < 2^-1000 (subnormal x included): x 2^300 instead, the result times 2^100 */
  const int64_t tiny = -(int64_t)(xb < INT64_C(0x0170000000000000));
  const int64_t upb = INT64_C(0x3FF0000000000000) + (tiny & (INT64_C(300) << 52));
  /* x <= 0 (-0 included), inf or NaN: the result NaN */
  const int64_t invalid = -(int64_t)((xb <= 0) | (xb >= INT64_C(0x7FF0000000000000)));
  const int64_t downb =
      (INT64_C(0x3FF0000000000000) + (tiny & (INT64_C(100) << 52))) | (invalid & INT64_C(0x7FF8000000000000));
  double up, down;
  memcpy(&up, &upb, sizeof up);
  memcpy(&down, &downb, sizeof down);
  const double xs = x * up;
  uint64_t b;
  memcpy(&b, &xs, sizeof b);
  /* bits(y0) = K - bits(xs) / 3 on the high 32 bits, the division as (hi * ceil(2^33 / 3)) >> 33 (exact
   * for hi < 2^32); K = 0x553ef0ff, found by a search: max |d| = 0.0342 over a period of the exponent */
  const uint64_t third = ((b >> 32) * UINT64_C(0xAAAAAAAB)) >> 33;
  const uint64_t yb = (UINT64_C(0x553ef0ff) - third) << 32;
  double y;
  memcpy(&y, &yb, sizeof y);
  double e = 1.0 - xs * y * y * y; /* (xs y) y y: no overflow or underflow for normal xs */
  y += y * e * (1.0 / 3.0 + e * (2.0 / 9.0 + e * (14.0 / 81.0)));
  e = 1.0 - xs * y * y * y;
  y += y * e * (1.0 / 3.0 + e * (2.0 / 9.0 + e * (14.0 / 81.0)));
  return y * down;
}

#endif
