#include "val_cli.h"

#include <ctype.h>
#include <errno.h>

#include "sph_error.h"
#include "sph_file.h"

#include <stdlib.h>
#include <string.h>

int val_cli_count(const char *s, long *n)
{
    char *end;
    long x;
    if (!s || !isdigit((unsigned char)s[0]))
        return -1;
    errno = 0;
    x = strtol(s, &end, 10);
    if (*end || errno == ERANGE || x <= 0)
        return -1;
    *n = x;
    return 0;
}

int val_cli_options(int argc, char **argv, const char *prog, const val_cli_opt *opts, int nopts, long *particles,
                    void (*usage)(FILE *))
{
    int i, k;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            usage(stdout);
            exit(0);
        }
        if (i + 1 >= argc) {
            fprintf(stderr, "%s: %s needs a value\n", prog, a);
            return 0;
        }
        if (strcmp(a, "--particles") == 0) {
            if (val_cli_count(argv[++i], particles)) {
                fprintf(stderr, "%s: --particles %s: not a positive integer\n", prog, argv[i]);
                return 0;
            }
            continue;
        }
        for (k = 0; k < nopts && strcmp(a, opts[k].name) != 0; k++)
            ;
        if (k == nopts) {
            fprintf(stderr, "%s: unknown option %s\n", prog, a);
            return 0;
        }
        *opts[k].dst = argv[++i];
    }
    return 1;
}

static void val_cli_error_file(const char *out, const char *msg)
{
    char path[4096];
    FILE *f;
    if (!out || snprintf(path, sizeof path, "%s.error", out) >= (int)sizeof path)
        return;
    if (!msg) {
        sph_file_remove(path);
        return;
    }
    sph_file_remove(out);
    f = sph_file_open(path);
    if (f) {
        fprintf(f, "%s\n", msg);
        sph_file_commit(f, path, 1);
    }
}

int val_cli_commit(FILE *f, const char *out, int rc)
{
    int rc2 = sph_file_commit(f, out, rc == SPH_OK);
    return rc ? rc : rc2;
}

int val_cli_finish(const char *prog, const char *out, int rc)
{
    val_cli_error_file(out, rc ? sph_error_message() : NULL);
    if (!rc)
        return 0;
    fprintf(stderr, "%s: error (%s): %s\n", prog, sph_error_name(rc), sph_error_message());
    return 2;
}
