/* bench_molds - the paper's premise, measured (issue 15, item 3): at equal
 * tolerances and sizes, how many molds a Weingarten surface needs against
 * a freeform surface of the same curvature range (wg_panel_fewest_molds).
 *
 * Surfaces, about 30 m across:
 *   Enneper   minimal (H = 0): Weingarten
 *   tube      one principal curvature constant (1/4 m): Weingarten
 *   freeform  a height field of bumps whose (k1, k2) fill a 2-D region,
 *             its amplitude scaled so that the 95th percentile of
 *             max(|k1|, |k2|) over the faces equals Enneper's
 * at N = 31^2 = 961 and 63^2 = 3969 quad panels (usage: bench_molds
 * [MAXGRID], default 64), for two targets at every seam sample: largest
 * gap 2 mm and kink 1 deg, and 5 mm and 2 deg. Prints the molds found
 * against sqrt(N), the probes and the time; writes build/bench_molds.svg
 * (molds against N, the 2 mm target; 0: none met).
 * Not a test: prints figures, asserts nothing. */
#define WEINGARTEN_IMPLEMENTATION
#include "../../weingarten.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double PI = 3.14159265358979323846;

static void enneper(double u, double v, void *user, double o[3]) {
  (void)user;
  o[0] = 12.0 * (u - u * u * u / 3 + u * v * v);
  o[1] = 12.0 * (v - v * v * v / 3 + v * u * u);
  o[2] = 12.0 * (u * u - v * v);
}
static void tube(double u, double v, void *user, double o[3]) {
  double cx = u, cy = 5 * sin(u / 6), tx = 1, ty = 5.0 / 6 * cos(u / 6);
  double l = sqrt(tx * tx + ty * ty), nx = -ty / l, ny = tx / l, rr = 4;
  (void)user;
  o[0] = cx + rr * cos(v) * nx;
  o[1] = cy + rr * cos(v) * ny;
  o[2] = rr * sin(v);
}
static void freeform(double u, double v, void *user, double o[3]) {
  double a = *(const double *)user;
  o[0] = u;
  o[1] = v;
  o[2] = a * (3.0 * sin(u / 5.0) * cos(v / 7.0) +
              2.0 * exp(-((u - 5) * (u - 5) + (v + 4) * (v + 4)) / 30.0) +
              1.5 * sin((u + v) / 3.0) * cos((u - 2 * v) / 11.0));
}

