/* bench_panel - figures of section 7 (panel) for docs/panel.md.
 *
 * 1. Clustering 10^6 panels into 1000 molds: Weingarten-like features
 *    (points near a curve in the (k1, k2) plane), a 2-D uniform cloud and
 *    a 2-D Gaussian mixture, each method, seconds and sum of squares,
 *    against plain (brute-force) Lloyd rounds.
 * 2. Table 1 of the paper on building-scale surfaces with ceil(sqrt(N))
 *    cubic molds: Weingarten surfaces (Enneper's minimal surface, a tube of
 *    constant radius around a curve) at 960 and 480 panels, against a
 *    non-Weingarten freeform height field of the same size and panel
 *    count with the same number of molds.
 * 3. Scale (issue 15): the freeform roof, 30 m across, at 960, 3840 and
 *    15360 panels (`--scale N...`: the given counts, e.g. 99856 for
 *    10^5), the whole wg_panel_solve with its baseline: iterations, stop,
 *    seconds per stage, peak RSS (getrusage; sizes ascending, so the peak
 *    so far is the row's own).
 * Not a test: prints figures, asserts nothing. Timings are wall-clock on a
 * shared machine. */
#define WEINGARTEN_IMPLEMENTATION
#include "../../weingarten.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

static const double PI = 3.14159265358979323846;

/* Plain Lloyd (brute-force assignment, O(n k) per round) from the given
 * centres for `rounds` rounds: the reference the accelerated rounds must
 * reproduce (same iterates, exact search). Returns the sum of squares of
 * the last assignment against the means. */
static double plain_lloyd(const double *x, int n, int k, double *c,
                          int rounds, double *secs_per_round) {
  int *lab = (int *)malloc(sizeof(int) * (size_t)n);
  double *s = (double *)malloc(sizeof(double) * 3 * (size_t)k), sse = 0;
  int it, i, j;
  double t0 = wg__seconds();
  for (it = 0; it < rounds; it++) {
    for (i = 0; i < n; i++) {
      double best = HUGE_VAL;
      int b = 0;
      for (j = 0; j < k; j++) {
        double dx = x[2 * i] - c[2 * j], dy = x[2 * i + 1] - c[2 * j + 1];
        double d = dx * dx + dy * dy;
        if (d < best) {
          best = d;
          b = j;
        }
      }
      lab[i] = b;
    }
    for (j = 0; j < 3 * k; j++) s[j] = 0;
    for (i = 0; i < n; i++) {
      s[3 * lab[i]] += x[2 * i];
      s[3 * lab[i] + 1] += x[2 * i + 1];
      s[3 * lab[i] + 2] += 1;
    }
    for (j = 0; j < k; j++)
      if (s[3 * j + 2] > 0) {
        c[2 * j] = s[3 * j] / s[3 * j + 2];
        c[2 * j + 1] = s[3 * j + 1] / s[3 * j + 2];
      }
  }
  *secs_per_round = (wg__seconds() - t0) / rounds;
  for (i = 0; i < n; i++) {
    double dx = x[2 * i] - c[2 * lab[i]], dy = x[2 * i + 1] - c[2 * lab[i] + 1];
    sse += dx * dx + dy * dy;
  }
  free(lab);
  free(s);
  return sse;
}

/* kind 0: near a curve (k2 = -k1, Weingarten-like), 1: a 2-D uniform
 * square (freeform features), 2: a 2-D Gaussian mixture (40 blobs of
 * random widths in the same square). */
