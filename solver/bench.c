/* sph_bench: particle-steps per second of the SPH right-hand side on a case, per resolution, operator
 * path (the lattice path and the general CSR path side by side) and thread count, with the time split
 * by phase. Prints figures; never fails on speed. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sph_case.h"
#include "sph_error.h"
#include "sph_material.h"
#include "sph_run.h"
#include "sph_version.h"

#ifdef _OPENMP
#include <omp.h>
#endif

/* a number of the command line, read in full: finite, within [lo, hi] */
static int bench_number(const char *what, const char *text, double lo, double hi, double *out)
{
  char *end;
  errno = 0;
  const double x = strtod(text, &end);
  if (end == text || *end || errno == ERANGE || !isfinite(x) || x < lo || x > hi) {
    fprintf(stderr, "sph_bench: %s '%s': expected a number in [%g, %g]\n", what, text, lo, hi);
    return 1;
  }
  *out = x;
  return 0;
}

/* np copies of the run cc at once, one thread each, in child processes started together: the sum of their
 * particle-steps/s (what the machine's cores give to independent work, against the threads of one run).
 * 0, or 2 with the message on stderr. */
static int bench_processes(int np, const sph_case *cc, int nx, int ny, int particles, double *sum, double *lo,
                           double *hi)
{
  int fd[2];
  if (pipe(fd)) {
    fprintf(stderr, "sph_bench: --processes: pipe: %s\n", strerror(errno));
    return 2;
  }
  fflush(stdout);
  int started = 0, rc = 0;
  for (; started < np; started++) {
    const pid_t pid = fork();
    if (pid < 0) {
      fprintf(stderr, "sph_bench: --processes: fork: %s\n", strerror(errno));
      rc = 2;
      break;
    }
    if (pid == 0) { /* the child: one run on one thread, its rate down the pipe */
      close(fd[0]);
#ifdef _OPENMP
      omp_set_num_threads(1);
#endif
      sph_series s;
      const sph_run_opts o = {0};
      if (sph_run(cc, nx, ny, &o, &s)) {
        fprintf(stderr, "sph_bench: %s\n", sph_error_message());
        _exit(2);
      }
      const double rate = (double)particles * (double)s.steps / s.timers.step;
      _exit(write(fd[1], &rate, sizeof rate) == (ssize_t)sizeof rate ? 0 : 3);
    }
  }
  close(fd[1]);
  *sum = 0, *lo = HUGE_VAL, *hi = 0;
  double rate;
  int got = 0;
  while (read(fd[0], &rate, sizeof rate) == (ssize_t)sizeof rate) {
    *sum += rate, *lo = fmin(*lo, rate), *hi = fmax(*hi, rate);
    got++;
  }
  close(fd[0]);
  for (int k = 0; k < started; k++) {
    int st;
    if (wait(&st) < 0 || !WIFEXITED(st) || WEXITSTATUS(st))
      rc = 2;
  }
  if (!rc && got != np) {
    fprintf(stderr, "sph_bench: --processes: %d of %d runs reported\n", got, np);
    rc = 2;
  }
  return rc;
}

