/* bench_bent - bendable panels (issue 17's targets), one core:
 *  - intrinsic: the catenoid patch |u|, |v| <= 1 (minimal, so Weingarten)
 *    and its associate surface at pi/4 (an exact isometric image) at 16 x
 *    16 and 32 x 32 panels: the bent row on S against the rigid row on W
 *    (target within 1.5x), and the time against wg_panel_solve on W
 *    (target: within 2x);
 *  - bendable: a 30 m freeform roof at 30 x 30 panels, against
 *    wg_panel_solve's rigid panels at the same mold count (target: median
 *    gap and kink <= 0.5x), and the time against that rigid fit.
 * Figures go to docs/PERFORMANCE.md by hand. */
#define WEINGARTEN_IMPLEMENTATION
#include "../../weingarten.h"
#include "../wgt_catenoid.h"
#include <stdio.h>

static void roof(double u, double v, void *user, double o[3]) {
  (void)user;
  o[0] = 15 * u;
  o[1] = 15 * v;
  o[2] = 3 * exp(-(u * u + v * v)) + 1.2 * sin(1.7 * u + 0.4) * cos(1.3 * v) +
         0.3 * u * v;
}

static wg_mesh *grid_of(wg_surface_fn f, void *user, int n) {
  wg_grid_options g;
  wg_mesh *m = NULL;
  memset(&g, 0, sizeof g);
  g.nu = g.nv = n;
  g.u0 = g.v0 = -1;
  g.u1 = g.v1 = 1;
  wg_mesh_grid(f, user, &g, &m, NULL);
  return m;
}

static void row(const char *name, const wg_seam_report *r) {
  printf("  %-26s molds %3d  gap median %.3e max %.3e  kink median %.4f max %.4f deg\n",
         name, r->molds, r->gap_median, r->gap_max, r->kink_median_deg,
         r->kink_max_deg);
}

int main(void) {
  int sizes[2] = {17, 33}, k;
  for (k = 0; k < 2; k++) {
    double t0 = 0, t1 = 0.78539816339744831, ta, tb;
    wg_mesh *W = grid_of(wgt_associate, &t0, sizes[k]);
    wg_mesh *S = grid_of(wgt_associate, &t1, sizes[k]);
    wg_bent_result *r = NULL;
    wg_panel_result *pr = NULL;
    ta = wg__seconds();
    wg_panel_solve(W, NULL, &pr, NULL);
    ta = wg__seconds() - ta;
    tb = wg__seconds();
    wg_panel_intrinsic(S, W, NULL, &r, NULL);
    tb = wg__seconds() - tb;
    printf("intrinsic, catenoid -> associate at pi/4, %d panels:\n", r->num_panels);
    row("bent panels on S", &r->report);
    row("rigid fit on W", &r->reference);
    row("the mold panels rigidly", &r->rigid);
    printf("  ratios bent / W: gap median %.2f max %.2f, kink median %.2f max %.2f\n",
           r->report.gap_median / r->reference.gap_median,
           r->report.gap_max / r->reference.gap_max,
           r->report.kink_median_deg / r->reference.kink_median_deg,
           r->report.kink_max_deg / r->reference.kink_max_deg);
    printf("  needed strain max %.2e median %.2e; curvature change max %.3f; fits "
           "%d (%d converged)\n", r->strain_max, r->strain_median,
           r->curvature_change_max, r->fits, r->fits_converged);
    printf("  time %.2f s (bending %.2f s) against wg_panel_solve on W %.2f s: %.2fx\n",
           tb, r->seconds_bend, ta, tb / ta);
    wg_bent_result_free(r);
    wg_panel_result_free(pr);
    wg_mesh_free(W);
    wg_mesh_free(S);
  }
  {
    wg_mesh *F = grid_of(roof, NULL, 31);
    wg_bent_result *r = NULL;
    wg_panel_result *pr = NULL;
    wg_panel_options po;
    double ta, tb;
    tb = wg__seconds();
    wg_panel_bendable(F, NULL, &r, NULL);
    tb = wg__seconds() - tb;
    memset(&po, 0, sizeof po);
    po.molds = r->num_molds;
    ta = wg__seconds();
    wg_panel_solve(F, &po, &pr, NULL);
    ta = wg__seconds() - ta;
    printf("bendable, freeform roof 30 m, %d panels:\n", r->num_panels);
    row("bendable panels", &r->report);
    row("rigid panels (wg_panel_solve)", &pr->report);
    row("one rigid mold per panel", &pr->baseline);
    printf("  ratios bendable / rigid: gap median %.2f, kink median %.2f\n",
           r->report.gap_median / pr->report.gap_median,
           r->report.kink_median_deg / pr->report.kink_median_deg);
    printf("  needed strain max %.2e median %.2e; fits %d (%d converged)\n",
           r->strain_max, r->strain_median, r->fits, r->fits_converged);
    printf("  time %.2f s against wg_panel_solve %.2f s: %.2fx\n", tb, ta, tb / ta);
    wg_bent_result_free(r);
    wg_panel_result_free(pr);
    wg_mesh_free(F);
  }
  return 0;
}
