/* sph_bench: particle-steps per second of the SPH right-hand side on a case, per resolution, operator
 * path (the lattice path and the general CSR path side by side) and thread count, with the time split
 * by phase; with --repeat N each configuration N times, interleaved, the best and the median; with --ratio
 * the case as given (without the --set settings) in the same rounds, and each configuration as a fraction
 * of it. Prints figures; never fails on speed. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "sph_case.h"
#include "sph_error.h"
#include "sph_material.h"
#include "sph_parallel.h"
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

/* an integer of the command line, read in full, within [lo, hi] */
static int bench_integer(const char *what, const char *text, double lo, double hi, int *out)
{
  double x;
  if (bench_number(what, text, lo, hi, &x))
    return 1;
  if (x != floor(x)) {
    fprintf(stderr, "sph_bench: %s '%s': expected an integer\n", what, text);
    return 1;
  }
  *out = (int)x;
  return 0;
}

enum { BENCH_REPEAT_MAX = 20 };

/* One configuration of a resolution (operator path, thread count) over its repetitions: each one's
 * particle-steps/s, the best one's timers and path, and the best sum of the --processes runs. */
typedef struct {
  int op, threads, runs;
  int given; /* the case as given (--ratio), beside the configuration before it */
  long steps;
  double rate[BENCH_REPEAT_MAX];
  sph_timers best; /* the timers of the fastest repetition */
  double best_rate, bytes; /* bytes: the run's memory estimate (sph_run_bytes) */
  const char *path;
  int procs_runs;
  double procs_sum, procs_lo, procs_hi; /* the repetition with the largest sum */
} bench_config;

