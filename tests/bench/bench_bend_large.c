/* bench_bend_large: a large bend with the default settings (issue
 * "numerics that hold on real problems", finding 5).
 *
 * The catenoid patch |u|, |v| <= 1, (cosh v cos u, cosh v sin u, v), on an
 * n x n grid, bent onto its associate surface at theta = pi/4,
 *   cos t (cosh v cos u, cosh v sin u, v) + sin t (sinh v sin u,
 *   -sinh v cos u, u),
 * an exact isometric image (a strong twist): every boundary vertex is a
 * soft handle (weight 1) at its image; fairness, rounds and LM options as
 * `wg deform` leaves them. Printed per n, with the bend's defaults and
 * with the LM's plain ones: iterations, the last round's stop, the
 * largest relative change of a quad diagonal, the largest distance to the
 * exact image over the bounding-box diagonal, wall seconds; "plain" is
 * the LM's own defaults (initial lambda 1e-3, no backtracking) instead of
 * the bend's (1e-5, 4 halvings). The bar:
 * diagonals within 1e-3 and distance within 1e-3 at 33, 65 and 129 in
 * under 30 s at 129.
 *
 * usage: bench_bend_large [N ...]   (default 33 65 129) */
#define WEINGARTEN_IMPLEMENTATION
#include "../../weingarten.h"
#include "../wgt_catenoid.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void run(int n, int plain) {
  wg_bend_report r;
  double d = wgt_catenoid_bend(n, plain, &r);
  if (d < 0) {
    printf("%4d: the bend failed\n", n);
    exit(1);
  }
  printf("| %d | %s | %d | %s | %.3g | %.3g | %.2f |\n", n,
         plain ? "plain LM" : "bend default", r.iterations,
         wg_lm_stop_string(r.stop), r.error.diag_rel_max, d, r.seconds);
  fflush(stdout);
}

int main(int argc, char **argv) {
  static const int def[] = {33, 65, 129};
  int i, count = argc > 1 ? argc - 1 : 3;
  printf("| n | LM options | iterations | stop | diag_rel_max | "
         "distance / diagonal | seconds |\n|---|---|---|---|---|---|---|\n");
  for (i = 0; i < count; i++) {
    int n = argc > 1 ? atoi(argv[i + 1]) : def[i];
    if (n < 3 || n > 1025) {
      fprintf(stderr, "bench_bend_large: n = %d out of 3..1025\n", n);
      return 2;
    }
    run(n, 0);
    run(n, 1);
  }
  return 0;
}
