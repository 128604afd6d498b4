/* Shared helpers of the solver tests: a case file written from text, the model of a case. */
#ifndef SPH_TEST_UTIL_H
#define SPH_TEST_UTIL_H

#include <stdarg.h>
#include <setjmp.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sph_case.h"
#include "sph_error.h"
#include "sph_model.h"
#include "sph_run.h"

#ifdef _OPENMP
#include <omp.h>
#endif

/* The number of threads of the next parallel regions; returns the number before (1 without OpenMP,
 * where it does nothing). */
static inline int test_set_threads(int n)
{
#ifdef _OPENMP
  const int before = omp_get_max_threads();
  omp_set_num_threads(n);
  return before;
#else
  (void)n;
  return 1;
#endif
}

/* A valid base case: the swing configuration, edited by the tests through --set overrides. */
static const char test_base_case[] =
    "[case]\nname = test\n[geometry]\nW = 1\nH = 1\nclamped = bottom\n"
    "[material]\nmodel = neo-hooke\nrho0 = 1\nmu = 1.25\nk = 68\n"
    "[initial]\nvx = 0.5*Y\nvy = 0\n[time]\nend = 5\noutput = 0.05\n"
    "[probes]\ndisplacement = 1, 1\nstress = 0.5, 0.5\n[sph]\nparticles = 441\n";

/* Writes text to a temporary file and returns its path (static buffer). */
static inline const char *test_write_file(const char *text)
{
  static char path[64];
  snprintf(path, sizeof path, "/tmp/sph_test_XXXXXX");
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  FILE *f = fdopen(fd, "w");
  fputs(text, f);
  fclose(f);
  return path;
}

/* Loads text with overrides (NULL-terminated list); returns the status code. */
static inline int test_load(sph_case *c, const char *text, const char *const *set)
{
  int n = 0;
  while (set && set[n])
    n++;
  const char *path = test_write_file(text);
  int rc = sph_case_load(c, path, n, (char *const *)set);
  unlink(path);
  return rc;
}

/* The model of case c on an nx x ny lattice (NULL with the message set). */
static inline sph_model *test_model_alloc(const sph_case *c, int nx, int ny)
{
  sph_physics p;
  return sph_run_physics(c, &p) ? NULL : sph_model_alloc(&p, nx, ny);
}

#endif
