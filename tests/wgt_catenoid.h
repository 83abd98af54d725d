/* wgt_catenoid.h - the large bend of test_bend_large and bench_bend_large.
 * The catenoid patch |u|, |v| <= 1 bent onto its associate surface at
 * theta = pi/4,
 *   cos t (cosh v cos u, cosh v sin u, v) + sin t (sinh v sin u,
 *   -sinh v cos u, u),
 * an exact isometric image for every t (a strong twist at pi/4): every
 * boundary vertex a soft handle (weight 1) at its image, fairness and
 * rounds as `wg deform` leaves them. Needs weingarten.h's declarations
 * first. */
#ifndef WGT_CATENOID_H
#define WGT_CATENOID_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef WGT_FN
#if defined(__GNUC__) || defined(__clang__)
#define WGT_FN static __attribute__((unused))
#else
#define WGT_FN static
#endif
#endif

/* The associate surface at angle *(const double *)user. */
WGT_FN void wgt_associate(double u, double v, void *user, double o[3]) {
  double t = *(const double *)user;
  o[0] = cos(t) * cosh(v) * cos(u) + sin(t) * sinh(v) * sin(u);
  o[1] = cos(t) * cosh(v) * sin(u) - sin(t) * sinh(v) * cos(u);
  o[2] = cos(t) * v + sin(t) * u;
}

WGT_FN double wgt_bbox_diagonal(const wg_mesh *m) {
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

/* Bend the n x n patch; lm_plain: the LM's own defaults (initial lambda
 * 1e-3, no backtracking) instead of the bend's. Fills *r and returns the
 * largest distance to the exact image over its bounding-box diagonal, or
 * -1 when a call fails. */
WGT_FN double wgt_catenoid_bend(int n, int lm_plain, wg_bend_report *r) {
  double t0 = 0, t1 = 0.78539816339744831, dmax = -1;
  wg_grid_options g;
  wg_mesh *m = NULL, *img = NULL;
  wg_handle *h = NULL;
  wg_bend *b = NULL;
  wg_bend_options o;
  int i, k, nh = 0;
  memset(&g, 0, sizeof g);
  g.nu = g.nv = n;
  g.u0 = g.v0 = -1;
  g.u1 = g.v1 = 1;
  h = (wg_handle *)calloc(4 * (size_t)n, sizeof *h);
  if (!h || wg_mesh_grid(wgt_associate, &t0, &g, &m, NULL) != WG_OK ||
      wg_mesh_grid(wgt_associate, &t1, &g, &img, NULL) != WG_OK)
    goto done;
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
  if (wg_bend_create(m, h, nh, &o, &b, NULL) != WG_OK ||
      wg_bend_solve(b, r, NULL) != WG_OK)
    goto done;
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
    dmax /= wgt_bbox_diagonal(img);
  }
done:
  wg_bend_free(b);
  free(h);
  wg_mesh_free(m);
  wg_mesh_free(img);
  return dmax;
}

#endif /* WGT_CATENOID_H */
