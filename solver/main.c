/* sphsolid: run one case at one resolution, or export a case for the FEM reference. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_case.h"
#include "sph_cli.h"
#include "sph_error.h"
#include "sph_file.h"
#include "sph_freefem.h"
#include "sph_exact.h"
#include "sph_fields.h"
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
    "  --fields FILE        the particle fields u, v, sigma at the case's [fields] grid, every [fields]\n"
    "                       every-th output time (the field comparison of the harness)\n"
    "  --threads N          OpenMP threads (default: OMP_NUM_THREADS or all)\n"
    "  --quiet              no progress lines on stderr\n"
    "  -o OUT.csv           the time series (SPEC section 8); written as OUT.csv.tmp, renamed when done\n"
    "\n"
    "Exit status: 0 on success, 1 on bad input, 2 on a failed run (NaN, J <= 0, a collapsing time step),\n"
    "3 on I/O errors, 4 when the run does not fit the machine (memory, number of steps).\n";

/* sphsolid exact: u* and its energies on the output grid */
static int write_exact(const sph_case *c, const char *out, const char *cmdline)
{
  if (!c->exact_modes)
    return sph_error(SPH_EINVAL, "%s: exact needs a case with an [exact] section", c->path);
  const int nout = (int)lround(c->t_end / c->dt_out) + 1, nq = 48;
  double *rows = malloc((size_t)nout * SPH_EXACT_NCOL * sizeof *rows), jr[2];
  sph_exact *e = sph_exact_alloc(c);
  int rc = !rows ? sph_error(SPH_ENOMEM, "out of memory") : !e ? SPH_EINVAL : sph_exact_series(e, c, nq, rows, jr);
  if (!rc)
    rc = sph_output_exact(out, c, rows, nout, jr, nq, cmdline);
  sph_exact_free(e);
  free(rows);
  return rc;
}

/* the run's snapshot callback: ctx is the file prefix */
static int vtk_snapshot(void *ctx, int k, const sph_model *m, const double *y, double t)
{
  return sph_output_vtk(ctx, k, m, y, t);
}

/* sphsolid's exit code of an error code (the usage text above) */
static int exit_code(int code)
{
  switch (code) {
  case SPH_OK:
    return 0;
  case SPH_EINVAL:
  case SPH_ESING:
  case SPH_EUSAGE:
    return 1;
  case SPH_EIO:
    return 3;
  case SPH_ERESOURCE:
    return 4;
  default:
    return 2;
  }
}

/* the command line, recorded in the run's metadata */
static void cli_line(int argc, char **argv, char *buf, size_t len)
{
  buf[0] = '\0';
  for (int i = 0; i < argc; i++) {
    strncat(buf, argv[i], len - strlen(buf) - 2);
    strncat(buf, " ", len - strlen(buf) - 1);
  }
}

/* check, export-freefem, exact or run of a loaded case */
static int cli_command(const sph_cli_args *a, const sph_case *c, const char *cmdline)
{
  if (!strcmp(a->cmd, "check")) { /* what run refuses at any resolution: the keys' combinations too */
    sph_physics p;
    const int rc = sph_run_physics(c, &p);
    if (rc)
      return rc;
    sph_case_print(c, stdout);
    return SPH_OK;
  }
  if (!a->out)
    return sph_error(SPH_EUSAGE, "%s needs -o OUT", a->cmd);
  int rc = sph_file_check(a->out); /* before the work: a long run is not lost at the end */
  if (rc)
    return rc;
  if (!strcmp(a->cmd, "export-freefem")) {
    FILE *f = sph_file_open(a->out);
    if (!f)
      return SPH_EIO;
    fprintf(f, "// generated from %s by sphsolid %s\n", a->casefile, SPH_CODE_VERSION);
    rc = sph_case_write_freefem(c, f);
    const int rc2 = sph_file_commit(f, a->out, rc == SPH_OK);
    return rc ? rc : rc2;
  }
  if (!strcmp(a->cmd, "exact"))
    return write_exact(c, a->out, cmdline);
  const long particles = a->particles ? a->particles : c->particles[0];
  int nx, ny;
  rc = sph_case_grid(c, (int)particles, &nx, &ny);
  if (rc)
    return sph_error(rc, "--particles %ld: %s", particles, sph_error_message());
  if (a->vtk) {
    char first[4096];
    if (snprintf(first, sizeof first, "%s_0000.vtk", a->vtk) >= (int)sizeof first)
      return sph_error(SPH_EIO, "--vtk %s: prefix too long", a->vtk);
    if ((rc = sph_file_check(first)))
      return rc;
  }
  if (a->fields) {
    if (!c->fields_nx)
      return sph_error(SPH_EINVAL, "--fields %s: %s has no [fields] grid (set [fields] nx and ny, both >= 2)",
                       a->fields, c->path);
    if (!strcmp(a->fields, a->out))
      return sph_error(SPH_EUSAGE, "--fields %s: the same file as -o", a->fields);
    if ((rc = sph_file_check(a->fields)))
      return rc;
  }
  if ((rc = sph_run_check(c, nx, ny)))
    return rc;
#ifdef _OPENMP
  if (a->threads)
    omp_set_num_threads((int)a->threads);
#endif
  sph_run_opts o = {.progress = !a->quiet, .snapshot = a->vtk ? vtk_snapshot : NULL, .snapshot_ctx = (void *)a->vtk,
                    .snapshot_every = (int)a->vtk_every};
  sph_fields *fields = NULL;
  if (a->fields && (rc = sph_fields_alloc(c, nx, ny, a->fields, cmdline, &fields)))
    return rc;
  o.fields = fields ? sph_fields_snapshot : NULL;
  o.fields_ctx = fields;
  sph_series s;
  rc = sph_run(c, nx, ny, &o, &s);
  if (!rc)
    rc = sph_output_series(a->out, c, &s, cmdline);
  const int rc_fields = sph_fields_close(fields, rc == SPH_OK); /* both files or neither */
  if (!rc && rc_fields) {
    sph_file_remove(a->out);
    rc = rc_fields;
  }
  sph_series_free(&s);
  return rc;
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
  sph_cli_args a = {.cmd = argv[1], .vtk_every = 1};
  int rc = SPH_OK;
  if (strcmp(a.cmd, "run") && strcmp(a.cmd, "export-freefem") && strcmp(a.cmd, "check") && strcmp(a.cmd, "exact"))
    rc = sph_error(SPH_EUSAGE, "unknown command '%s'; see sphsolid --help", a.cmd);
  if (!rc)
    rc = sph_cli_parse(argc, argv, &a);
  sph_case *c = rc ? NULL : malloc(sizeof *c); /* about 40 kB: not on the stack */
  if (!rc)
    rc = c ? sph_case_load(c, a.casefile, a.nset, a.set) : sph_error(SPH_ENOMEM, "out of memory");
  if (!rc) {
    char cmdline[4096];
    cli_line(argc, argv, cmdline, sizeof cmdline);
    rc = cli_command(&a, c, cmdline);
  }
  if (rc)
    fprintf(stderr, "sphsolid: error: %s\n", sph_error_message());
  sph_case_free(c);
  sph_cli_free(&a);
  return exit_code(rc);
}
