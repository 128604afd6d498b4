/* Exponential of a real 2x2 matrix in closed form (the rate form's F <- exp(dt L) F, eq. 9).
 * Pure maths; checked against gsl_linalg_exponential_ss in the tests. */
#ifndef SPH_EXPM_H
#define SPH_EXPM_H

/* E = exp(A), A and E row-major {A11, A12, A21, A22}. */
void sph_expm2(const double A[4], double E[4]);

#endif
