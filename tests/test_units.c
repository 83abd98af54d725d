/* Every pipeline is invariant under a change of unit: the same mesh scaled
 * by 1e-3, 0.37, 1 and 1e3 gives the same curvature times the scale, the
 * same panel labels, the same gaps over the scale and the same kinks, and
 * the same bend (relative isometry errors, positions over the scale).
 * The expected values are the unit-scale run's own figures: a solver that
 * uses an absolute tolerance, step or ridge somewhere gives a different
 * answer at another scale (before the panel section solved on a mesh
 * scaled to its mean edge, 0.001 gave a median kink of 13.7 deg against
 * 0.91 deg in metres on the 30-panel surface below). */
#include "wgtest.h"

static const double scales[] = {1e-3, 0.37, 1e3};
#define NSCALES (int)(sizeof scales / sizeof scales[0])

static void enneper(double u, double v, void *user, double o[3]) {
  (void)user;
  o[0] = 3 * (u - u * u * u / 3 + u * v * v);
  o[1] = 3 * (v - v * v * v / 3 + v * u * u);
  o[2] = 3 * (u * u - v * v);
}

static void bump(double u, double v, void *user, double o[3]) {
  (void)user;
  o[0] = u;
  o[1] = v;
  o[2] = 0.4 * exp(-(u * u + 0.5 * v * v)) + 0.1 * u * v;
}

static wg_mesh *grid(wg_surface_fn f, int nu, int nv, double a) {
  return wgt_grid(f, NULL, nu, nv, -a, a, -a, a, 0, 0);
}

static void scale_mesh(wg_mesh *m, double s) {
  int i;
  for (i = 0; i < 3 * m->num_vertices; i++) m->positions[i] *= s;
}

/* |a - b| <= tol max(|a|, |b|, floor) */
static int rel_close(double a, double b, double tol, double floor) {
  double m = fabs(a) > fabs(b) ? fabs(a) : fabs(b);
  if (m < floor) m = floor;
  return fabs(a - b) <= tol * m;
}

static void test_curvature_units(void) {
  wg_mesh *m = grid(bump, 15, 13, 1.5);
  wg_curvature *c0 = NULL, *c = NULL;
  int k, i;
  CHECK(m != NULL);
  if (!m) return;
  CHECK_STATUS(wg_curvature_vertices(m, NULL, &c0, NULL), WG_OK);
  for (k = 0; k < NSCALES && c0; k++) {
    double s = scales[k], worst = 0;
    scale_mesh(m, s);
    CHECK_STATUS(wg_curvature_vertices(m, NULL, &c, NULL), WG_OK);
    for (i = 0; c && i < c->count; i++) {
      double d1 = fabs(c->k1[i] * s - c0->k1[i]), d2 = fabs(c->k2[i] * s - c0->k2[i]);
      if (d1 > worst) worst = d1;
      if (d2 > worst) worst = d2;
    }
    /* curvatures here are about 0.1-1 per unit length */
    CHECKF(worst <= 1e-9, "curvature at scale %g: k s differs by %g", s,
           worst);
    wg_curvature_free(c);
    c = NULL;
    scale_mesh(m, 1.0 / s);
  }
  wg_curvature_free(c0);
  wg_mesh_free(m);
}

/* The paneling of a 30-panel surface with paraboloid molds: its joint fit
 * converges (cost test), so the figures must agree to 1e-6. */
