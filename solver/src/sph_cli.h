/* sphsolid's command line: the options after the command, every number checked in full
 * (no atoi: digits only, no overflow, in range). I/O edge: nothing here runs or reads a file. */
#ifndef SPH_CLI_H
#define SPH_CLI_H

typedef struct {
  const char *cmd, *casefile, *out, *vtk, *fields; /* fields: the field file of run --fields */
  long particles, vtk_every, threads; /* 0: not given (vtk_every: 1) */
  int quiet, nset;
  char **set, **owned; /* the --set overrides; owned: the ones built from shortcuts */
} sph_cli_args;

/* argv[2..] into a (a->cmd = argv[1] set by the caller); SPH_EUSAGE or SPH_EINVAL with the message
 * naming the option. Free with sph_cli_free whatever it returns. */
int sph_cli_parse(int argc, char **argv, sph_cli_args *a);
void sph_cli_free(sph_cli_args *a);

#endif
