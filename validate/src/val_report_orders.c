#include "val_report.h"

#include <math.h>
#include <string.h>

static val_report_order *val_report_order_find(val_report *rep, const val_row *r)
{
    size_t i;
    val_report_order *o;
    for (i = 0; i < rep->norders; i++) {
        o = &rep->orders[i];
        if (!strcmp(o->case_name, r->case_name) && !strcmp(o->kernel, r->kernel) && !strcmp(o->metric, r->metric))
            return o;
    }
    if (rep->norders == sizeof rep->orders / sizeof rep->orders[0])
        return NULL;
    o = &rep->orders[rep->norders++];
    memset(o, 0, sizeof *o);
    strcpy(o->case_name, r->case_name);
    strcpy(o->kernel, r->kernel);
    strcpy(o->metric, r->metric);
    return o;
}

static void val_report_order_sort(val_report_order *o)
{
    size_t i, j;
    for (i = 1; i < o->n; i++)
        for (j = i; j > 0 && o->particles[j - 1] > o->particles[j]; j--) {
            long p = o->particles[j];
            double e = o->e[j];
            o->particles[j] = o->particles[j - 1];
            o->e[j] = o->e[j - 1];
            o->particles[j - 1] = p;
            o->e[j - 1] = e;
        }
}

int val_report_orders(val_report *rep)
{
    size_t i, k;
    for (i = 0; i < rep->nrows; i++) {
        const val_row *r = &rep->rows[i];
        val_report_order *o;
        if (!strcmp(r->metric, "hg") || !(r->value > 0.0) || !val_report_case(rep, r->case_name))
            continue;
        o = val_report_order_find(rep, r);
        if (!o)
            return sph_error(SPH_ENOMEM, "too many convergence series");
        if (o->n < sizeof o->e / sizeof o->e[0]) {
            o->particles[o->n] = r->particles;
            o->e[o->n] = r->value;
            o->n++;
        }
    }
    for (i = 0; i < rep->norders; i++) {
        val_report_order *o = &rep->orders[i];
        const sph_case *c = val_report_case(rep, o->case_name);
        double w = c ? c->W : 1.0, h = c ? c->H : 1.0;
        size_t prev[sizeof o->e / sizeof o->e[0]];
        val_report_order_sort(o);
        for (k = 0; k < o->n; k++)
            o->dx[k] = val_order_dx(w, h, (double)o->particles[k]);
        val_order_pairs(o->dx, o->e, o->n, o->pair, prev);
        o->have_fit = val_order_fit_levels(o->dx, o->e, o->n, &o->fit) == SPH_OK && o->fit.n >= 2;
    }
    return SPH_OK;
}
