/* libFuzzer target: sphsolid's command line. The input's lines are the arguments after the command
 * (its first line); they are parsed, the committed swing case is loaded with the overrides they
 * give, and a run's guards are checked (nothing runs: a run takes seconds). The case file named
 * in the input is replaced by that case, so that no input makes the target read a device. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_case.h"
#include "sph_cli.h"
#include "sph_error.h"
#include "sph_run.h"

#define MAX_ARGS 64

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  char *text = malloc(size + 1), *argv[MAX_ARGS + 1] = {"sphsolid"};
  if (!text)
    return 0;
  memcpy(text, data, size);
  text[size] = '\0';
  int argc = 1;
  for (char *p = text, *q; argc < MAX_ARGS && p; p = q) {
    q = strchr(p, '\n');
    if (q)
      *q++ = '\0';
    argv[argc++] = p;
  }
  argv[argc] = NULL;
  sph_cli_args a = {.cmd = argc > 1 ? argv[1] : "run", .vtk_every = 1};
  int rc = sph_cli_parse(argc, argv, &a);
  if (!rc) {
    sph_case *c = malloc(sizeof *c);
    rc = c ? sph_case_load(c, SPH_FUZZ_CASE, a.nset, a.set) : SPH_ENOMEM;
    int nx, ny;
    if (!rc && !sph_case_grid(c, a.particles ? (int)a.particles : c->particles[0], &nx, &ny))
      rc = sph_run_check(c, nx, ny);
    free(c);
  }
  if (rc && !*sph_error_message())
    abort(); /* every error names its cause */
  sph_cli_free(&a);
  free(text);
  return 0;
}
