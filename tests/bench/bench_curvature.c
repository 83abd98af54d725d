/* Benchmark of section 5 (curvature): vertices (faces) per second of the
 * jet-fitting estimator on a 1000 x 1000 quad grid of a smooth surface
 * (jittered ellipsoid patch, semi-axes 12, 9, 6), single thread, for each
 * option set, two ways:
 *  - fresh: wg_curvature_vertices (_faces), a new result each call, freed
 *    after it: glibc hands such large blocks back to the system, so every
 *    call pays the first touch of ~105 MB of result memory (page faults,
 *    expensive in some virtual machines);
 *  - reused: wg_curvature_vertices_into (_faces_into) refilling one
 *    result: the estimator's own speed.
 * Printed: best and median of 5 (default) or 3 calls, wall clock, and the
 * load average. A last row runs the default with the general fitting code
 * (options.general_fit), the reference of the fixed-size kernels. Figures
 * go to docs/curvature.md by hand. */
#define WEINGARTEN_IMPLEMENTATION
#include "../../weingarten.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define N 1000

static void ellipsoid(double u, double v, void *user, double o[3]) {
  /* parameters jittered by up to 1/4 cell (deterministic hash of the grid
   * position), like the accuracy tests */
  const double step = 1.6 / (N - 1);
  int i = (int)floor((u + 0.8) / step + 0.5), j = (int)floor((v + 0.8) / step + 0.5);
  wg_rng r;
  (void)user;
  wg_rng_seed(&r, (unsigned long long)j * 65537ull + (unsigned long long)i);
  if (i > 0 && i < N - 1) u += 0.25 * step * (2 * wg_rng_uniform(&r) - 1);
  if (j > 0 && j < N - 1) v += 0.25 * step * (2 * wg_rng_uniform(&r) - 1);
  o[0] = 12 * cos(v) * cos(u);
  o[1] = 9 * cos(v) * sin(u);
  o[2] = 6 * sin(v);
}

typedef struct optset {
  const char *name;
  int rings, degree, weighting, faces, general;
} optset;

static double load_average(void) {
  double l = -1;
  FILE *f = fopen("/proc/loadavg", "r");
  if (f) {
    if (fscanf(f, "%lf", &l) != 1) l = -1;
    fclose(f);
  }
  return l;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* Seconds of reps calls, sorted; reuse: refill one result. */
static int time_calls(const wg_mesh *m, const wg_curvature_options *o,
                      int faces, int reuse, int reps, double *t, int *count) {
  wg_curvature *c = NULL;
  wg_error err;
  int rep;
  wg_status st = WG_OK;
  if (reuse) st = faces ? wg_curvature_faces(m, o, &c, &err)
                        : wg_curvature_vertices(m, o, &c, &err);
  for (rep = 0; rep < reps && st == WG_OK; rep++) {
    double t0 = wg__seconds();
    if (reuse)
      st = faces ? wg_curvature_faces_into(m, o, c, &err)
                 : wg_curvature_vertices_into(m, o, c, &err);
    else
      st = faces ? wg_curvature_faces(m, o, &c, &err)
                 : wg_curvature_vertices(m, o, &c, &err);
    t[rep] = wg__seconds() - t0;
    if (st == WG_OK) *count = c->count;
    if (!reuse) {
      wg_curvature_free(c);
      c = NULL;
    }
  }
  wg_curvature_free(c);
  if (st != WG_OK) {
    fprintf(stderr, "bench_curvature: %s\n", err.what);
    return 0;
  }
  qsort(t, (size_t)reps, sizeof *t, cmp_double);
  return 1;
}

int main(void) {
  static const optset sets[] = {
      {"default (degree 3, 2 rings, uniform)", 0, 0, 0, 0, 0},
      {"degree 2, 1 ring", 1, 2, 0, 0, 0},
      {"degree 2, 2 rings", 2, 2, 0, 0, 0},
      {"degree 3, 3 rings", 3, 3, 0, 0, 0},
      {"degree 3, 2 rings, gaussian", 2, 3, WG_CURVATURE_WEIGHT_GAUSSIAN, 0, 0},
      {"degree 3, 2 rings, inverse", 2, 3, WG_CURVATURE_WEIGHT_INVERSE, 0, 0},
      {"faces: default", 0, 0, 0, 1, 0},
      {"default, general_fit (reference)", 0, 0, 0, 0, 1},
      {"degree 4, 2 rings (general code)", 0, 4, 0, 0, 0},
  };
  wg_grid_options g;
  wg_mesh *m = NULL;
  wg_error err;
  size_t s;
  double t0;
  memset(&g, 0, sizeof g);
  g.nu = g.nv = N;
  g.u0 = g.v0 = -0.8;
  g.u1 = g.v1 = 0.8;
  t0 = wg__seconds();
  if (wg_mesh_grid(ellipsoid, NULL, &g, &m, &err) != WG_OK) {
    fprintf(stderr, "bench_curvature: grid failed: %s\n", err.what);
    return 1;
  }
  printf("bench_curvature: %d x %d quad grid (%d vertices, %d faces), built in "
         "%.2f s; M elements/s, best and median; load average %.2f\n",
         N, N, m->num_vertices, m->num_faces, wg__seconds() - t0,
         load_average());
  for (s = 0; s < sizeof sets / sizeof sets[0]; s++) {
    wg_curvature_options o;
    double tf[5], tr[5];
    int reps = s == 0 ? 5 : 3, count = 0;
    memset(&o, 0, sizeof o);
    o.rings = sets[s].rings;
    o.degree = sets[s].degree;
    o.weighting = sets[s].weighting;
    o.general_fit = sets[s].general;
    if (!time_calls(m, &o, sets[s].faces, 0, reps, tf, &count) ||
        !time_calls(m, &o, sets[s].faces, 1, reps, tr, &count)) {
      wg_mesh_free(m);
      return 1;
    }
    printf("  %-38s fresh %5.2f %5.2f  reused %5.2f %5.2f  (%s, load %.2f)\n",
           sets[s].name, 1e-6 * count / tf[0], 1e-6 * count / tf[reps / 2],
           1e-6 * count / tr[0], 1e-6 * count / tr[reps / 2],
           sets[s].faces ? "faces" : "vertices", load_average());
  }
  wg_mesh_free(m);
  return 0;
}
