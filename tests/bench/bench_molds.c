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
 * at N = 31^2 = 961, 63^2 = 3969 and 99^2 = 9801 quad panels (usage:
 * bench_molds [MAXGRID], default 100), for three targets at every seam
 * sample:
 *   fixed      largest gap 5 mm and kink 2 deg; 2 mm and 1 deg
 *   matched    2 mm and 1 deg at 961 panels, scaled with the panel size h
 *              as gap ~ h^2 and kink ~ h: a panel of size h on a mold
 *              whose curvature is off by dk opens gaps of about dk h^2 / 16
 *              and kinks of about dk h / 2, so this target asks the same
 *              curvature resolution dk at every N. The premise in its own
 *              terms: a one-parameter family of shapes (a Weingarten
 *              surface) needs about L / dk molds, a two-parameter one
 *              (freeform) about A / dk^2, whatever N is.
 * Prints the molds found against sqrt(N), the probes and the time; writes
 * build/bench_molds.svg and build/bench_molds.png (molds against N, the
 * fixed 2 mm and the matched target, log-log; a target not met even by
 * one mold per panel is plotted at N).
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

/* The search on m; returns the molds found, or N when none met (even
 * one mold per panel misses the target). */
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
  return q.met ? q.molds : m->num_faces;
}

#define NSIZES 3
#define NTARGETS 3
static const char *names[3] = {"Enneper", "tube", "freeform"};
static double ns[NSIZES], molds[NTARGETS][3][NSIZES];

/* The searches at one size n x n for every target. */
static void size_rows(int s, int n, double *amp) {
  static const double gaps[NTARGETS] = {0.005, 0.002, 0.002};
  static const double kinks[NTARGETS] = {2.0, 1.0, 1.0};
  wg_mesh *w = grid(enneper, NULL, n, -1.1, 1.1, -1.1, 1.1);
  wg_mesh *t = grid(tube, NULL, n, -16, 16, 0, PI);
  wg_mesh *f = NULL;
  double kw = k95(w), h = 31.0 / (n - 1), secs; /* h over the 961's */
  int i, k;
  /* the freeform's amplitude: curvature scales about linearly with it */
  for (i = 0; i < 3; i++) {
    double kf;
    wg_mesh_free(f);
    f = grid(freeform, amp, n, -15, 15, -15, 15);
    kf = k95(f);
    if (kf > 0) *amp *= kw / kf;
  }
  wg_mesh_free(f);
  f = grid(freeform, amp, n, -15, 15, -15, 15);
  ns[s] = w->num_faces;
  for (k = 0; k < NTARGETS; k++) {
    gap_tol = gaps[k] * (k == 2 ? h * h : 1);
    kink_tol = kinks[k] * (k == 2 ? h : 1);
    if (k == 2 && h == 1) { /* the fixed 2 mm target at this size */
      for (i = 0; i < 3; i++) molds[k][i][s] = molds[1][i][s];
      continue;
    }
    printf("== %d panels, %s: largest gap %.3g mm and largest kink %.3g deg "
           "(every seam sample), cubic molds, no baseline\n", w->num_faces,
           k == 2 ? "matched" : "fixed", 1e3 * gap_tol, kink_tol);
    molds[k][0][s] = row(names[0], w, &secs);
    molds[k][1][s] = row(names[1], t, &secs);
    molds[k][2][s] = row(names[2], f, &secs);
  }
  wg_mesh_free(w);
  wg_mesh_free(t);
  wg_mesh_free(f);
}

/* Molds against N for the fixed 2 mm target and the matched one, with
 * sqrt(N): series into sr (7). */
static int plot_series(wg_plot_series *sr, int used, double *sq) {
  static const char *lab[2][3] = {{"Enneper, 2 mm / 1 deg", "tube, 2 mm / 1 deg",
                                   "freeform, 2 mm / 1 deg"},
                                  {"Enneper, matched", "tube, matched",
                                   "freeform, matched"}};
  int i, k, c = 0;
  memset(sr, 0, 7 * sizeof *sr);
  for (i = 0; i < used; i++) sq[i] = sqrt(ns[i]);
  for (k = 0; k < 2; k++)
    for (i = 0; i < 3; i++, c++) {
      sr[c].x = ns;
      sr[c].y = molds[k + 1][i];
      sr[c].n = used;
      sr[c].label = lab[k][i];
    }
  sr[c].x = ns;
  sr[c].y = sq;
  sr[c].n = used;
  sr[c].label = "sqrt(N)";
  return c + 1;
}

static void write_plots(int used) {
  wg_plot_series sr[7];
  wg_plot_options o;
  double sq[NSIZES];
  size_t len = 0;
  char *svg;
  wg_image *img = NULL;
  int nsr = plot_series(sr, used, sq);
  memset(&o, 0, sizeof o);
  o.title = "molds needed: gap <= 2 mm and kink <= 1 deg, and matched (not met: at N)";
  o.log_x = o.log_y = 1;
  o.x_label = "panels N";
  o.y_label = "molds";
  if (wg_plot_lines_svg(800, 500, sr, nsr, &o, NULL, 0, &len, NULL) == WG_OK &&
      (svg = (char *)malloc(len + 1)) != NULL) {
    FILE *fp = fopen("build/bench_molds.svg", "wb");
    wg_plot_lines_svg(800, 500, sr, nsr, &o, svg, len + 1, &len, NULL);
    if (fp) {
      fwrite(svg, 1, len, fp);
      fclose(fp);
      printf("wrote build/bench_molds.svg\n");
    }
    free(svg);
  }
  if (wg_image_create(800, 500, NULL, &img, NULL) == WG_OK &&
      wg_plot_lines(img, sr, nsr, &o, NULL) == WG_OK &&
      wg_image_write_png(img, NULL, "build/bench_molds.png", NULL) == WG_OK)
    printf("wrote build/bench_molds.png\n");
  wg_image_free(img);
}

int main(int argc, char **argv) {
  int maxg = argc > 1 ? atoi(argv[1]) : 100, sizes[NSIZES] = {32, 64, 100}, s;
  double amp = 1.0;
  int used = 0;
  for (s = 0; s < NSIZES && sizes[s] <= maxg; s++) {
    size_rows(s, sizes[s], &amp);
    used = s + 1;
  }
  if (used > 0) write_plots(used);
  return 0;
}