/* the median of the n rates (sorted in place) */
static double bench_median(double *rate, int n)
{
  gsl_sort(rate, 1, (size_t)n);
  return gsl_stats_median_from_sorted_data(rate, 1, (size_t)n);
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
                    "                 [--threads 1|all|both] [--processes N] [--repeat N] [--ratio]\n"
                    "                 [--set section.key=value ...]\n"
                    "Runs each resolution for about PS particle-steps (default 2e7, at least 20 steps) with\n"
                    "each operator path (default both: sph.operator = auto, then general) and thread count\n"
                    "(default both: one, then all), and prints particle-steps/s and the phase split; with\n"
                    "--processes N (2-64) also N one-thread runs in N processes at once, their sum; with\n"
                    "--repeat N (1-20) each configuration N times, interleaved: the best run and the median;\n"
                    "with --ratio also the case as given (no --set settings) in the same rounds, and each\n"
                    "configuration's particle-steps/s as a fraction of its (per round, and their median).\n");
    return 1;
  }
  int res[16], nres = 0;
  double budget = 2e7;
  char *set[32];
  int nset = 0, op_lo = 0, op_hi = 1, thr_one = 1, thr_all = 1, procs = 1, repeat = 1, ratio = 0;
  for (int i = 2; i < argc; i++) {
    if (!strcmp(argv[i], "--set") && i + 1 < argc) {
      if (nset == 30) {
        fprintf(stderr, "sph_bench: more than 30 --set settings\n");
        return 1;
      }
      set[nset++] = argv[++i];
    } else if (!strcmp(argv[i], "--budget") && i + 1 < argc) {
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
      if (bench_integer("--processes", argv[++i], 2, 64, &procs))
        return 1;
    } else if (!strcmp(argv[i], "--repeat") && i + 1 < argc) {
      if (bench_integer("--repeat", argv[++i], 1, BENCH_REPEAT_MAX, &repeat))
        return 1;
    } else if (!strcmp(argv[i], "--ratio")) {
      ratio = 1;
    } else if (nres < 16 && argv[i][0] != '-') {
      if (bench_integer("particle count", argv[i], 4, 1e9, &res[nres]))
        return 1;
      nres++;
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
  sph_case c, given; /* given: the case without the settings (--ratio) */
  if (sph_case_load(&c, argv[1], nset, set) || (ratio && sph_case_load(&given, argv[1], 0, NULL))) {
    fprintf(stderr, "sph_bench: %s\n", sph_error_message());
    return 1;
  }
  int maxt = 1;
#ifdef _OPENMP
  maxt = omp_get_max_threads();
#endif
  printf("# sph_bench %s, case %s, kernel %s, kernel_function %s, hourglass %s, deformation %s\n", SPH_CODE_VERSION, c.name,
         c.kernel_str, c.kernel_function, c.hourglass_str, c.deformation_str);
  if (nset) { /* the case's settings as given, so that the figures can be made again */
    printf("# settings:");
    for (int k = 0; k < nset; k++)
      printf(" --set %s", set[k]);
    printf("\n");
  }
  printf("%9s %-8s %7s %7s %9s %12s %14s %6s %6s %6s %6s %6s %8s %4s %12s\n", "particles", "path", "threads", "steps",
         "wall_s", "p-steps/s", "p-steps/s/core", "F%", "sigma%", "force%", "hg%", "upd%", "B/p_est", "runs", "median");
  for (int r = 0; r < nres; r++) {
    int nx, ny;
    if (sph_case_grid(&c, res[r], &nx, &ny) || sph_run_check(&c, nx, ny)) {
      fprintf(stderr, "sph_bench: %s\n", sph_error_message());
      return 1;
    }
    const int threads[2] = {thr_one ? 1 : maxt, thr_all ? maxt : 1};
    bench_config cfg[8];
    int ncfg = 0;
    for (int op = op_lo; op <= op_hi; op++)
      for (int ti = 0; ti < 2; ti++)
        for (int gi = 0; gi <= ratio && (ti == 0 || threads[1] != threads[0]); gi++)
          cfg[ncfg++] = (bench_config){.op = op, .threads = threads[ti], .given = gi};
    /* the repetitions interleaved (every configuration once, then again), so that a disturbance of the
     * machine falls on all of them alike */
    for (int rep = 0; rep < repeat; rep++)
      for (int k = 0; k < ncfg; k++) {
        bench_config *g = &cfg[k];
#ifdef _OPENMP
        omp_set_num_threads(g->threads);
#endif
        /* a short run of about budget particle-steps from the case's initial state */
        sph_case cc = g->given ? given : c;
        cc.operator_general = g->op;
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
        const double rate = (double)res[r] * (double)s.steps / tm->step;
        const int all = tm->rhs_calls > 0;
        g->path = all && tm->lattice_calls == tm->rhs_calls       ? "lattice"
                  : all && tm->hg_stencil_calls == tm->rhs_calls ? "hg-lat"
                                                                 : "general";
        g->steps = s.steps;
        g->bytes = sph_run_bytes(&cc, nx, ny);
        g->rate[g->runs++] = rate;
        if (rate > g->best_rate)
          g->best_rate = rate, g->best = *tm;
        sph_series_free(&s);
        if (procs > 1 && g->threads == 1 && !g->given) { /* the same run in procs processes at once */
          double sum, lo, hi;
          if (bench_processes(procs, &cc, nx, ny, res[r], &sum, &lo, &hi))
            return 2;
          g->procs_runs++;
          if (sum > g->procs_sum)
            g->procs_sum = sum, g->procs_lo = lo, g->procs_hi = hi;
        }
      }
    for (int k = 0; k < ncfg; k++) {
      bench_config *g = &cfg[k];
      if (g->given)
        continue;
      double part[BENCH_REPEAT_MAX]; /* --ratio: this configuration's rate over the case's, round by round */
      for (int i = 0; ratio && i < g->runs; i++)
        part[i] = g->rate[i] / g[1].rate[i];
      const sph_timers *tm = &g->best;
      const double rhs = tm->F + tm->stress + tm->force + tm->hourglass, upd = tm->step - rhs;
      const double best = g->best_rate, median = bench_median(g->rate, g->runs);
      const int t = g->threads;
      printf("%9d %-8s %7d %7ld %9.3f %12.4g %14.4g %6.1f %6.1f %6.1f %6.1f %6.1f %8.0f %4d %12.4g\n", res[r], g->path, t,
             g->steps, tm->step, best, best / t, 100 * tm->F / tm->step, 100 * tm->stress / tm->step,
             100 * tm->force / tm->step, 100 * tm->hourglass / tm->step, 100 * upd / tm->step,
             g->bytes / res[r], g->runs, median);
      if (g->procs_runs)
        printf("%9d %-8s %5dx1 %7ld %9s %12.4g %14.4g  (each %.4g-%.4g; one alone above: %.4g; best of %d)\n", res[r],
               g->path, procs, g->steps, "-", g->procs_sum, g->procs_sum / procs, g->procs_lo, g->procs_hi, best,
               g->procs_runs);
      if (ratio) {
        const bench_config *h = &g[1];
        double given_rate[BENCH_REPEAT_MAX];
        memcpy(given_rate, h->rate, (size_t)h->runs * sizeof *given_rate);
        printf("# %d, %d thread%s: %s at 1/%.2f of the case as given, fastest over fastest (%s %.4g, median "
               "%.4g); by round:", res[r], t, t > 1 ? "s" : "", g->path, h->best_rate / best, h->path, h->best_rate,
               bench_median(given_rate, h->runs));
        for (int i = 0; i < g->runs; i++)
          printf(" 1/%.2f", 1.0 / part[i]);
        printf(", median 1/%.2f\n", 1.0 / bench_median(part, g->runs));
      }
      fflush(stdout);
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
         "# F%%: deformation gradient (rate form: current kernels, L, and the internal force of the right-hand\n"
         "# sides that build the kernels, row by row behind them; lattice path: F and the stress fused per\n"
         "# lattice row, sigma%% then 0); force%%: internal force and the hourglass force's gather\n"
         "# (hg-lat: the internal force only); hg%%: the hourglass pair pass (Ganzenmueller scalars or\n"
         "# penalty; hg-lat: the scalars and the force by the stencil);\n"
         "# upd%%: the integrator's vector updates; B/p_est: the run's memory estimate per particle, the\n"
         "# figure sphsolid checks against the machine's memory before allocating.\n"
         "# threads Nx1 (--processes N): N one-thread runs in N processes started together, p-steps/s their sum.\n"
         "# threads N below %d particles (SPH_OMP_MIN): the particle loops stay on one thread, so that line is\n"
         "# the one-thread run again, and the two differ by the machine's noise only.\n"
         "# runs (--repeat N): each configuration's repetitions, interleaved with the others'; p-steps/s, wall_s\n"
         "# and the phases are the fastest run's (on a shared machine the least disturbed), median the median.\n"
         "# --ratio: each configuration's run followed by the case as given (no --set settings, the same path\n"
         "# and threads) in every round; their fastest runs' ratio, and the median of the rounds' ratios.\n",
         SPH_OMP_MIN);
  return 0;
}