static void bench_cluster(int n, int k, int kind, int with_plain) {
  static const char *name[] = {"curve", "2-D square", "2-D mixture"};
  double *x = (double *)malloc(sizeof(double) * 2 * (size_t)n);
  double mx[40][3];
  wg_rng r;
  int i, m;
  wg_rng_seed(&r, 1);
  for (i = 0; i < 40; i++) {
    mx[i][0] = 0.5 * wg_rng_uniform(&r);
    mx[i][1] = 0.5 * wg_rng_uniform(&r) - 0.25;
    mx[i][2] = 0.002 + 0.03 * wg_rng_uniform(&r);
  }
  for (i = 0; i < n; i++) {
    double t = wg_rng_uniform(&r);
    if (kind == 0) { /* k2 = -k1 (minimal surface) with small scatter */
      x[2 * i] = 0.05 + 0.5 * t * t;
      x[2 * i + 1] = -x[2 * i] + 1e-5 * wg_rng_normal(&r);
    } else if (kind == 1) { /* freeform: a 2-D cloud */
      x[2 * i] = 0.5 * t;
      x[2 * i + 1] = 0.5 * wg_rng_uniform(&r) - 0.25;
    } else {
      int b = (int)wg_rng_below(&r, 40);
      x[2 * i] = mx[b][0] + mx[b][2] * wg_rng_normal(&r);
      x[2 * i + 1] = mx[b][1] + mx[b][2] * wg_rng_normal(&r);
    }
  }
  for (m = 0; m < 3; m++) {
    wg_cluster_options o;
    wg_clustering *c = NULL;
    double t0;
    memset(&o, 0, sizeof o);
    o.k = k;
    o.method = (wg_cluster_method)m;
    t0 = wg__seconds();
    if (wg_cluster(x, n, 2, &o, &c, NULL) != WG_OK) {
      printf("cluster failed\n");
      break;
    }
    printf("  %-11s n=%d k=%d %-6s %7.3f s  sse %.6g  spread rms %.3g max "
           "%.3g  (kept %s%s, %d rounds)\n",
           name[kind], n, k, m == 0 ? "best" : m == 1 ? "kmeans" : "1-D",
           wg__seconds() - t0, c->sse, c->spread_rms, c->spread_max,
           c->method == WG_CLUSTER_KMEANS ? "k-means" : "1-D",
           c->method == WG_CLUSTER_CURVE && c->exact_1d ? ", exact" : "",
           c->iterations);
    if (m == 1 && with_plain) {
      /* plain Lloyd: 3 brute-force rounds from the accelerated result
         after 1 round, against 1 + 3 accelerated rounds (same iterates) */
      wg_clustering *c1 = NULL, *c4 = NULL;
      double spr, sse_plain;
      o.max_iterations = 1;
      wg_cluster(x, n, 2, &o, &c1, NULL);
      o.max_iterations = 4;
      wg_cluster(x, n, 2, &o, &c4, NULL);
      sse_plain = plain_lloyd(x, n, k, c1->centers, 3, &spr);
      printf("  %-11s plain Lloyd %.3f s per round (x %d rounds = %.1f s);"
             " sse after 4 rounds: plain %.10g, accelerated %.10g\n",
             name[kind], spr, c->iterations, spr * c->iterations, sse_plain,
             c4->sse);
      wg_clustering_free(c1);
      wg_clustering_free(c4);
    }
    wg_clustering_free(c);
  }
  free(x);
}
/* ---- surfaces, about 30 m across ---------------------------------------- */
static void enneper(double u, double v, void *user, double o[3]) {
  double s = *(const double *)user;
  o[0] = s * (u - u * u * u / 3 + u * v * v);
  o[1] = s * (v - v * v * v / 3 + v * u * u);
  o[2] = s * (u * u - v * v);
}
/* Tube of radius 4 m around the planar curve c(t) = (t, 5 sin(t/6), 0),
 * upper half (a vault): k1 = 1/4 everywhere, k2 varies. */
static void tube(double u, double v, void *user, double o[3]) {
  double cx = u, cy = 5 * sin(u / 6), tx = 1, ty = 5.0 / 6 * cos(u / 6);
  double l = sqrt(tx * tx + ty * ty), nx = -ty / l, ny = tx / l, rr = 4;
  (void)user;
  o[0] = cx + rr * cos(v) * nx;
  o[1] = cy + rr * cos(v) * ny;
  o[2] = rr * sin(v);
}
/* Freeform: a height field with bumps of different shapes (not
 * Weingarten: its (k1, k2) pairs fill a 2-D region). */
static void freeform(double u, double v, void *user, double o[3]) {
  (void)user;
  o[0] = u;
  o[1] = v;
  o[2] = 3.0 * sin(u / 5.0) * cos(v / 7.0) + 2.0 * exp(-((u - 5) * (u - 5) +
         (v + 4) * (v + 4)) / 30.0) + 0.004 * u * v;
}

