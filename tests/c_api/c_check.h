/* The C tests' one check: a failed condition is printed with its place and counted in
 * `failures`, which each test's main returns non-zero on. Plain C99. */
#ifndef CONSTRAINT_TESTS_C_API_C_CHECK_H_
#define CONSTRAINT_TESTS_C_API_C_CHECK_H_

#include <stdio.h>

static int failures = 0;

#define CHECK(cond, what)                                                     \
  do {                                                                        \
    if (!(cond)) {                                                            \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, what); \
      ++failures;                                                             \
    }                                                                         \
  } while (0)

#endif /* CONSTRAINT_TESTS_C_API_C_CHECK_H_ */
