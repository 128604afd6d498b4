/* Replays fuzzer inputs (the seeds and every crash ever found, fuzz/regress/<target>/) through a
 * fuzz target without libFuzzer: the regression test of the inputs that once failed. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int main(int argc, char **argv)
{
  int n = 0;
  for (int i = 1; i < argc; i++) {
    FILE *f = fopen(argv[i], "rb");
    if (!f) {
      fprintf(stderr, "fuzz-regress: cannot read %s\n", argv[i]);
      return 3;
    }
    static uint8_t buf[1 << 20];
    const size_t len = fread(buf, 1, sizeof buf, f);
    fclose(f);
    LLVMFuzzerTestOneInput(buf, len);
    n++;
  }
  printf("fuzz-regress: %d inputs replayed\n", n);
  return n ? 0 : 1;
}