static void test_panel_units(void) {
  wg_mesh *m = wgt_grid(enneper, NULL, 7, 6, -1, 1, -1, 1, 0, 0);
  wg_panel_options o;
  wg_panel_result *r0 = NULL, *r = NULL;
  int k, p, iters_equal = 1;
  char fig[256];
  CHECK(m != NULL);
  if (!m) return;
  memset(&o, 0, sizeof o);
  o.shape = WG_MOLD_PARABOLOID;
  o.max_iterations = 400;
  o.skip_baseline = 1;
  CHECK_STATUS(wg_panel_solve(m, &o, &r0, NULL), WG_OK);
  if (!r0) {
    wg_mesh_free(m);
    return;
  }
  CHECK(wg_lm_stop_converged(r0->lm_stop));
  fig[0] = '\0';
  for (k = 0; k < NSCALES; k++) {
    double s = scales[k];
    int same = 1;
    scale_mesh(m, s);
    CHECK_STATUS(wg_panel_solve(m, &o, &r, NULL), WG_OK);
    scale_mesh(m, 1.0 / s);
    if (!r) continue;
    for (p = 0; p < r->num_panels; p++) same &= r->labels[p] == r0->labels[p];
    CHECKF(same, "panel labels differ at scale %g", s);
    CHECKF(rel_close(r->report.gap_median / s, r0->report.gap_median, 1e-6, 0) &&
               rel_close(r->report.gap_max / s, r0->report.gap_max, 1e-6, 0),
           "scale %g: gaps over the scale %.10g %.10g, unit scale %.10g %.10g",
           s, r->report.gap_median / s, r->report.gap_max / s,
           r0->report.gap_median, r0->report.gap_max);
    CHECKF(rel_close(r->report.kink_median_deg, r0->report.kink_median_deg,
                     1e-6, 0) &&
               rel_close(r->report.kink_max_deg, r0->report.kink_max_deg,
                         1e-6, 0),
           "scale %g: kinks %.10g %.10g deg, unit scale %.10g %.10g", s,
           r->report.kink_median_deg, r->report.kink_max_deg,
           r0->report.kink_median_deg, r0->report.kink_max_deg);
    CHECKF(rel_close(r->report.cost, r0->report.cost, 1e-6, 0) &&
               rel_close(r->initial.cost, r0->initial.cost, 1e-6, 0),
           "scale %g: cost %.10g (initial %.10g), unit scale %.10g (%.10g)",
           s, r->report.cost, r->initial.cost, r0->report.cost,
           r0->initial.cost);
    CHECKF(rel_close(r->coeffs[0] * s, r0->coeffs[0], 1e-5, 1e-3) &&
               rel_close(r->translation[0] / s, r0->translation[0], 1e-5,
                         1e-3) &&
               rel_close(r->tol_gap / s, r0->tol_gap, 1e-12, 0),
           "scale %g: mold or placement not rescaled (c_xx %g, t_x %g)", s,
           r->coeffs[0] * s, r->translation[0] / s);
    CHECK(wg_lm_stop_converged(r->lm_stop));
    if (r->lm_iterations != r0->lm_iterations) iters_equal = 0;
    snprintf(fig + strlen(fig), sizeof fig - strlen(fig), "%s%d at %g",
             k ? ", " : "", r->lm_iterations, s);
    wg_panel_result_free(r);
    r = NULL;
  }
  /* the solve runs on the mesh over its mean edge, so the units differ by
     rounding only (with the power of two nearest the mean edge instead,
     the counts were 59 at 1 against 60, 59 and 56) */
  CHECK_NAMED(iters_equal, "units_panel_iterations",
              "joint fit iterations %d at scale 1 against %s",
              r0->lm_iterations, fig);
  wg_panel_result_free(r0);
  wg_mesh_free(m);
}

/* A bend of a 9 x 9 bump with two soft corner handles lifted. */
static void test_bend_units(void) {
  wg_mesh *m = grid(bump, 9, 9, 1.0);
  double *x0 = NULL;
  int k, it0 = 0, nv;
  wg_isometry_error e0;
  memset(&e0, 0, sizeof e0);
  char fig[256];
  int iters_equal = 1;
  CHECK(m != NULL);
  if (!m) return;
  nv = m->num_vertices;
  x0 = (double *)malloc(sizeof(double) * 3 * (size_t)nv);
  fig[0] = '\0';
  for (k = -1; k < NSCALES && x0; k++) {
    double s = k < 0 ? 1.0 : scales[k], worst = 0;
    wg_handle h[2];
    wg_bend *b = NULL;
    wg_bend_report rep;
    const double *x;
    int i;
    scale_mesh(m, s);
    memset(h, 0, sizeof h);
    h[0].vertex = 0;
    h[1].vertex = nv - 1;
    for (i = 0; i < 3; i++) {
      h[0].target[i] = m->positions[i];
      h[1].target[i] = m->positions[3 * (nv - 1) + i];
    }
    h[0].target[2] += 0.15 * s;
    h[1].target[2] += 0.15 * s;
    CHECK_STATUS(wg_bend_create(m, h, 2, NULL, &b, NULL), WG_OK);
    if (b && wg_bend_solve(b, &rep, NULL) == WG_OK) {
      x = wg_bend_positions(b);
      if (k < 0) {
        memcpy(x0, x, sizeof(double) * 3 * (size_t)nv);
        e0 = rep.error;
        it0 = rep.iterations;
      } else {
        for (i = 0; i < 3 * nv; i++)
          if (fabs(x[i] / s - x0[i]) > worst) worst = fabs(x[i] / s - x0[i]);
        CHECKF(worst <= 1e-6, "bend at scale %g: positions over the scale "
                              "differ by %g (mesh size 2)",
               s, worst);
        CHECKF(rel_close(rep.error.diag_rel_max, e0.diag_rel_max, 1e-4, 1e-9),
               "bend at scale %g: diag_rel_max %g, unit scale %g", s,
               rep.error.diag_rel_max, e0.diag_rel_max);
        if (rep.iterations != it0) iters_equal = 0;
        snprintf(fig + strlen(fig), sizeof fig - strlen(fig), "%s%d at %g",
                 k ? ", " : "", rep.iterations, s);
      }
    } else {
      CHECKF(0, "bend at scale %g failed", s);
    }
    wg_bend_free(b);
    scale_mesh(m, 1.0 / s);
  }
  CHECKF(iters_equal, "bend iterations %d at scale 1 against %s", it0, fig);
  free(x0);
  wg_mesh_free(m);
}

int main(void) {
  test_curvature_units();
  test_panel_units();
  test_bend_units();
  return wgt_summary();
}
