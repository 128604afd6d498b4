#ifndef SPH_VERDICT_H
#define SPH_VERDICT_H

typedef enum {
    SPH_VERDICT_INFO,
    SPH_VERDICT_PASS,
    SPH_VERDICT_FAIL,
    SPH_VERDICT_INCONCLUSIVE,
    SPH_VERDICT_XFAIL
} sph_verdict;

const char *sph_verdict_name(sph_verdict v);
int sph_verdict_parse(const char *s, sph_verdict *v);
sph_verdict sph_verdict_decide(double value, double threshold, double ref_err, int ref_err_required, int expect_fail);

#endif
