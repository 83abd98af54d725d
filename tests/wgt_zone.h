/* wgt_zone.h - the zone isometry of the isometry tests and bench_bending.
 * The unit sphere's zone (latitude s, longitude u) and the surface of
 * revolution rho = c cos s, z(s) = int_0^s sqrt(1 - c^2 sin^2 t) dt,
 * longitude u / c, share the metric ds^2 + cos^2 s du^2: a smooth
 * isometry with K = 1 on both. Needs weingarten.h's declarations first. */
#ifndef WGT_ZONE_H
#define WGT_ZONE_H

#include <math.h>
#include <string.h>

#ifndef WGT_FN
#if defined(__GNUC__) || defined(__clang__)
#define WGT_FN static __attribute__((unused))
#else
#define WGT_FN static
#endif
#endif

/* z(s) by Simpson's rule on 200 panels (error far below the meshes') */
WGT_FN double wgt_zone_z(double c, double s) {
  int k, n = 200;
  double h = s / n, sum = 0.0;
  for (k = 0; k <= n; k++) {
    double t = k * h, f = sqrt(1.0 - c * c * sin(t) * sin(t));
    sum += (k == 0 || k == n ? 1.0 : (k % 2 ? 4.0 : 2.0)) * f;
  }
  return sum * h / 3.0;
}

/* The image of the unit sphere's point p (latitude asin z, longitude
 * atan2(y, x)). */
WGT_FN void wgt_zone_map(double c, const double *p, double *out) {
  double s = asin(p[2]), u = atan2(p[1], p[0]);
  out[0] = c * cos(s) * cos(u / c);
  out[1] = c * cos(s) * sin(u / c);
  out[2] = wgt_zone_z(c, s);
}

/* max |K - 1| at the interior vertices of m's connectivity at positions x
 * (the unit sphere's isometric images have K = 1: the estimator's error
 * against the true value); -1 on failure. */
WGT_FN double wgt_k_error(const wg_mesh *m, const double *x,
                          const wg_curvature_options *co) {
  wg_mesh *mx = NULL;
  wg_curvature *cv = NULL;
  double worst = -1.0;
  int v;
  if (wg_mesh_copy(m, &mx, NULL) != WG_OK) return -1.0;
  memcpy(mx->positions, x, sizeof(double) * 3 * (size_t)m->num_vertices);
  if (wg_curvature_vertices(mx, co, &cv, NULL) == WG_OK)
    for (v = 0, worst = 0.0; v < m->num_vertices; v++)
      if (!wg_mesh_vertex_is_boundary(m, v) && fabs(cv->K[v] - 1.0) > worst)
        worst = fabs(cv->K[v] - 1.0);
  wg_curvature_free(cv);
  wg_mesh_free(mx);
  return worst;
}

#endif
