#include "sph_cli.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_error.h"

/* A whole number of an option, checked in full: digits only, no overflow, within [lo, hi]. */
static int parse_count(const char *opt, const char *text, long lo, long hi, long *out)
{
  char *end;
  errno = 0;
  const long x = strtol(text, &end, 10);
  if (end == text || *end || errno == ERANGE || x < lo || x > hi || !isdigit((unsigned char)text[0]))
    return sph_error(SPH_EINVAL, "%s %s: expected a whole number in [%ld, %ld]", opt, text, lo, hi);
  *out = x;
  return SPH_OK;
}

void sph_cli_free(sph_cli_args *a)
{
  for (int i = 0; a->owned && i < a->nset; i++)
    free(a->owned[i]);
  free(a->owned);
  free(a->set);
}

int sph_cli_parse(int argc, char **argv, sph_cli_args *a)
{
  static const char *const shortcut[][2] = {{"--kernel", "sph.kernel"}, {"--hourglass", "sph.hourglass"},
                                            {"--kh", "sph.kh"},         {"--cfl", "time.cfl"},
                                            {"--end", "time.end"},      {"--dt", "time.dt"}};
  a->set = calloc((size_t)argc, sizeof *a->set);
  a->owned = calloc((size_t)argc, sizeof *a->owned);
  if (!a->set || !a->owned)
    return sph_error(SPH_ENOMEM, "out of memory");
  for (int i = 2; i < argc; i++) {
    const char *opt = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
    size_t s = 0;
    while (s < sizeof shortcut / sizeof shortcut[0] && strcmp(opt, shortcut[s][0]))
      s++;
    int rc = SPH_OK;
    if (s < sizeof shortcut / sizeof shortcut[0] && val) {
      const size_t len = strlen(shortcut[s][1]) + strlen(val) + 2;
      if (!(a->owned[a->nset] = malloc(len)))
        return sph_error(SPH_ENOMEM, "out of memory");
      snprintf(a->owned[a->nset], len, "%s=%s", shortcut[s][1], val);
      a->set[a->nset] = a->owned[a->nset];
      a->nset++;
    } else if (!strcmp(opt, "--set") && val)
      a->set[a->nset++] = (char *)val;
    else if (!strcmp(opt, "-o") && val)
      a->out = val;
    else if (!strcmp(opt, "--particles") && val)
      rc = parse_count(opt, val, 4, INT_MAX, &a->particles);
    else if (!strcmp(opt, "--vtk") && val)
      a->vtk = val;
    else if (!strcmp(opt, "--fields") && val)
      a->fields = val;
    else if (!strcmp(opt, "--vtk-every") && val)
      rc = parse_count(opt, val, 1, INT_MAX, &a->vtk_every);
    else if (!strcmp(opt, "--threads") && val)
      rc = parse_count(opt, val, 1, 4096, &a->threads);
    else if (!strcmp(opt, "--quiet")) {
      a->quiet = 1;
      continue;
    } else if (opt[0] == '-' || a->casefile)
      return sph_error(SPH_EUSAGE, "unexpected argument '%s' (or its value is missing); see sphsolid --help", opt);
    else {
      a->casefile = opt;
      continue;
    }
    if (rc)
      return rc;
    i++; /* the option's value */
  }
  if (!a->casefile)
    return sph_error(SPH_EUSAGE, "%s needs a case file; see sphsolid --help", a->cmd);
  return SPH_OK;
}