static void mesh_row(const char *name, wg_mesh *m) {
  wg_panel_options o;
  wg_panel_result *r = NULL;
  double t0;
  memset(&o, 0, sizeof o);
  t0 = wg__seconds();
  if (wg_panel_solve(m, &o, &r, NULL) != WG_OK) {
    printf("%s: solve failed\n", name);
    wg_mesh_free(m);
    return;
  }
  printf("  %-22s %5d %6d  %6.3f (%6.3f) mm %6.3f (%6.3f) deg  base %6.3f "
         "(%6.3f) mm %6.3f (%6.3f) deg  init %6.3f mm %6.3f deg  %5d %5.1f s\n",
         name, r->num_molds, r->num_panels, 1e3 * r->report.gap_median,
         1e3 * r->report.gap_max, r->report.kink_median_deg,
         r->report.kink_max_deg, 1e3 * r->baseline.gap_median,
         1e3 * r->baseline.gap_max, r->baseline.kink_median_deg,
         r->baseline.kink_max_deg, 1e3 * r->initial.gap_median,
         r->initial.kink_median_deg,
         r->num_seam_samples, wg__seconds() - t0);
  wg_panel_result_free(r);
  wg_mesh_free(m);
}

static void table_row(const char *name, wg_surface_fn f, void *user, int nu,
                      int nv, double u0, double u1, double v0, double v1) {
  wg_grid_options g;
  wg_mesh *m = NULL;
  memset(&g, 0, sizeof g);
  g.nu = nu;
  g.nv = nv;
  g.u0 = u0;
  g.u1 = u1;
  g.v0 = v0;
  g.v1 = v1;
  if (wg_mesh_grid(f, user, &g, &m, NULL) != WG_OK) return;
  mesh_row(name, m);
}

/* What more joint/baseline LM iterations buy on the demo surface (Enneper,
 * 960 panels, 31 cubic molds): the report against the iteration cap. */
static void lm_study(void) {
  static const int caps[] = {-1, 10, 20, 30, 50, 100, 200};
  double s = 7.5;
  wg_grid_options g;
  int q;
  memset(&g, 0, sizeof g);
  g.nu = 33;
  g.nv = 31;
  g.u0 = g.v0 = -1.1;
  g.u1 = g.v1 = 1.1;
  printf("== joint LM cap on the demo surface: cap, iterations (status), "
         "gap median (max) mm, kink median (max) deg, cost; baseline the "
         "same; seconds joint, baseline\n");
  for (q = 0; q < 7; q++) {
    wg_mesh *m = NULL;
    wg_panel_options o;
    wg_panel_result *r = NULL;
    if (wg_mesh_grid(enneper, &s, &g, &m, NULL) != WG_OK) return;
    memset(&o, 0, sizeof o);
    o.max_iterations = caps[q];
    if (wg_panel_solve(m, &o, &r, NULL) == WG_OK) {
      printf("  cap %4d  it %4d (%d)  %6.4f (%6.4f) mm  %6.4f (%6.4f) deg  "
             "cost %.6g | base %6.4f (%6.4f) mm  %6.4f (%6.4f) deg  cost "
             "%.6g | %5.1f s %5.1f s\n",
             caps[q], r->lm_iterations, (int)r->lm_status,
             1e3 * r->report.gap_median, 1e3 * r->report.gap_max,
             r->report.kink_median_deg, r->report.kink_max_deg,
             r->report.cost, 1e3 * r->baseline.gap_median,
             1e3 * r->baseline.gap_max, r->baseline.kink_median_deg,
             r->baseline.kink_max_deg, r->baseline.cost, r->seconds_joint,
             r->seconds_baseline);
      fflush(stdout);
    }
    wg_panel_result_free(r);
    wg_mesh_free(m);
  }
}

/* A shared external mesh, scaled to 30 m across (it is in other units). */
static void shared_row(const char *name, const char *file) {
  char path[512];
  const char *root = getenv("WG_SHARED");
  wg_mesh *m = NULL;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, w;
  int i, d;
  snprintf(path, sizeof path, "%s/data/meshes/%s",
           root && *root ? root : "../shared", file);
  if (wg_mesh_read_file(path, NULL, &m, NULL) != WG_OK) {
    printf("  %-22s (skipped: %s not found)\n", name, path);
    return;
  }
  for (i = 0; i < m->num_vertices; i++)
    for (d = 0; d < 3; d++) {
      if (m->positions[3 * i + d] < lo[d]) lo[d] = m->positions[3 * i + d];
      if (m->positions[3 * i + d] > hi[d]) hi[d] = m->positions[3 * i + d];
    }
  w = hi[0] - lo[0] > hi[1] - lo[1] ? hi[0] - lo[0] : hi[1] - lo[1];
  for (i = 0; i < 3 * m->num_vertices; i++) m->positions[i] *= 30.0 / w;
  mesh_row(name, m);
}

/* One row of the scale study: the freeform roof with about n panels, nu x
 * nv with nu : nv = 16 : 15 (960 = 32 x 30, 3840, 15360 exactly) over
 * 30 x 30 m. */
