#ifndef SPH_VARIANT_H
#define SPH_VARIANT_H

#include <stddef.h>
#include <stdio.h>

#include "sph_case.h"
#include "sph_error.h"
#include "sph_series.h"

/* One row of the variants study (the paper's 6.3): a formulation variant
   (kernel x deformation form x force form) at one resolution, measured against the gold
   reference, or the record of its breakdown before the end time (a result, not an error). */
typedef enum { SPH_VARIANT_OK, SPH_VARIANT_BROKE } sph_variant_status;

typedef struct {
    char case_name[64];
    long particles;
    char kernel[32];
    char deformation[32];
    char force[32];
    sph_variant_status status;
    double e_u, e_sigma, drift, balance, hg; /* NaN for a broken-down variant */
    double wall_s;                           /* the run's own wall time (cached runs: when it ran) */
    double steps, rebuilds;                  /* RK3 steps, neighbour-list rebuilds; NaN if not stated */
    double t_break;                          /* broken down: time of the failing step; NaN if unknown */
    long step_break;                         /* broken down: the failing step; 0 if unknown */
    char reason[512];                        /* broken down: why, without the "step N, t = T: " prefix */
} sph_variant;

/* What a variant run was asked to be: its metadata must agree. */
typedef struct {
    long particles;
    const char *kernel;
    const char *deformation;
    const char *force;
} sph_variant_key;

void sph_variant_init(sph_variant *v, const sph_case *c, const sph_variant_key *key);
int sph_variant_measure(const sph_case *c, const sph_variant_key *key, const sph_series *run,
                        const sph_series *gold, sph_variant *v, sph_error *err);
int sph_variant_breakdown(const char *marker, sph_variant *v, sph_error *err);
int sph_variant_from_files(const sph_case *c, const sph_variant_key *key, const char *run_path,
                           const char *gold_path, sph_variant *v, sph_error *err);
int sph_variant_write(FILE *f, const sph_variant *v, size_t n);
int sph_variant_read(const char *path, sph_variant **v, size_t *n, sph_error *err);
const char *sph_variant_label(const sph_variant *v, char *buf, size_t cap);

#endif
