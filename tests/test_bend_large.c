/* A large bend with the default settings (issue "numerics that hold on
 * real problems", finding 5): a catenoid patch bent onto its associate
 * surface at theta = pi/4, an exact isometric image with a strong twist,
 * every boundary vertex a soft handle at its image. The bend must come
 * within 1e-3 of isometric and within 1e-3 of the bounding-box diagonal
 * of the exact image. With the LM's own defaults (initial lambda 1e-3, no
 * backtracking) the same 41 x 41 bend ends 2.7 % of the diagonal away with
 * diagonals 4 % off, which the second case checks so the first cannot
 * pass by luck of the problem. Larger sizes: tests/bench/bench_bend_large.c. */
#include "wgtest.h"
#include "wgt_catenoid.h"

int main(void) {
  wg_bend_report r;
  double d;
  memset(&r, 0, sizeof r);
  d = wgt_catenoid_bend(41, 0, &r);
  CHECKF(d >= 0, "bend with the defaults: a call failed");
  printf("catenoid to associate pi/4, 41 x 41, defaults: diag %.3g, "
         "distance %.3g of the diagonal, %d iterations\n",
         r.error.diag_rel_max, d, r.iterations);
  CHECKF(d >= 0 && d <= 1e-3 && r.error.diag_rel_max <= 1e-3,
         "large bend: distance %g of the diagonal, diagonals %g", d,
         r.error.diag_rel_max);
  /* the safeguard matters: the LM's plain defaults fail this bend (a
     statement about the LM, checked once: in the full variant) */
  if (wgt_quick()) {
    wgt_quick_note("the plain-LM contrast runs in the full variant only");
    return wgt_summary();
  }
  d = wgt_catenoid_bend(41, 1, &r);
  CHECKF(d >= 0, "bend with the plain LM defaults: a call failed");
  CHECKF(d > 1e-2 && r.error.diag_rel_max > 1e-2,
         "plain LM defaults: distance %g, diagonals %g (expected a failed "
         "bend; if it now succeeds, the LM itself got better)",
         d, r.error.diag_rel_max);
  return wgt_summary();
}
