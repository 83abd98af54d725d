/* Shared cases of the weingarten tests and benchmarks: relations, the
 * exact cylinder S-net, freeform roofs, rho and the paneling figures.
 * Header-only, for tests/ and tests/bench/ (after weingarten.h). */
#ifndef WGT_WEINGARTEN_H
#define WGT_WEINGARTEN_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wgt_revolution.h" /* wgt_measure */

#if defined(__GNUC__) || defined(__clang__)
#define WGT_WG_FN static __attribute__((unused))
#else
#define WGT_WG_FN static
#endif

WGT_WG_FN wg_relation wgt_relation(wg_relation_kind k, double a, double b,
                                   double c) {
  wg_relation r;
  memset(&r, 0, sizeof r);
  r.kind = k;
  r.a = a;
  r.b = b;
  r.c = c;
  return r;
}

/* The exact S-net of constant radius and angle: the diagonal net of an
 * (angle, height) grid on the unit cylinder, vertex (i, j) at angle
 * (i + j) dt and height (i - j) dz (its stars are congruent under the
 * cylinder's screw motions, so they lie on spheres of one radius
 * 1 + dz^2 / (2 (1 - cos dt)), and the net has one angle). exact (3 n^2,
 * may be NULL) gets the exact points; the mesh's interior points carry
 * normal noise of `noise` times the edge (seeded). NULL on failure. */
WGT_WG_FN wg_mesh *wgt_cylinder_net(int n, double dt, double dz, double noise,
                                    uint64_t seed, double *exact) {
  double *P = (double *)malloc(sizeof(double) * 3 * (size_t)n * n);
  int *q = (int *)malloc(sizeof(int) * 4 * (size_t)(n - 1) * (n - 1));
  double edge = sqrt(dt * dt + dz * dz);
  int i, j, k = 0;
  wg_mesh *m = NULL;
  wg_rng r;
  wg_rng_seed(&r, seed);
  if (P && q) {
    for (j = 0; j < n; j++)
      for (i = 0; i < n; i++) {
        double *p = P + 3 * (j * n + i);
        p[0] = cos((i + j) * dt);
        p[1] = sin((i + j) * dt);
        p[2] = (i - j) * dz;
      }
    if (exact) memcpy(exact, P, sizeof(double) * 3 * (size_t)n * n);
    for (j = 1; j + 1 < n; j++)
      for (i = 1; i + 1 < n; i++)
        for (k = 0; k < 3; k++) P[3 * (j * n + i) + k] += noise * edge * wg_rng_normal(&r);
    k = 0;
    for (j = 0; j + 1 < n; j++)
      for (i = 0; i + 1 < n; i++) {
        q[k++] = j * n + i;
        q[k++] = j * n + i + 1;
        q[k++] = (j + 1) * n + i + 1;
        q[k++] = (j + 1) * n + i;
      }
    if (wg_mesh_create_quads(P, n * n, q, k / 4, NULL, &m, NULL) != WG_OK) m = NULL;
  }
  free(P);
  free(q);
  return m;
}

/* Freeform roofs over [-10, 10]^2 (a wg_surface_fn; user: a const int*
 * roof number): 0 is wg demo's (two humps and a twist, rho 0.30), others
 * four random Gaussian humps (one a dent) and a twist, seeded by the
 * number (rho about 0.41). */
WGT_WG_FN void wgt_roof(double u, double v, void *user, double out[3]) {
  int id = user ? *(const int *)user : 0, k;
  out[0] = u;
  out[1] = v;
  if (id == 0) {
    out[2] = 2.5 * exp(-((u - 3) * (u - 3) + (v + 2) * (v + 2)) / 40.0) +
             1.2 * exp(-((u + 4) * (u + 4) + (v - 3) * (v - 3)) / 18.0) +
             0.01 * u * v;
    return;
  }
  {
    wg_rng r;
    wg_rng_seed(&r, (uint64_t)id);
    out[2] = 0.01 * u * v;
    for (k = 0; k < 4; k++) {
      double a = 1 + 2 * wg_rng_uniform(&r), cx = -6 + 12 * wg_rng_uniform(&r),
             cy = -6 + 12 * wg_rng_uniform(&r), s = 10 + 30 * wg_rng_uniform(&r);
      if (k == 3) a = -0.5 * a;
      out[2] += a * exp(-((u - cx) * (u - cx) + (v - cy) * (v - cy)) / s);
    }
  }
}

/* rho by the estimator (rings, degree), two rings inside; -1 on failure. */
WGT_WG_FN double wgt_rho(const wg_mesh *m, int rings, int degree) {
  wg_weingarten_measure me;
  return wgt_measure(m, rings, degree, NULL, &me) ? me.rho : -1;
}

/* Panel m with ceil(sqrt(N)) molds: f = cluster spread, median kink,
 * largest kink, median gap, one-mold-per-panel median kink; molds (may
 * be NULL). 1 on success. */
WGT_WG_FN int wgt_panel_figures(const wg_mesh *m, double *f, int *molds) {
  wg_panel_options o;
  wg_panel_result *r = NULL;
  wg_curvature *cv = NULL;
  int ok = 0;
  memset(&o, 0, sizeof o);
  if (wg_curvature_faces(m, NULL, &cv, NULL) == WG_OK) {
    o.face_k1 = cv->mean_k1;
    o.face_k2 = cv->mean_k2;
    if (wg_panel_solve(m, &o, &r, NULL) == WG_OK && r->have_baseline) {
      f[0] = r->cluster_spread_rms;
      f[1] = r->report.kink_median_deg;
      f[2] = r->report.kink_max_deg;
      f[3] = r->report.gap_median;
      f[4] = r->baseline.kink_median_deg;
      if (molds) *molds = r->report.molds;
      ok = 1;
    }
  }
  wg_panel_result_free(r);
  wg_curvature_free(cv);
  return ok;
}

#endif
