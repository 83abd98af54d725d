/* bench_bending: K kept on a smooth bending under refinement (the
 * isometry section's bar "Gaussian curvature preserved within the
 * estimator's error on a smooth bending", beyond the test sizes).
 *
 * The unit sphere's patch |u|, |s| <= 0.5 on an n x n grid, aligned with
 * the meridians and parallels or turned 45 degrees about the x axis, bent
 * onto the surface of revolution rho = 0.8 cos s (the zone isometry,
 * K = 1): soft handles (weight 0.01) on the whole boundary at the exact
 * image, edges 1, fairness 0.1 relaxed by 10 per round. Chords: 4 rounds
 * (Jiang's constraints with edges); arcs: 6 rounds and arc_length 1
 * (docs/isometry.md). For each: the largest |K' - K| (both estimated,
 * rings 3, interior vertices) and |K' - 1|, against the estimator's own on
 * the exact image, and the solve's wall time.
 *
 * usage: bench_bending [N ...]   (default 65 129; chords only up to 65) */
#define _XOPEN_SOURCE 700
#define WEINGARTEN_IMPLEMENTATION
#include "../../weingarten.h"
#include "../wgt_zone.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

typedef struct zone_case {
  double rot, c;
} zone_case;

static void turned_sphere(double u, double v, void *user, double out[3]) {
  double a = ((const zone_case *)user)->rot, q[3];
  q[0] = cos(v) * cos(u);
  q[1] = cos(v) * sin(u);
  q[2] = sin(v);
  out[0] = q[0];
  out[1] = cos(a) * q[1] - sin(a) * q[2];
  out[2] = sin(a) * q[1] + cos(a) * q[2];
}

static wg_mesh *zone_mesh(int n, zone_case *zc, double *y) {
  wg_grid_options g;
  wg_mesh *m = NULL;
  int v;
  memset(&g, 0, sizeof g);
  g.nu = g.nv = n;
  g.u0 = g.v0 = -0.5;
  g.u1 = g.v1 = 0.5;
  if (wg_mesh_grid(turned_sphere, zc, &g, &m, NULL) != WG_OK) return NULL;
  for (v = 0; v < n * n; v++)
    wgt_zone_map(zc->c, m->positions + 3 * v, y + 3 * v);
  return m;
}

/* One solve; prints its figures against the estimator's (pair, k1). */
static int run(const wg_mesh *m, const double *y, int arc, double pair,
               double k1, const char *label) {
  int nv = m->num_vertices, nh = 0, v, ok;
  wg_handle *h = (wg_handle *)calloc((size_t)nv, sizeof(wg_handle));
  wg_bend *b = NULL;
  wg_bend_options o;
  wg_bend_report r;
  wg_curvature_options co;
  wg_gauss_change g;
  if (!h) return 0;
  for (v = 0; v < nv; v++)
    if (wg_mesh_vertex_is_boundary(m, v)) {
      h[nh].vertex = v;
      h[nh].weight = 0.01;
      memcpy(h[nh++].target, y + 3 * v, 3 * sizeof(double));
    }
  memset(&o, 0, sizeof o);
  memset(&co, 0, sizeof co);
  co.rings = 3;
  o.fairness = 0.1;
  o.fairness_rounds = arc ? 6 : 4;
  o.edge_weight = 1.0;
  o.arc_length = arc;
  o.lm.max_iterations = 200;
  o.lm.gradient_tol = 1e-14;
  o.lm.cost_tol = 1e-16;
  o.lm.step_tol = 1e-16;
  ok = wg_bend_create(m, h, nh, &o, &b, NULL) == WG_OK &&
       wg_bend_solve(b, &r, NULL) == WG_OK &&
       wg_isometry_gauss_change(m, wg_bend_positions(b), &co, 1, NULL, &g,
                                NULL) == WG_OK;
  if (ok) {
    double ke = wgt_k_error(m, wg_bend_positions(b), &co);
    printf("  %-6s pair max %.3g (%.2f x)  |K-1| %.3g (%.2f x)  diag %.2g  "
           "%d rounds %d iterations %.2f s\n", label, g.max_abs,
           g.max_abs / pair, ke, ke / k1, r.error.diag_rel_max, r.rounds,
           r.iterations, r.seconds);
    if (arc)
      printf("         the arc solve: %d iterations %.2f s, factor %.2f M "
             "nonzeros\n", r.lm.iterations, r.lm.seconds_total,
             (double)r.lm.factor_nnz / 1e6);
  }
  wg_bend_free(b);
  free(h);
  return ok;
}

int main(int argc, char **argv) {
  int sizes[8] = {65, 129}, ns = 2, i, t;
  if (argc > 1) {
    for (ns = 0; ns + 1 < argc && ns < 8; ns++) sizes[ns] = atoi(argv[ns + 1]);
  }
  printf("bench_bending: zone bending, soft boundary 0.01, edges 1; chords "
         "4 rounds, arcs 6 rounds + arc solve\n");
  for (i = 0; i < ns; i++)
    for (t = 0; t < 2; t++) {
      int n = sizes[i];
      zone_case zc;
      double *y = (double *)malloc(sizeof(double) * 3 * (size_t)n * n);
      wg_mesh *m;
      wg_curvature_options co;
      wg_gauss_change est;
      double k1;
      if (n < 5 || !y) {
        free(y);
        continue;
      }
      zc.rot = t ? PI / 4 : 0.0;
      zc.c = 0.8;
      m = zone_mesh(n, &zc, y);
      memset(&co, 0, sizeof co);
      co.rings = 3;
      if (!m || wg_isometry_gauss_change(m, y, &co, 1, NULL, &est, NULL) !=
                    WG_OK) {
        printf("n %d: setup failed\n", n);
        free(y);
        wg_mesh_free(m);
        return 1;
      }
      k1 = wgt_k_error(m, y, &co);
      printf("%dx%d %s: estimator on the exact image: pair max %.3g, "
             "|K-1| %.3g\n", n, n, t ? "turned" : "aligned", est.max_abs, k1);
      if ((n <= 65 && !run(m, y, 0, est.max_abs, k1, "chords")) ||
          !run(m, y, 1, est.max_abs, k1, "arcs")) {
        printf("n %d: solve failed\n", n);
        free(y);
        wg_mesh_free(m);
        return 1;
      }
      free(y);
      wg_mesh_free(m);
    }
  return 0;
}
