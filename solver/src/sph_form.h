/* The deformation forms of SPEC section 2 as type tables (like GSL's gsl_odeiv2_step_type),
 * selected once: how F is obtained and which operator the stress acts through.
 *   referential: F from u by the reference operator (eq. 8), the force its adjoint (eq. 5);
 *   rate: F integrated in the state, dF/dt = L F (eq. 9) with L by the current operator (eq. 6),
 *         the force the current operator's adjoint on V sigma;
 *   rate-exp: the same with F <- exp(dt L) F in every Euler substep of the integrator;
 *   updated: F = F_r F_0, F_r from x by the operator of an updated reference configuration (the
 *            positions and volumes at the last update, F_0 the F there), moved to the current
 *            configuration after a step whose stretch since the reference exceeds a bound. */
#ifndef SPH_FORM_H
#define SPH_FORM_H

struct sph_model;

typedef struct {
  const char *name;
  int nF; /* numbers of F per particle in the state, after u and v */
  /* The form's own data into m->form_data; SPH_OK or an error code with the message set. */
  int (*alloc)(struct sph_model *m);
  void (*free)(void *data);
  /* F and x of every body particle from the state y into m->F, m->x. */
  void (*deformation)(struct sph_model *m, const double *y);
  /* dy/dt without external loads (dW_ext/dt is not written). */
  int (*rhs)(struct sph_model *m, const double *y, double *dydt);
  /* The integrator's forward-Euler substep out = E(y) given k = f(y); NULL: out = y + dt k. */
  void (*euler)(struct sph_model *m, double dt, const double *y, const double *k, double *out);
  /* Once the loads have read the operators: drops what the form's right-hand side never reads; NULL:
   * nothing. SPH_OK or an error code with the message set. */
  int (*release)(struct sph_model *m);
  /* After a completed step with state y: the form's own update; NULL: nothing. SPH_OK or an error code
   * with the message set. */
  int (*step)(struct sph_model *m, const double *y);
} sph_form_type;

extern const sph_form_type sph_form_referential, sph_form_rate, sph_form_rate_exp, sph_form_updated;

#endif
