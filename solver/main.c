/* sphsolid: run one case at one resolution, or export a case for the FEM reference. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_case.h"
#include "sph_error.h"
#include "sph_file.h"
#include "sph_freefem.h"
#include "sph_exact.h"
#include "sph_output.h"
#include "sph_run.h"
#include "sph_version.h"

#ifdef _OPENMP
#include <omp.h>
#endif

static const char usage[] =
    "usage:\n"
    "  sphsolid run CASE.ini [options] -o OUT.csv   run one case at one resolution\n"
    "  sphsolid export-freefem CASE.ini [--set ...] -o OUT.idp   the case as a FreeFEM include\n"
    "  sphsolid check CASE.ini [--set ...]          validate a case file and print its parameters\n"
    "  sphsolid exact CASE.ini [--set ...] -o OUT.csv   the exact solution of a case with [exact]\n"
    "  sphsolid --version | --help\n"
    "\n"
    "run options:\n"
    "  --particles N        total particles, an nx x ny grid with equal spacing (default: the first of\n"
    "                       [sph] particles)\n"
    "  --kernel MODE        standard | corrected | corrected-fd        (= --set sph.kernel=MODE)\n"
    "  --hourglass MODE     off | force | penalty                      (= --set sph.hourglass=MODE)\n"
    "  --kh X, --cfl X, --end T, --dt DT   shortcuts for sph.kh, time.cfl, time.end, time.dt\n"
    "  --set SECTION.KEY=VALUE   override any case key (repeatable)\n"
    "  --vtk PREFIX         write PREFIX_NNNN.vtk particle snapshots at output times\n"
    "  --vtk-every K        only every K-th output time\n"
    "  --threads N          OpenMP threads (default: OMP_NUM_THREADS or all)\n"
    "  --quiet              no progress lines on stderr\n"
    "  -o OUT.csv           the time series (SPEC section 8); written as OUT.csv.tmp, renamed when done\n"
    "\n"
    "Exit status: 0 on success, 1 on bad input, 2 on a failed run (NaN, J <= 0), 3 on I/O errors.\n";

static int fail(int code)
{
  fprintf(stderr, "sphsolid: error: %s\n", sph_error_message());
  return code == SPH_EINVAL || code == SPH_ESING ? 1 : code == SPH_EIO ? 3 : 2;
}

/* sphsolid exact: u* and its energies on the output grid */
static int write_exact(const sph_case *c, const char *out, const char *cmdline)
{
  if (!c->exact_modes) {
    sph_error(SPH_EINVAL, "%s: exact needs a case with an [exact] section", c->path);
    return fail(SPH_EINVAL);
  }
  const int nout = (int)lround(c->t_end / c->dt_out) + 1, nq = 48;
  double *rows = malloc((size_t)nout * SPH_EXACT_NCOL * sizeof *rows), jr[2];
  sph_exact *e = sph_exact_alloc(c);
  int rc = !rows ? sph_error(SPH_ENOMEM, "out of memory") : !e ? SPH_EINVAL : sph_exact_series(e, c, nq, rows, jr);
  if (!rc)
    rc = sph_output_exact(out, c, rows, nout, jr, nq, cmdline);
  sph_exact_free(e);
  free(rows);
  return rc ? fail(rc) : 0;
}

/* the run's snapshot callback: ctx is the file prefix */
static int vtk_snapshot(void *ctx, int k, const sph_model *m, const double *y, double t)
{
  return sph_output_vtk(ctx, k, m, y, t);
}

