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

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

static void run(int n, int plain) {
  double t0 = 0, t1 = 0.78539816339744831, dmax = 0;
  wg_grid_desc g;
  wg_mesh *m = NULL, *img = NULL;
  wg_handle *h;
  wg_bend *b = NULL;
  wg_bend_options o;
  wg_bend_report r;
  wg_error e;
  int i, k, nh = 0;
  memset(&g, 0, sizeof g);
  g.nu = g.nv = n;
  g.u0 = g.v0 = -1;
  g.u1 = g.v1 = 1;
  if (wg_mesh_grid(associate, &t0, &g, &m, NULL) != WG_OK ||
      wg_mesh_grid(associate, &t1, &g, &img, NULL) != WG_OK) {
    printf("%4d: grid failed\n", n);
    exit(1);
  }
  h = (wg_handle *)calloc(4 * (size_t)n, sizeof *h);
  for (i = 0; i < m->num_vertices; i++) {
    int a = i % n, c = i / n;
    if (a == 0 || c == 0 || a == n - 1 || c == n - 1) {
      h[nh].vertex = i;
      memcpy(h[nh].target, img->positions + 3 * i, sizeof h[nh].target);
      nh++;
    }
  }
  memset(&o, 0, sizeof o); /* wg deform's defaults: */
  o.fairness = WG_BEND_DEFAULT_FAIRNESS;
  o.fairness_rounds = 2;
  if (plain) {
    o.lm.initial_lambda = 1e-3;
    o.lm.backtrack = -1;
  }
  if (wg_bend_create(m, h, nh, &o, &b, &e) != WG_OK ||
      wg_bend_solve(b, &r, &e) != WG_OK) {
    printf("%4d: %s\n", n, e.what);
    exit(1);
  }
  {
    const double *x = wg_bend_positions(b);
    for (i = 0; i < m->num_vertices; i++) {
      double d = 0;
      for (k = 0; k < 3; k++) {
        double q = x[3 * i + k] - img->positions[3 * i + k];
        d += q * q;
      }
      if (sqrt(d) > dmax) dmax = sqrt(d);
    }
  }
  printf("| %d | %s | %d | %s | %.3g | %.3g | %.2f |\n", n,
         plain ? "plain LM" : "bend default", r.iterations,
         wg_lm_stop_string(r.stop), r.error.diag_rel_max,
         dmax / bbox_diagonal(img), r.seconds);
  fflush(stdout);
  wg_bend_free(b);
  free(h);
  wg_mesh_free(m);
  wg_mesh_free(img);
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