static int cmp_d(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* The 95th percentile of max(|k1|, |k2|) over the faces. */
static double k95(const wg_mesh *m) {
  wg_curvature *c = NULL;
  double *v, r = 0;
  int f;
  if (wg_curvature_faces(m, NULL, &c, NULL) != WG_OK) return 0;
  v = (double *)malloc(sizeof(double) * (size_t)c->count);
  for (f = 0; f < c->count; f++)
    v[f] = fabs(c->k1[f]) > fabs(c->k2[f]) ? fabs(c->k1[f]) : fabs(c->k2[f]);
  qsort(v, (size_t)c->count, sizeof(double), cmp_d);
  r = v[(int)(0.95 * (c->count - 1))];
  free(v);
  wg_curvature_free(c);
  return r;
}

static wg_mesh *grid(wg_surface_fn f, void *user, int n, double u0, double u1,
                     double v0, double v1) {
  wg_grid_options g;
  wg_mesh *m = NULL;
  memset(&g, 0, sizeof g);
  g.nu = g.nv = n;
  g.u0 = u0;
  g.u1 = u1;
  g.v0 = v0;
  g.v1 = v1;
  wg_mesh_grid(f, user, &g, &m, NULL);
  return m;
}

static double gap_tol = 0.002, kink_tol = 1.0;

/* The search on m; returns the molds found (0: none met). */
static int row(const char *name, wg_mesh *m, double *secs) {
  wg_molds_search_options o;
  wg_molds_search_report q;
  wg_panel_result *r = NULL;
  wg_error e;
  memset(&o, 0, sizeof o);
  o.gap_tol = gap_tol;
  o.kink_tol_deg = kink_tol;
  o.panel.skip_baseline = 1;
  if (wg_panel_fewest_molds(m, &o, &r, &q, &e) != WG_OK) {
    printf("  %-10s %5d panels: failed: %s\n", name, m->num_faces, e.what);
    return -1;
  }
  printf("  %-10s %5d panels  sqrt(N) %5.1f  k95 %.3f 1/m  molds %5d%s  "
         "(gap %.2f mm, kink %.3f deg; %d probes + %d full, %.1f s)\n", name,
         m->num_faces, sqrt((double)m->num_faces), k95(m), q.molds,
         q.met ? "" : " NOT MET", 1e3 * q.gap, q.kink_deg, q.probes,
         q.full_fits, q.seconds);
  fflush(stdout);
  *secs = q.seconds;
  wg_panel_result_free(r);
  return q.met ? q.molds : 0;
}

int main(int argc, char **argv) {
  int maxg = argc > 1 ? atoi(argv[1]) : 64, sizes[2] = {32, 64}, s, i;
  double ns[2], molds[3][2], secs, amp = 1.0;
  const char *names[3] = {"Enneper", "tube", "freeform"};
  int used = 0;
  int target;
  for (target = 1; target >= 0; target--) {
  gap_tol = target ? 0.005 : 0.002;
  kink_tol = target ? 2.0 : 1.0;
  printf("== molds needed for a largest gap of %g mm and a largest kink of %g "
         "deg (every seam sample), cubic molds, no baseline\n", 1e3 * gap_tol,
         kink_tol);
  for (s = 0; s < 2 && sizes[s] <= maxg; s++) {
    int n = sizes[s];
    wg_mesh *w = grid(enneper, NULL, n, -1.1, 1.1, -1.1, 1.1);
    wg_mesh *t = grid(tube, NULL, n, -16, 16, 0, PI);
    wg_mesh *f = NULL;
    double kw = k95(w);
    /* the freeform's amplitude: curvature scales about linearly with it */
    for (i = 0; i < 3; i++) {
      double kf;
      wg_mesh_free(f);
      f = grid(freeform, &amp, n, -15, 15, -15, 15);
      kf = k95(f);
      if (kf > 0) amp *= kw / kf;
    }
    wg_mesh_free(f);
    f = grid(freeform, &amp, n, -15, 15, -15, 15);
    ns[s] = w->num_faces;
    molds[0][s] = row(names[0], w, &secs);
    molds[1][s] = row(names[1], t, &secs);
    molds[2][s] = row(names[2], f, &secs);
    used = s + 1;
    wg_mesh_free(w);
    wg_mesh_free(t);
    wg_mesh_free(f);
  }
  }
  if (used > 0) {
    wg_plot_series sr[4];
    wg_plot_options o;
    double sq[2];
    size_t len = 0;
    char *svg;
    memset(sr, 0, sizeof sr);
    memset(&o, 0, sizeof o);
    for (i = 0; i < used; i++) sq[i] = sqrt(ns[i]);
    for (i = 0; i < 3; i++) {
      sr[i].x = ns;
      sr[i].y = molds[i];
      sr[i].n = used;
      sr[i].label = names[i];
    }
    sr[3].x = ns;
    sr[3].y = sq;
    sr[3].n = used;
    sr[3].label = "sqrt(N)";
    o.title = "molds for gap <= 2 mm and kink <= 1 deg (0: none met)";
    o.x_label = "panels N";
    o.y_label = "molds";
    if (wg_plot_lines_svg(800, 500, sr, 4, &o, NULL, 0, &len, NULL) == WG_OK &&
        (svg = (char *)malloc(len + 1)) != NULL) {
      FILE *fp = fopen("build/bench_molds.svg", "wb");
      wg_plot_lines_svg(800, 500, sr, 4, &o, svg, len + 1, &len, NULL);
      if (fp) {
        fwrite(svg, 1, len, fp);
        fclose(fp);
        printf("wrote build/bench_molds.svg\n");
      }
      free(svg);
    }
  }
  return 0;
}
