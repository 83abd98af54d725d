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

static void associate(double u, double v, void *user, double o[3]) {
  double t = *(const double *)user;
  o[0] = cos(t) * cosh(v) * cos(u) + sin(t) * sinh(v) * sin(u);
  o[1] = cos(t) * cosh(v) * sin(u) - sin(t) * sinh(v) * cos(u);
  o[2] = cos(t) * v + sin(t) * u;
}

static double bbox_diagonal(const wg_mesh *m) {
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3], d = 0;
  int i, k;
  for (k = 0; k < 3; k++) hi[k] = -HUGE_VAL;
  for (i = 0; i < m->num_vertices; i++)
    for (k = 0; k < 3; k++) {
      double x = m->positions[3 * i + k];
      if (x < lo[k]) lo[k] = x;
      if (x > hi[k]) hi[k] = x;
    }
  for (k = 0; k < 3; k++) d += (hi[k] - lo[k]) * (hi[k] - lo[k]);
  return sqrt(d);
}

/* Bend n x n; lm_plain: the LM's defaults instead of the bend's. Returns
 * the largest distance to the exact image over the bbox diagonal and the
 * report in *r; -1 on failure. */
static double bend(int n, int lm_plain, wg_bend_report *r) {
  double t0 = 0, t1 = 0.78539816339744831, dmax = -1;
  wg_grid_desc g;
  wg_mesh *m = NULL, *img = NULL;
  wg_handle *h = NULL;
  wg_bend *b = NULL;
  wg_bend_options o;
  int i, k, nh = 0;
  memset(&g, 0, sizeof g);
  g.nu = g.nv = n;
  g.u0 = g.v0 = -1;
  g.u1 = g.v1 = 1;
  CHECK_STATUS(wg_mesh_grid(associate, &t0, &g, &m, NULL), WG_OK);
  CHECK_STATUS(wg_mesh_grid(associate, &t1, &g, &img, NULL), WG_OK);
  h = (wg_handle *)calloc(4 * (size_t)n, sizeof *h);
  if (!m || !img || !h) goto done;
  for (i = 0; i < m->num_vertices; i++) {
    int a = i % n, c = i / n;
    if (a == 0 || c == 0 || a == n - 1 || c == n - 1) {
      h[nh].vertex = i;
      memcpy(h[nh].target, img->positions + 3 * i, sizeof h[nh].target);
      nh++;
    }
  }
  memset(&o, 0, sizeof o); /* wg deform's defaults */
  o.fairness = WG_BEND_DEFAULT_FAIRNESS;
  o.fairness_rounds = 2;
  if (lm_plain) {
    o.lm.initial_lambda = 1e-3;
    o.lm.backtrack = -1;
  }
  CHECK_STATUS(wg_bend_create(m, h, nh, &o, &b, NULL), WG_OK);
  if (!b) goto done;
  CHECK_STATUS(wg_bend_solve(b, r, NULL), WG_OK);
  {
    const double *x = wg_bend_positions(b);
    dmax = 0;
    for (i = 0; i < m->num_vertices; i++) {
      double d = 0;
      for (k = 0; k < 3; k++) {
        double q = x[3 * i + k] - img->positions[3 * i + k];
        d += q * q;
      }
      if (sqrt(d) > dmax) dmax = sqrt(d);
    }
    dmax /= bbox_diagonal(img);
  }
done:
  wg_bend_free(b);
  free(h);
  wg_mesh_free(m);
  wg_mesh_free(img);
  return dmax;
}

int main(void) {
  wg_bend_report r;
  double d;
  memset(&r, 0, sizeof r);
  d = bend(41, 0, &r);
  printf("catenoid to associate pi/4, 41 x 41, defaults: diag %.3g, "
         "distance %.3g of the diagonal, %d iterations\n",
         r.error.diag_rel_max, d, r.iterations);
  CHECKF(d >= 0 && d <= 1e-3 && r.error.diag_rel_max <= 1e-3,
         "large bend: distance %g of the diagonal, diagonals %g", d,
         r.error.diag_rel_max);
  /* the safeguard matters: the LM's plain defaults fail this bend */
  d = bend(41, 1, &r);
  CHECKF(d > 1e-2 && r.error.diag_rel_max > 1e-2,
         "plain LM defaults: distance %g, diagonals %g (expected a failed "
         "bend; if it now succeeds, the LM itself got better)",
         d, r.error.diag_rel_max);
  return wgt_summary();
}
