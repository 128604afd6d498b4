#ifndef VAL_VARIANT_H
#define VAL_VARIANT_H

#include <stddef.h>
#include <stdio.h>

#include "sph_case.h"
#include "val_csv.h"
#include "sph_error.h"
#include "val_series.h"

/* One row of the variants study (the paper's 6.3): a formulation variant
   (kernel x deformation form x force form) at one resolution, measured against the gold
   reference, or the record of its breakdown before the end time (a result, not an error). */
typedef enum { VAL_VARIANT_OK, VAL_VARIANT_BROKE } val_variant_status;

typedef struct {
    char case_name[64];
    long particles;
    char kernel[32];
    char deformation[32];
    char force[32];
    val_variant_status status;
    double e_u, e_sigma, drift, balance, hg; /* NaN for a broken-down variant */
    double wall_s;                           /* the run's own wall time (cached runs: when it ran) */
    double steps, rebuilds;                  /* RK3 steps, neighbour-list rebuilds; NaN if not stated */
    double t_break;                          /* broken down: time of the failing step; NaN if unknown */
    long step_break;                         /* broken down: the failing step; 0 if unknown */
    char reason[512];                        /* broken down: why, without the "step N, t = T: " prefix */
} val_variant;

/* What a variant run was asked to be: its metadata must agree. */
typedef struct {
    long particles;
    const char *kernel;
    const char *deformation;
    const char *force;
} val_variant_key;

void val_variant_init(val_variant *v, const sph_case *c, const val_variant_key *key);
int val_variant_measure(const sph_case *c, const val_variant_key *key, const val_series *run,
                        const val_series *gold, val_variant *v);
int val_variant_breakdown(const char *marker, val_variant *v);
int val_variant_from_files(const sph_case *c, const val_variant_key *key, const char *run_path,
                           const char *gold_path, val_variant *v);
/* The columns of a variant row (sph_variant -o, the report's variants.csv). */
extern const val_record val_variant_record;
const char *val_variant_label(const val_variant *v, char *buf, size_t cap);

#endif
