/* The controller loop in C through rsc_runtime.h: load a table and print the first decision.
 *   controller_c TABLE.rstrat */
#include <stdio.h>

#include "rsc_runtime.h"

int main(int argc, char** argv) {
  rsc_error* err = NULL;
  rsc_table* t;
  rsc_exec* ex;
  rsc_decision d;
  if (argc != 2) {
    fprintf(stderr, "usage: %s TABLE.rstrat\n", argv[0]);
    return 2;
  }
  t = rsc_table_load(argv[1], &err);
  if (!t) {
    fprintf(stderr, "error %d (%s): %s\n", rsc_error_code(err), rsc_error_string(rsc_error_code(err)),
            rsc_error_message(err));
    rsc_error_free(err);
    return 2;
  }
  ex = rsc_exec_create(t, &err);
  if (!ex || rsc_exec_next(ex, &d) != RSC_OK) {
    rsc_error_free(err);
    rsc_table_free(t);
    return 1;
  }
  printf("scene %s: first decision %s %s, bound %g\n", rsc_table_scene(t), rsc_status_string(d.status), d.name,
         d.value);
  rsc_exec_free(ex);
  rsc_table_free(t);
  return d.status == RSC_STATUS_OK || d.status == RSC_STATUS_DONE ? 0 : 1;
}
