/* Case files of the harness's tests: the keys the case schema requires, besides those a test is about. */
#ifndef VAL_TEST_CASE_TEXT_H
#define VAL_TEST_CASE_TEXT_H

/* What a case file needs besides the keys a test is about (the case schema's required keys), appended
   to a test's text so that its line numbers stay; VAL_TEST_CASE_WH gives the geometry too. */
#define VAL_TEST_CASE_REST                                                                                 \
    "[geometry]\nclamped = bottom\n[material]\nmodel = neo-hooke\nrho0 = 1\nmu = 1\nk = 1\n[initial]\nvx = 0\n" \
    "vy = 0\n[probes]\ndisplacement = 1, 1\nstress = 0.5, 0.5\n[sph]\nparticles = 441\n"
#define VAL_TEST_CASE_WH VAL_TEST_CASE_REST "[geometry]\nW = 1\nH = 1\n"

#endif
