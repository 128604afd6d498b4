#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_cli.h"
#include "sph_variant.h"
#include "sph_version.h"

typedef struct {
    const char *case_path, *run, *gold, *kernel, *deformation, *force, *out;
    long particles;
} sph_variant_cli;

static void sph_variant_usage(FILE *f)
{
    fputs("usage: sph_variant --case CASE.ini --run RUN.csv --gold GOLD.csv --particles N --kernel K\n"
          "                   --deformation D --force F -o ROWS.csv\n"
          "Measures one formulation variant against the gold reference (e_u, e_sigma, drift, balance, hg,\n"
          "wall time) and writes its row. A run that broke down (RUN.csv.broken from sph-run, no RUN.csv)\n"
          "gives a row that says when and why: a result, exit 0. Exit 2: an input error (ROWS.csv.error).\n", f);
}

static int sph_variant_cli_parse(int argc, char **argv, sph_variant_cli *o)
{
    memset(o, 0, sizeof *o);
    {
        const sph_cli_opt opts[] = {{"--case", &o->case_path}, {"--run", &o->run},     {"--gold", &o->gold},
                                    {"--kernel", &o->kernel},  {"--deformation", &o->deformation},
                                    {"--force", &o->force},    {"-o", &o->out}};
        if (!sph_cli_options(argc, argv, "sph_variant", opts, (int)(sizeof opts / sizeof opts[0]), &o->particles,
                             sph_variant_usage))
            return 0;
    }
    if (!o->case_path || !o->run || !o->gold || !o->kernel || !o->deformation || !o->force || !o->out ||
        o->particles <= 0) {
        fputs("sph_variant: every option is required\n", stderr);
        return 0;
    }
    return 1;
}

static int sph_variant_cli_write(const sph_variant_cli *o, const sph_variant *v)
{
    char tmp[4096];
    FILE *f = sph_cli_open_tmp(o->out, tmp, sizeof tmp);
    if (!f)
        return SPH_EIO;
    fprintf(f, "# comparator: sph_variant %s\n# case_file: %s\n# run: %s\n# gold: %s\n", SPH_CODE_VERSION,
            o->case_path, o->run, o->gold);
    return sph_cli_commit(f, tmp, o->out, sph_variant_write(f, v, 1) == SPH_OK);
}

int main(int argc, char **argv)
{
    sph_variant_cli o;
    sph_variant_key key;
    sph_variant v;
    sph_error err;
    sph_case *c = NULL;
    int rc;

    gsl_set_error_handler_off();
    sph_error_clear(&err);
    if (!sph_variant_cli_parse(argc, argv, &o)) {
        sph_variant_usage(stderr);
        return 2;
    }
    key.particles = o.particles;
    key.kernel = o.kernel;
    key.deformation = o.deformation;
    key.force = o.force;
    rc = sph_case_read(o.case_path, &c, &err);
    if (!rc)
        rc = sph_variant_from_files(c, &key, o.run, o.gold, &v, &err);
    if (!rc && sph_variant_cli_write(&o, &v) != SPH_OK)
        rc = sph_error_set(&err, SPH_EIO, "%s: cannot write the rows file", o.out);
    sph_case_free(c);
    sph_cli_error_file(o.out, rc ? err.msg : NULL);
    if (rc) {
        fprintf(stderr, "sph_variant: error (%s): %s\n", sph_error_name(rc), err.msg);
        return 2;
    }
    if (v.status == SPH_VARIANT_BROKE)
        printf("%s %ld %s %s %s: broke down at t = %.4g (step %ld): %s\n", v.case_name, v.particles, v.kernel,
               v.deformation, v.force, v.t_break, v.step_break, v.reason);
    else
        printf("%s %ld %s %s %s: e_u %.3e, e_sigma %.3e, drift %.3e, balance %.3e, hg %.3g, wall %.3g s\n",
               v.case_name, v.particles, v.kernel, v.deformation, v.force, v.e_u, v.e_sigma, v.drift, v.balance,
               v.hg, v.wall_s);
    return 0;
}