int main(int argc, char **argv)
{
  if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
    fputs(usage, argc < 2 ? stderr : stdout);
    return argc < 2;
  }
  if (!strcmp(argv[1], "--version")) {
    printf("sphsolid %s\n", SPH_CODE_VERSION);
    return 0;
  }
  const char *cmd = argv[1];
  if (strcmp(cmd, "run") && strcmp(cmd, "export-freefem") && strcmp(cmd, "check") && strcmp(cmd, "exact")) {
    fprintf(stderr, "sphsolid: unknown command '%s'\n%s", cmd, usage);
    return 1;
  }
  const char *casefile = NULL, *out = NULL, *vtk = NULL;
  int particles = 0, vtk_every = 1, quiet = 0;
  char **set = calloc((size_t)argc, sizeof *set);
  char **owned = calloc((size_t)argc, sizeof *owned);
  int nset = 0;
  static const char *const shortcut[][2] = {{"--kernel", "sph.kernel"}, {"--hourglass", "sph.hourglass"},
                                            {"--kh", "sph.kh"},         {"--cfl", "time.cfl"},
                                            {"--end", "time.end"},      {"--dt", "time.dt"}};
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i];
    const int has = i + 1 < argc;
    int matched = 0;
    for (size_t s = 0; s < sizeof shortcut / sizeof shortcut[0]; s++)
      if (!strcmp(a, shortcut[s][0]) && has) {
        size_t len = strlen(shortcut[s][1]) + strlen(argv[i + 1]) + 2;
        owned[nset] = malloc(len);
        snprintf(owned[nset], len, "%s=%s", shortcut[s][1], argv[++i]);
        set[nset] = owned[nset];
        nset++;
        matched = 1;
      }
    if (matched)
      continue;
    if (!strcmp(a, "--set") && has)
      set[nset++] = argv[++i];
    else if (!strcmp(a, "-o") && has)
      out = argv[++i];
    else if (!strcmp(a, "--particles") && has)
      particles = atoi(argv[++i]);
    else if (!strcmp(a, "--vtk") && has)
      vtk = argv[++i];
    else if (!strcmp(a, "--vtk-every") && has)
      vtk_every = atoi(argv[++i]);
    else if (!strcmp(a, "--threads") && has) {
#ifdef _OPENMP
      omp_set_num_threads(atoi(argv[++i]));
#else
      i++;
#endif
    } else if (!strcmp(a, "--quiet"))
      quiet = 1;
    else if (a[0] == '-' || casefile) {
      fprintf(stderr, "sphsolid: unexpected argument '%s' (or its value is missing); see sphsolid --help\n", a);
      return 1;
    } else
      casefile = a;
  }
  if (!casefile) {
    fprintf(stderr, "sphsolid: %s needs a case file; see sphsolid --help\n", cmd);
    return 1;
  }
  sph_case c;
  int rc = sph_case_load(&c, casefile, nset, set);
  if (rc)
    return fail(rc);
  if (!strcmp(cmd, "check")) {
    sph_case_print(&c, stdout);
    return 0;
  }
  if (!out) {
    fprintf(stderr, "sphsolid: %s needs -o OUT\n", cmd);
    return 1;
  }
  if (!strcmp(cmd, "export-freefem")) {
    FILE *f = sph_file_open(out);
    if (!f)
      return fail(SPH_EIO);
    fprintf(f, "// generated from %s by sphsolid %s\n", casefile, SPH_CODE_VERSION);
    rc = sph_case_write_freefem(&c, f);
    int rc2 = sph_file_commit(f, out, rc == SPH_OK);
    return rc ? fail(rc) : rc2 ? fail(rc2) : 0;
  }
  char cmdline[4096] = "";
  for (int i = 0; i < argc; i++) {
    strncat(cmdline, argv[i], sizeof cmdline - strlen(cmdline) - 2);
    strncat(cmdline, " ", sizeof cmdline - strlen(cmdline) - 1);
  }
  if (!strcmp(cmd, "exact"))
    return write_exact(&c, out, cmdline);
  if (particles == 0)
    particles = c.particles[0];
  int nx, ny;
  rc = sph_case_grid(&c, particles, &nx, &ny);
  if (rc) {
    sph_error(rc, "--particles %d: %s", particles, sph_error_message());
    return fail(rc);
  }
  sph_run_opts o = {.progress = !quiet, .snapshot = vtk ? vtk_snapshot : NULL, .snapshot_ctx = (void *)vtk,
                    .snapshot_every = vtk_every};
  sph_series s;
  rc = sph_run(&c, nx, ny, &o, &s);
  if (rc) {
    sph_series_free(&s);
    return fail(rc);
  }
  rc = sph_output_series(out, &c, &s, cmdline);
  sph_series_free(&s);
  for (int i = 0; i < nset; i++)
    free(owned[i]);
  free(owned);
  free(set);
  return rc ? fail(rc) : 0;
}
