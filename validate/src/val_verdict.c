#include "val_verdict.h"

#include <math.h>
#include <string.h>

const char *const val_verdict_names[] = {"info", "PASS", "FAIL", "inconclusive", "expected-fail", NULL};

const char *val_verdict_name(val_verdict v)
{
    return val_verdict_names[v];
}

/* With |e_true - value| <= ref_err: inconclusive if value < ref_err or value - ref_err <= threshold < value + ref_err,
   PASS if value + ref_err <= threshold, FAIL (expected-fail) if value - ref_err > threshold */
val_verdict val_verdict_decide(double value, double threshold, double ref_err, int ref_err_required, int expect_fail)
{
    double r = ref_err_required ? ref_err : 0.0;
    if (isnan(threshold))
        return VAL_VERDICT_INFO;
    if (ref_err_required && (isnan(ref_err) || value < ref_err))
        return VAL_VERDICT_INCONCLUSIVE;
    if (value + r <= threshold)
        return VAL_VERDICT_PASS;
    if (value - r > threshold)
        return expect_fail ? VAL_VERDICT_XFAIL : VAL_VERDICT_FAIL;
    return VAL_VERDICT_INCONCLUSIVE;
}
