#ifndef VAL_ORDER_H
#define VAL_ORDER_H

#include <stddef.h>

#include "sph_error.h"

typedef struct {
    double slope;
    double stderr_slope;
    double intercept;
    size_t n;
} val_order_fit;

double val_order_pair(double e_coarse, double e_fine, double dx_coarse, double dx_fine);
int val_order_fit_loglog(const double *dx, const double *e, size_t n, val_order_fit *fit);
double val_order_dx(double w, double h, double particles);

#endif
