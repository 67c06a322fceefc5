/* check.h - the check macro of the C test programs in tests/c/: CHECK(cond,
 * what) counts a pass, or prints the failing line with `what` and counts a
 * failure.  Each program ends by printing "N passed, N failed" (the line
 * the Python tests read) and returns failed != 0.  One translation unit per
 * program includes it. */
#ifndef HS_TEST_CHECK_H
#define HS_TEST_CHECK_H

#include <stdio.h>

static int passed = 0, failed = 0;

#define CHECK(cond, what)                                               \
    do {                                                                \
        if (cond) ++passed;                                             \
        else { ++failed; printf("FAIL line %d: %s\n", __LINE__, what); } \
    } while (0)

#endif
