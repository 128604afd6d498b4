/* c2c: the cost of reading cache lines another core has just written (README, "Benchmark": the two-thread loss).
 * Thread 0 writes one double in each of NL lines, a barrier, thread 1 reads them and times it; then the
 * same with thread 1 writing them itself. Build and run: gcc -O2 -fopenmp -o c2c tools/c2c.c && ./c2c 256 */
#include <omp.h>
#include <stdio.h>
#include <errno.h>
#include <stdlib.h>
int main(int argc, char **argv)
{
  char *end = NULL;
  errno = 0;
  const long nl = argc > 1 ? strtol(argv[1], &end, 10) : 64;
  if (argc > 1 && (errno || *end || nl < 1 || nl > 1 << 20)) {
    fprintf(stderr, "c2c: lines '%s': expected a whole number 1..%d\n", argv[1], 1 << 20);
    return 1;
  }
  const int NL = (int)nl, R = 200000;
  double *buf = aligned_alloc(64, (size_t)NL * 64);
  if (!buf) {
    fprintf(stderr, "c2c: out of memory\n");
    return 1;
  }
  double t_remote = 0, t_local = 0, sink = 0;
#pragma omp parallel num_threads(2) reduction(+ : sink)
  {
    const int me = omp_get_thread_num();
    for (int mode = 0; mode < 2; mode++) {
      double acc = 0;
      for (int r = 0; r < R; r++) {
        if ((mode == 0 && me == 0) || (mode == 1 && me == 1))
          for (int i = 0; i < NL; i++) buf[8 * i] = r + i;
#pragma omp barrier
        double t0 = omp_get_wtime();
        if (me == 1) {
          double s = 0;
          for (int i = 0; i < NL; i++) s += buf[8 * i];
          sink += s;
        }
        double t1 = omp_get_wtime();
        if (me == 1) acc += t1 - t0;
#pragma omp barrier
      }
      if (me == 1) { if (mode == 0) t_remote = acc; else t_local = acc; }
    }
  }
  printf("%d lines: read after the other core wrote them %.1f ns/line, after this core wrote them %.1f ns/line (%g)\n", NL,
         1e9 * t_remote / R / NL, 1e9 * t_local / R / NL, sink > 0 ? 1.0 : 0.0);
  free(buf);
  return 0;
}