static void scale_row(int n) {
  int nu = (int)floor(sqrt(n * 16.0 / 15.0) + 0.5), nv = n / nu;
  wg_grid_options g;
  wg_mesh *m = NULL;
  wg_panel_options o;
  wg_panel_result *r = NULL;
  struct rusage ru;
  double t0;
  memset(&g, 0, sizeof g);
  g.nu = nu + 1;
  g.nv = nv + 1;
  g.u0 = g.v0 = -15;
  g.u1 = g.v1 = 15;
  if (wg_mesh_grid(freeform, NULL, &g, &m, NULL) != WG_OK) return;
  memset(&o, 0, sizeof o);
  t0 = wg__seconds();
  if (wg_panel_solve(m, &o, &r, NULL) == WG_OK) {
    getrusage(RUSAGE_SELF, &ru);
    printf("  %7d %4d  it %3d %-14s cost %10.6g  gap %.4f (%.4f) mm  kink "
           "%.4f (%.4f) deg | setup+cluster %5.1f s  per-cluster %5.1f s  "
           "joint %6.1f s  baseline %6.1f s  total %6.1f s  peak %5ld MB\n",
           r->num_panels, r->num_molds, r->lm_iterations,
           wg_lm_stop_string(r->lm_stop), r->report.cost,
           1e3 * r->report.gap_median, 1e3 * r->report.gap_max,
           r->report.kink_median_deg, r->report.kink_max_deg,
           r->seconds_setup + r->seconds_cluster, r->seconds_initial,
           r->seconds_joint, r->seconds_baseline, wg__seconds() - t0,
           ru.ru_maxrss / 1024);
    fflush(stdout);
  }
  wg_panel_result_free(r);
  wg_mesh_free(m);
}

static void scale_study(int argc, char **argv) {
  static const int sizes[] = {960, 3840, 15360};
  int k;
  printf("\n== scale: freeform roof 30 m, defaults (ceil(sqrt(N)) cubic "
         "molds, baseline included): panels molds iterations stop cost, "
         "Table-1 row, seconds per stage, peak RSS\n");
  if (argc > 0)
    for (k = 0; k < argc; k++) scale_row(atoi(argv[k]));
  else
    for (k = 0; k < 3; k++) scale_row(sizes[k]);
}

int main(int argc, char **argv) {
  double s = 7.5;
  int quick = argc > 1 && strcmp(argv[1], "--quick") == 0;
  int only = argc > 1 && strcmp(argv[1], "--cluster") == 0;
  if (argc > 1 && strcmp(argv[1], "--lm") == 0) {
    lm_study();
    return 0;
  }
  if (argc > 1 && strcmp(argv[1], "--scale") == 0) {
    scale_study(argc - 2, argv + 2);
    return 0;
  }
  printf("== clustering (seconds are wall-clock)\n");
  if (!quick) {
    bench_cluster(1000000, 1000, 1, 1);
    bench_cluster(1000000, 1000, 2, 1);
    bench_cluster(1000000, 1000, 0, 1);
  }
  bench_cluster(100000, 317, 0, 0);
  if (only) return 0;
  printf("\n== Table 1 with ceil(sqrt(N)) cubic molds: molds panels "
         "median (max) gap, median (max) kink; baseline = one mold per "
         "panel; init = before the joint fit; seam samples; seconds\n");
  printf("  paper Fig. 6(a)            30    960   2.300 (54.400) mm  0.549 "
         "(12.954) deg\n");
  printf("  paper Fig. 7(a)            20    480   2.900 (28.000) mm  0.438 "
         "( 3.536) deg\n");
  table_row("Enneper 30 m", enneper, &s, 33, 31, -1.1, 1.1, -1.1, 1.1);
  table_row("Enneper 30 m", enneper, &s, 25, 21, -1.1, 1.1, -1.1, 1.1);
  table_row("tube r=4 m, 32 m long", tube, NULL, 41, 25, -16, 16, 0, PI);
  table_row("tube r=4 m, 32 m long", tube, NULL, 31, 17, -16, 16, 0, PI);
  table_row("freeform (not W.)", freeform, NULL, 33, 31, -15, 15, -15, 15);
  table_row("freeform (not W.)", freeform, NULL, 25, 21, -15, 15, -15, 15);
  shared_row("enneper2.obj (shared)", "enneper2.obj");
  shared_row("YasIsland.off (not W.)", "YasIsland.off");
  if (!quick) scale_study(0, NULL);
  return 0;
}
