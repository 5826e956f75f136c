// The host tests' one assertion: report and count, keep going.
#ifndef LIGHT_BOARD_TEST_CHECK_H
#define LIGHT_BOARD_TEST_CHECK_H

#include <stdio.h>

static int failures = 0;
#define CHECK(cond)                                                              \
  do {                                                                           \
    if (!(cond)) {                                                               \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);   \
      ++failures;                                                                \
    }                                                                            \
  } while (0)

// The exit status: 0 when every check held.
static int report(const char* what) {
  if (failures) {
    fprintf(stderr, "%s: %d checks failed\n", what, failures);
    return 1;
  }
  printf("%s: all checks passed\n", what);
  return 0;
}

#endif
