/* Loads an assembly file through the installed C interface and solves it; expects
 * MODES modes of dimension DIMENSION. Usage: c_consumer ASSEMBLY.json MODES DIMENSION */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "constraint_c.h"

int main(int argc, char** argv) {
  constraint_assembly* a;
  int modes = -1, dimension = -2, ok;
  if (argc != 4) {
    fprintf(stderr, "usage: c_consumer ASSEMBLY.json MODES DIMENSION\n");
    return 2;
  }
  printf("libconstraint %s (header %d.%d.%d)\n", constraint_version(), CONSTRAINT_VERSION_MAJOR,
         CONSTRAINT_VERSION_MINOR, CONSTRAINT_VERSION_PATCH);
  a = constraint_assembly_create();
  if (constraint_load_file(a, argv[1]) != CONSTRAINT_OK ||
      constraint_solve(a, &modes) != CONSTRAINT_OK ||
      constraint_get_dimension(a, &dimension) != CONSTRAINT_OK) {
    fprintf(stderr, "%s\n", constraint_last_error(a));
    constraint_assembly_destroy(a);
    return 1;
  }
  printf("%d modes, dimension %d\n", modes, dimension);
  ok = modes == atoi(argv[2]) && dimension == atoi(argv[3]);
  constraint_assembly_destroy(a);
  return ok ? 0 : 1;
}