int main(int argc, char **argv)
{
  if (argc < 2 || argv[1][0] == '-') {
    fprintf(stderr, "usage: sph_bench CASE.ini [PARTICLES ...] [--budget PS] [--operator auto|general|both]\n"
                    "                 [--threads 1|all|both] [--processes N] [--set section.key=value ...]\n"
                    "Runs each resolution for about PS particle-steps (default 2e7, at least 20 steps) with\n"
                    "each operator path (default both: sph.operator = auto, then general) and thread count\n"
                    "(default both: one, then all), and prints particle-steps/s and the phase split; with\n"
                    "--processes N (2-64) also N one-thread runs in N processes at once, their sum.\n");
    return 1;
  }
  int res[16], nres = 0;
  double budget = 2e7;
  char *set[32];
  int nset = 0, op_lo = 0, op_hi = 1, thr_one = 1, thr_all = 1, procs = 1;
  for (int i = 2; i < argc; i++) {
    double x;
    if (!strcmp(argv[i], "--set") && i + 1 < argc && nset < 30)
      set[nset++] = argv[++i];
    else if (!strcmp(argv[i], "--budget") && i + 1 < argc) {
      if (bench_number("--budget", argv[++i], 1, 1e15, &budget))
        return 1;
    } else if (!strcmp(argv[i], "--operator") && i + 1 < argc) {
      const char *o = argv[++i];
      if (strcmp(o, "auto") && strcmp(o, "general") && strcmp(o, "both")) {
        fprintf(stderr, "sph_bench: --operator '%s': expected auto, general or both\n", o);
        return 1;
      }
      op_lo = !strcmp(o, "general");
      op_hi = strcmp(o, "auto") != 0;
    } else if (!strcmp(argv[i], "--threads") && i + 1 < argc) {
      const char *o = argv[++i];
      if (strcmp(o, "1") && strcmp(o, "all") && strcmp(o, "both")) {
        fprintf(stderr, "sph_bench: --threads '%s': expected 1, all or both\n", o);
        return 1;
      }
      thr_one = strcmp(o, "all") != 0;
      thr_all = strcmp(o, "1") != 0;
    } else if (!strcmp(argv[i], "--processes") && i + 1 < argc) {
      if (bench_number("--processes", argv[++i], 2, 64, &x) || x != floor(x))
        return 1;
      procs = (int)x;
    } else if (nres < 16 && argv[i][0] != '-') {
      if (bench_number("particle count", argv[i], 4, 1e9, &x) || x != floor(x))
        return 1;
      res[nres++] = (int)x;
    } else {
      fprintf(stderr, "sph_bench: unexpected argument '%s'\n", argv[i]);
      return 1;
    }
  }
  if (!nres) {
    const int d[4] = {441, 1681, 6561, 25921};
    memcpy(res, d, sizeof d);
    nres = 4;
  }
  sph_case c;
  if (sph_case_load(&c, argv[1], nset, set)) {
    fprintf(stderr, "sph_bench: %s\n", sph_error_message());
    return 1;
  }
  int maxt = 1;
#ifdef _OPENMP
  maxt = omp_get_max_threads();
#endif
  printf("# sph_bench %s, case %s, kernel %s, kernel_function %s, hourglass %s, deformation %s\n", SPH_CODE_VERSION, c.name,
         c.kernel_str, c.kernel_function, c.hourglass_str, c.deformation_str);
  printf("%9s %-8s %7s %7s %9s %12s %14s %6s %6s %6s %6s %6s %8s\n", "particles", "path", "threads", "steps", "wall_s",
         "p-steps/s", "p-steps/s/core", "F%", "sigma%", "force%", "hg%", "upd%", "B/p_est");
  for (int r = 0; r < nres; r++) {
    int nx, ny;
    if (sph_case_grid(&c, res[r], &nx, &ny) || sph_run_check(&c, nx, ny)) {
      fprintf(stderr, "sph_bench: %s\n", sph_error_message());
      return 1;
    }
    const int threads[2] = {thr_one ? 1 : maxt, thr_all ? maxt : 1};
    for (int op = op_lo; op <= op_hi; op++)
      for (int ti = 0; ti < 2; ti++) {
        const int t = threads[ti];
        if (ti == 1 && threads[1] == threads[0])
          break;
#ifdef _OPENMP
        omp_set_num_threads(t);
#endif
        /* a short run of about budget particle-steps from the case's initial state */
        sph_case cc = c;
        cc.operator_general = op;
        /* the CFL step at rest, dt = CFL h / c (SPEC section 4), only to size the run */
        const sph_material mat = {&sph_material_neohooke, c.mu, c.k, c.eta};
        const double dt = c.cfl * c.kh * c.W / (nx - 1) / sph_material_wave_speed(&mat, c.rho0);
        long steps = (long)(budget / res[r]);
        if (steps < 20)
          steps = 20;
        cc.t_end = steps * dt;
        cc.dt_out = cc.t_end;
        sph_series s;
        const sph_run_opts o = {0};
        if (sph_run(&cc, nx, ny, &o, &s)) {
          fprintf(stderr, "sph_bench: %s\n", sph_error_message());
          return 2;
        }
        const sph_timers *tm = &s.timers;
        const double rhs = tm->F + tm->stress + tm->force + tm->hourglass, upd = tm->step - rhs;
        const double rate = (double)res[r] * (double)s.steps / tm->step;
        const int all = tm->rhs_calls > 0;
        const char *path = all && tm->lattice_calls == tm->rhs_calls       ? "lattice"
                           : all && tm->hg_stencil_calls == tm->rhs_calls ? "hg-lat"
                                                                          : "general";
        printf("%9d %-8s %7d %7ld %9.3f %12.4g %14.4g %6.1f %6.1f %6.1f %6.1f %6.1f %8.0f\n", res[r], path, t, s.steps,
               tm->step, rate, rate / t, 100 * tm->F / tm->step, 100 * tm->stress / tm->step,
               100 * tm->force / tm->step, 100 * tm->hourglass / tm->step, 100 * upd / tm->step,
               sph_run_bytes(&cc, nx, ny) / res[r]);
        fflush(stdout);
        sph_series_free(&s);
        if (procs > 1 && ti == 0 && t == 1) { /* the same run in procs processes at once */
          double sum, lo, hi;
          if (bench_processes(procs, &cc, nx, ny, res[r], &sum, &lo, &hi))
            return 2;
          printf("%9d %-8s %5dx1 %7ld %9s %12.4g %14.4g  (each %.4g-%.4g; one alone above: %.4g)\n", res[r], path, procs,
                 s.steps, "-", sum, sum / procs, lo, hi, rate);
          fflush(stdout);
        }
      }
  }
  struct rusage ru;
  if (!getrusage(RUSAGE_SELF, &ru))
    printf("# peak resident memory of the process: %.1f MiB (the largest run's), %.0f bytes per particle of the largest\n",
           ru.ru_maxrss / 1024.0, ru.ru_maxrss * 1024.0 / res[nres - 1]);
  printf("# p-steps/s = particles x RK3 steps / wall seconds in the integrator (3 right-hand sides a step);\n"
         "# path: lattice = the referential form's stencil path (sph.operator = auto where it applies),\n"
         "# hg-lat = the rate and updated forms with the hourglass force by the same stencil,\n"
         "# general = the CSR rows everywhere; they give the same numbers.\n"
         "# F%%: deformation gradient (rate form: current kernels, L; lattice path: F and the stress fused\n"
         "# per lattice row, sigma%% then 0); force%%: internal force and the hourglass force's gather\n"
         "# (hg-lat: the internal force only); hg%%: the hourglass pair pass (Ganzenmueller scalars or\n"
         "# penalty; hg-lat: the scalars and the force by the stencil);\n"
         "# upd%%: the integrator's vector updates; B/p_est: the run's memory estimate per particle, the\n"
         "# figure sphsolid checks against the machine's memory before allocating.\n"
         "# threads Nx1 (--processes N): N one-thread runs in N processes started together, p-steps/s their sum.\n");
  return 0;
}
