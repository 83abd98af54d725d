/* Tests of section 7 (panel), part 2: molds, seam measures, the pipeline. */
#include "wgtest.h"

static const double PI = 3.14159265358979323846;

static void rot_x(double th, double *R) { /* row-major */
  memset(R, 0, 9 * sizeof(double));
  R[0] = 1;
  R[4] = cos(th);
  R[5] = -sin(th);
  R[7] = sin(th);
  R[8] = cos(th);
}

/* Mold heights and gradients against the polynomial written out. */
static void test_mold_eval(void) {
  double c[7] = {0.3, -0.2, 0.1, 0.05, -0.04, 0.03, 0.02}, g[2];
  double x = 0.7, y = -0.4;
  double z = 0.3 * x * x - 0.2 * x * y + 0.1 * y * y + 0.05 * x * x * x -
             0.04 * x * x * y + 0.03 * x * y * y + 0.02 * y * y * y;
  double gx = 0.6 * x - 0.2 * y + 0.15 * x * x - 0.08 * x * y + 0.03 * y * y;
  double gy = -0.2 * x + 0.2 * y - 0.04 * x * x + 0.06 * x * y + 0.06 * y * y;
  CHECK_NEAR(wg_mold_eval(WG_MOLD_CUBIC, c, x, y, g), z, 1e-15);
  CHECK_NEAR(g[0], gx, 1e-15);
  CHECK_NEAR(g[1], gy, 1e-15);
  CHECK_NEAR(wg_mold_eval(WG_MOLD_PARABOLOID, c, x, y, NULL),
             0.3 * x * x - 0.2 * x * y + 0.1 * y * y, 1e-15);
  CHECK_NEAR(wg_mold_eval(WG_MOLD_DEFAULT, c, x, y, NULL), z, 1e-15);
}

/* Hand-built pairs of panels with known gap and kink. */
static void test_seam_measure(void) {
  double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, Ra[9], Rb[9];
  double zero[7] = {0, 0, 0, 0, 0, 0, 0}, ta[3] = {0, 0, 0}, tb[3];
  double p[3], gap, kink, a = 0.25, d = 0.6, c[7] = {0, 0, 0, 0, 0, 0, 0};
  /* parallel planes 7 mm apart */
  tb[0] = 0; tb[1] = 0; tb[2] = 0.007;
  p[0] = 0.3; p[1] = -0.2; p[2] = 0.001;
  wg_mold_seam_measure(WG_MOLD_CUBIC, zero, I, ta, zero, I, tb, p, &gap,
                       &kink);
  CHECK_NEAR(gap, 0.007, 1e-15);
  CHECK_NEAR(kink, 0, 1e-15);
  /* planes through the x axis tilted by +-th/2: no gap on the seam, kink th */
  rot_x(0.05, Ra);
  rot_x(-0.05, Rb);
  tb[2] = 0;
  p[0] = 0.4; p[1] = 0; p[2] = 0;
  wg_mold_seam_measure(WG_MOLD_PARABOLOID, zero, Ra, ta, zero, Rb, tb, p,
                       &gap, &kink);
  CHECK_NEAR(gap, 0, 1e-15);
  CHECK_NEAR(kink, 0.1, 1e-14);
  /* the same paraboloid z = a x^2 twice, the second shifted by d along x:
     they cross at x = d/2 with slopes +-a d, so the kink is 2 atan(a d) */
  c[0] = a;
  tb[0] = d; tb[1] = 0; tb[2] = 0;
  p[0] = d / 2; p[1] = 0.1; p[2] = a * d * d / 4;
  wg_mold_seam_measure(WG_MOLD_PARABOLOID, c, I, ta, c, I, tb, p, &gap,
                       &kink);
  CHECK_NEAR(gap, 0, 1e-15);
  CHECK_NEAR(kink, 2 * atan(a * d), 1e-14);
  /* a paraboloid turned half round its axis is the same surface */
  c[1] = 0.1;
  c[2] = -0.3;
  memset(Rb, 0, sizeof Rb);
  Rb[0] = -1; Rb[4] = -1; Rb[8] = 1;
  tb[0] = 0;
  p[0] = 0.2; p[1] = 0.3; p[2] = 0.5;
  wg_mold_seam_measure(WG_MOLD_PARABOLOID, c, I, ta, c, Rb, ta, p, &gap,
                       &kink);
  CHECK_NEAR(gap, 0, 1e-15);
  CHECK_NEAR(kink, 0, 1e-7);
  /* a plane and a plane lifted by e and tilted by th about the y axis,
     measured at b's origin: a's foot (0,0,0) is e cos(th) from b, b's
     foot (0,0,e) is e from a */
  {
    double th = 0.2, e = 0.01;
    memset(Rb, 0, sizeof Rb);
    Rb[0] = cos(th); Rb[2] = sin(th); Rb[4] = 1; Rb[6] = -sin(th);
    Rb[8] = cos(th);
    tb[0] = 0; tb[1] = 0; tb[2] = e;
    p[0] = 0; p[1] = 0; p[2] = e;
    wg_mold_seam_measure(WG_MOLD_CUBIC, zero, I, ta, zero, Rb, tb, p, &gap,
                         &kink);
    CHECK_NEAR(gap, 0.5 * e * (1 + cos(th)), 1e-15);
    CHECK_NEAR(kink, th, 1e-14);
  }
}

/* ---- meshes -------------------------------------------------------------- */
static void enneper(double u, double v, void *user, double o[3]) {
  double s = *(const double *)user;
  o[0] = s * (u - u * u * u / 3 + u * v * v);
  o[1] = s * (v - v * v * v / 3 + v * u * u);
  o[2] = s * (u * u - v * v);
}
/* surface of revolution (outward normal): rho = 3 + cos v, z = 2 v */
static void vase(double u, double v, void *user, double o[3]) {
  double r = 3 + cos(v);
  (void)user;
  o[0] = r * cos(u);
  o[1] = r * sin(u);
  o[2] = 2 * v;
}
static void plane(double u, double v, void *user, double o[3]) {
  (void)user;
  o[0] = u + 0.1 * v;
  o[1] = v;
  o[2] = 0.3 * u - 0.2 * v;
}
static void sphere(double u, double v, void *user, double o[3]) {
  double R = *(const double *)user;
  o[0] = R * cos(v) * cos(u);
  o[1] = R * cos(v) * sin(u);
  o[2] = R * sin(v);
}

static wg_mesh *grid(wg_surface_fn f, void *user, int nu, int nv, double u0,
                     double u1, double v0, double v1, int periodic_u) {
  return wgt_grid(f, user, nu, nv, u0, u1, v0, v1, periodic_u, 0);
}

/* A plane is paneled exactly by flat molds: no gap, no kink. */
static void test_plane(void) {
  wg_mesh *m = grid(plane, NULL, 6, 5, 0, 5, 0, 4, 0);
  wg_panel_options o;
  wg_panel_result *r = NULL;
  memset(&o, 0, sizeof o);
  if (!m) {
    CHECK(m != NULL);
    return;
  }
  CHECK_STATUS(wg_panel_solve(m, &o, &r, NULL), WG_OK);
  if (r) {
    CHECK(r->num_panels == 20 && r->num_molds == 5);
    CHECK(r->report.gap_max < 1e-9 && r->report.kink_max_deg < 1e-6);
    CHECK(r->initial.gap_max < 1e-9 && r->baseline.gap_max < 1e-9);
    CHECK(r->report.ref_max < 1e-9);
    /* about 10 seam samples per panel */
    CHECKF(r->num_seam_samples >= 8 * 20 && r->num_seam_samples <= 12 * 20,
           "%d seam samples", r->num_seam_samples);
  }
  wg_panel_result_free(r);
  wg_mesh_free(m);
}

/* Features follow the header's sign convention: a sphere of radius 4
 * with outward normals has k1 = k2 = 1/4. */
static void test_features_sphere(void) {
  double R = 4;
  wg_mesh *m = grid(sphere, &R, 9, 7, 0, 1.2, -0.5, 0.5, 0);
  wg_panel_options o;
  wg_panel_result *r = NULL;
  int p, ok = 1;
  double worst = 0;
  memset(&o, 0, sizeof o);
  o.max_iterations = -1;
  o.skip_baseline = 1;
  if (!m) {
    CHECK(m != NULL);
    return;
  }
  CHECK_STATUS(wg_panel_solve(m, &o, &r, NULL), WG_OK);
  if (r) {
    for (p = 0; p < r->num_panels; p++) {
      double e1 = fabs(r->features[2 * p] - 0.25),
             e2 = fabs(r->features[2 * p + 1] - 0.25);
      if (e1 > worst) worst = e1;
      if (e2 > worst) worst = e2;
    }
    /* sign convention and scale (the estimates' accuracy is section 5's
       to test): every panel within 10%, h/R = 0.15 on this coarse patch */
    ok = worst < 0.025;
    CHECKF(ok, "sphere features off by %g", worst);
    CHECK(r->feature_dim == 2);
  }
  wg_panel_result_free(r);
  /* K alone */
  o.feature = WG_FEATURE_GAUSS;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, NULL), WG_OK);
  if (r) {
    CHECK(r->feature_dim == 1);
    CHECK_NEAR(r->features[0], 1.0 / 16, 0.1 / 16);
  }
  wg_panel_result_free(r);
  wg_mesh_free(m);
}

/* By default the features are the curvature section's per-face means of
 * k1 and k2 (K = their product for WG_FEATURE_GAUSS); given arrays are
 * taken as they are. */
static void test_features_from_curvature(void) {
  double s = 4.0, fk1[110], fk2[110];
  wg_mesh *m = grid(enneper, &s, 12, 11, -1.0, 1.0, -1.0, 1.0, 0);
  wg_curvature *cv = NULL;
  wg_panel_options o;
  wg_panel_result *r = NULL;
  int p, ok = 1;
  if (!m) {
    CHECK(m != NULL);
    return;
  }
  memset(&o, 0, sizeof o);
  o.max_iterations = -1;
  o.skip_baseline = 1;
  CHECK_STATUS(wg_curvature_faces(m, NULL, &cv, NULL), WG_OK);
  CHECK_STATUS(wg_panel_solve(m, &o, &r, NULL), WG_OK);
  if (cv && r)
    for (p = 0; p < r->num_panels; p++)
      ok &= r->features[2 * p] == cv->mean_k1[p] &&
            r->features[2 * p + 1] == cv->mean_k2[p];
  CHECK(ok);
  wg_panel_result_free(r);
  r = NULL;
  o.feature = WG_FEATURE_GAUSS;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, NULL), WG_OK);
  if (cv && r)
    for (p = 0; p < r->num_panels; p++)
      ok &= r->features[p] == cv->mean_k1[p] * cv->mean_k2[p];
  CHECK(ok);
  wg_panel_result_free(r);
  r = NULL;
  for (p = 0; p < 110; p++) {
    fk1[p] = p % 3;
    fk2[p] = -(p % 3);
  }
  o.feature = WG_FEATURE_DEFAULT;
  o.face_k1 = fk1;
  o.face_k2 = fk2;
  o.molds = 3;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, NULL), WG_OK);
  if (r) { /* three distinct feature values: three clusters, exactly */
    for (p = 0; p < 110; p++)
      ok &= r->features[2 * p] == fk1[p] &&
            r->labels[p] == r->labels[p % 3] &&
            (p < 3 || r->labels[p % 3] != r->labels[(p + 1) % 3]);
    CHECK(ok && r->cluster_spread_max == 0);
  }
  wg_panel_result_free(r);
  wg_curvature_free(cv);
  wg_mesh_free(m);
}

static int same_report(const wg_seam_report *a, const wg_seam_report *b,
                       double rel) {
  return fabs(a->gap_median - b->gap_median) <= rel * b->gap_median + 1e-12 &&
         fabs(a->gap_max - b->gap_max) <= rel * b->gap_max + 1e-12 &&
         fabs(a->kink_median_deg - b->kink_median_deg) <=
             rel * b->kink_median_deg + 1e-9 &&
         fabs(a->kink_max_deg - b->kink_max_deg) <=
             rel * b->kink_max_deg + 1e-9;
}

/* A surface of revolution paneled between its parallels: the panels of one
 * band are congruent, so one mold per band reaches the report of one mold
 * per panel. */
static void test_revolution_bands(void) {
  enum { NU = 8, NV = 5 };
  wg_mesh *m = grid(vase, NULL, NU, NV + 1, 0, 2 * PI, -0.5, 1.5, 1);
  wg_panel_options o;
  wg_panel_result *r = NULL;
  int labels[NU * NV], f;
  if (!m) {
    CHECK(m != NULL);
    return;
  }
  CHECK(m->num_faces == NU * NV);
  for (f = 0; f < NU * NV; f++) labels[f] = f / NU;
  memset(&o, 0, sizeof o);
  o.labels = labels;
  o.shape = WG_MOLD_PARABOLOID;
  o.max_iterations = 80;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, NULL), WG_OK);
  if (r) {
    CHECK(r->num_molds == NV && r->have_baseline);
    /* both solves stop on the LM's cost tolerance: the objectives agree to
       2e-5 and the medians to 2% (flat directions of the cost) */
    CHECK_NEAR(r->report.cost, r->baseline.cost, 1e-4 * r->baseline.cost);
    CHECKF(same_report(&r->report, &r->baseline, 3e-2),
           "bands: gap %.9g (%.9g) kink %.9g (%.9g); per panel: gap %.9g "
           "(%.9g) kink %.9g (%.9g)",
           r->report.gap_median, r->report.gap_max, r->report.kink_median_deg,
           r->report.kink_max_deg, r->baseline.gap_median,
           r->baseline.gap_max, r->baseline.kink_median_deg,
           r->baseline.kink_max_deg);
    CHECK(r->report.seam_samples == r->baseline.seam_samples);
    CHECK(r->baseline.molds == NU * NV);
  }
  wg_panel_result_free(r);
  /* clustering finds the bands by itself: with k = NV the clusters are
     the bands (the features of a band are equal) */
  o.labels = NULL;
  o.molds = NV;
  o.max_iterations = -1;
  o.skip_baseline = 1;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, NULL), WG_OK);
  if (r) {
    int ok = 1;
    for (f = 0; f < NU * NV; f++)
      ok &= r->labels[f] == r->labels[(f / NU) * NU];
    for (f = 1; f < NV; f++) ok &= r->labels[f * NU] != r->labels[0];
    CHECK(ok);
  }
  wg_panel_result_free(r);
  wg_mesh_free(m);
}

/* The joint fit never makes the report worse than the per-cluster fit; on
 * a Weingarten surface shared molds come close to one mold per panel. */
/* The placed panels of r (baseline: one mold per panel): a point of each
 * lies on its placed mold (1e-12), and its first corner within 3 x ref_max
 * of the reference corner. */
static void check_panel_points(const wg_panel_result *r, int baseline) {
  const wg_seam_report *rep = baseline ? &r->baseline : &r->report;
  double q[3], worst = 0, off = 0;
  int p;
  for (p = 0; p < r->num_panels; p++) {
    const double *c0 = r->corners + 3 * r->face_offsets[p];
    const double *R = (baseline ? r->baseline_rotation : r->rotation) + 9 * p;
    const double *t = (baseline ? r->baseline_translation : r->translation) + 3 * p;
    const double *cf = baseline ? r->baseline_coeffs + r->num_coeffs * p
                                : r->coeffs + r->num_coeffs * r->labels[p];
    double d[3], l[3], dd;
    int a;
    if (baseline)
      wg_panel_point_baseline(r, p, 0.3, 0.8, q);
    else
      wg_panel_point(r, p, 0.3, 0.8, q);
    for (a = 0; a < 3; a++) d[a] = q[a] - t[a];
    for (a = 0; a < 3; a++) l[a] = R[a] * d[0] + R[3 + a] * d[1] + R[6 + a] * d[2];
    dd = fabs(l[2] - wg_mold_eval(r->shape, cf, l[0], l[1], NULL));
    if (dd > off) off = dd;
    if (baseline)
      wg_panel_point_baseline(r, p, 0, 0, q);
    else
      wg_panel_point(r, p, 0, 0, q);
    for (a = 0; a < 3; a++) d[a] = q[a] - c0[a];
    dd = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (dd > worst) worst = dd;
  }
  CHECKF(off < 1e-12, "%s: a panel point off its mold by %g",
         baseline ? "baseline" : "shared molds", off);
  CHECKF(worst < 3 * rep->ref_max, "%s: corner off the reference by %g (ref_max %g)",
         baseline ? "baseline" : "shared molds", worst, rep->ref_max);
}

static void test_joint_improves(void) {
  double s = 2.0;
  wg_mesh *m = grid(enneper, &s, 8, 7, -0.6, 0.6, -0.6, 0.6, 0);
  wg_panel_options o;
  wg_panel_result *r = NULL, *r2 = NULL;
  int shape, p, same = 1;
  if (!m) {
    CHECK(m != NULL);
    return;
  }
  for (shape = 1; shape <= 2; shape++) {
    memset(&o, 0, sizeof o);
    o.shape = (wg_mold_shape)shape;
    o.check_jacobian = 1;
    CHECK_STATUS(wg_panel_solve(m, &o, &r, NULL), WG_OK);
    if (!r) continue;
    /* analytic block Jacobians against central differences */
    CHECKF(r->jacobian_error >= 0 && r->jacobian_error < 1e-5,
           "Jacobian error %g", r->jacobian_error);
    CHECK(r->lm_status == WG_OK && r->lm_iterations > 0);
    CHECK(r->report.cost <= r->initial.cost);
    CHECKF(r->report.gap_median <= r->initial.gap_median &&
               r->report.kink_median_deg <= r->initial.kink_median_deg &&
               r->report.kink_max_deg <= r->initial.kink_max_deg,
           "shape %d: joint gap %g kink %g (%g) vs initial gap %g kink %g "
           "(%g)",
           shape, r->report.gap_median, r->report.kink_median_deg,
           r->report.kink_max_deg, r->initial.gap_median,
           r->initial.kink_median_deg, r->initial.kink_max_deg);
    CHECK(r->baseline.gap_median <= r->report.gap_median);
    CHECK(r->num_molds == 7 && r->num_coeffs == (shape == 1 ? 3 : 7));
    /* wg_panel_point lies on the placed mold, and a fitted panel's corner
       stays near the reference corner (the corner is not a reference
       sample: within 3 times the largest sample distance); the same for
       the baseline's panels on their own molds */
    check_panel_points(r, 0);
    CHECK(r->have_baseline && r->baseline_coeffs && r->baseline_rotation);
    if (r->have_baseline) check_panel_points(r, 1);
    /* deterministic */
    if (shape == 2) CHECK_STATUS(wg_panel_solve(m, &o, &r2, NULL), WG_OK);
    if (r2) {
      for (p = 0; p < r->num_panels; p++) same &= r->labels[p] == r2->labels[p];
      same &= r->report.gap_median == r2->report.gap_median &&
              r->report.kink_max_deg == r2->report.kink_max_deg;
      CHECK(same);
    }
    wg_panel_result_free(r2);
    r2 = NULL;
    wg_panel_result_free(r);
    r = NULL;
  }
  wg_mesh_free(m);
}

/* The joint fit stops on a convergence test, well before its cap, at the
 * cost that the same start reaches when run to the LM's own one-step cost
 * test (1e-12) without the plateau test: 6470.89611 after 327 iterations
 * on this 42-panel Enneper patch with 7 cubic molds (measured with the
 * plateau window 0; the former increments, weingarten.h of 2026-12-20,
 * commit 2832885, ended there too, after 283). Measured now: 43
 * iterations, 6471.14031 (3.8e-5 above), stop "cost" (the plateau test).
 * The patch is symmetric: panel 3 lies on the axis and in the per-cluster
 * fit slides to one side of its mold or the other, as rounding decides;
 * the other side leads to a second minimum, 6519.12703, which C++ builds
 * reached while the per-panel fits ran on the AVX2 kernels (with
 * finite-difference Jacobians). The check is two-sided: the other minimum
 * means another start. Checked able to fail: the slide's dtau with the
 * wrong sign of do (the Jacobian check catches it too), the plateau test
 * off (the LM's own 1e-12 test runs past 50 iterations). */
static void test_joint_converges(void) {
  double s = 2.0;
  wg_mesh *m = grid(enneper, &s, 8, 7, -0.6, 0.6, -0.6, 0.6, 0);
  wg_panel_options o;
  wg_panel_result *r = NULL;
  if (!m) {
    CHECK(m != NULL);
    return;
  }
  memset(&o, 0, sizeof o);
  o.skip_baseline = 1;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, NULL), WG_OK);
  if (r) {
    CHECK(r->num_panels == 42 && r->num_molds == 7);
    CHECKF(wg_lm_stop_converged(r->lm_stop) && r->lm_iterations <= 50,
           "joint fit: stop %s after %d iterations",
           wg_lm_stop_string(r->lm_stop), r->lm_iterations);
    CHECKF(fabs(r->report.cost - 6470.89611) <= 1e-4 * 6470.89611,
           "joint fit cost %.9g against the converged 6470.89611",
           r->report.cost);
  }
  wg_panel_result_free(r);
  wg_mesh_free(m);
}

/* wg_panel_resolve_options: the documented defaults, a resolved copy that
 * resolves to itself and panels the same bit for bit, the baseline's own
 * cap, bad values refused. */
static int same_fit(const wg_panel_result *a, const wg_panel_result *b) {
  int n = a->num_panels;
  return a->num_molds == b->num_molds && a->lm_iterations == b->lm_iterations &&
         !memcmp(a->labels, b->labels, sizeof(int) * (size_t)n) &&
         !memcmp(a->coeffs, b->coeffs,
                 sizeof(double) * (size_t)(a->num_molds * a->num_coeffs)) &&
         !memcmp(a->translation, b->translation, sizeof(double) * 3 * (size_t)n) &&
         a->report.cost == b->report.cost && a->baseline.cost == b->baseline.cost;
}
static void test_resolve_options(void) {
  double sc = 2.0;
  wg_mesh *m = grid(enneper, &sc, 6, 5, -0.6, 0.6, -0.6, 0.6, 0);
  wg_panel_options in, o, o2;
  wg_panel_result *a = NULL, *b = NULL;
  wg_error e;
  int lab[20], i, n = 20; /* 5 x 4 quads */
  CHECK(m && m->num_faces == n);
  CHECK_STATUS(wg_panel_resolve_options(NULL, n, &o, NULL), WG_OK);
  CHECK(o.molds == 5 && o.shape == WG_MOLD_CUBIC &&
        o.feature == WG_FEATURE_K1K2 && o.cluster_method == WG_CLUSTER_BEST &&
        o.tol_kink == 2e-3 && o.ref_grid == 5 &&
        o.max_iterations == WG_PANEL_JOINT_ITERATIONS &&
        o.baseline_iterations == WG_PANEL_BASELINE_ITERATIONS &&
        o.refit_rounds == 3 && o.tol_ref == 0 && o.tol_gap == 0 &&
        o.seam_spacing == 0 && o.allocator.alloc && o.allocator.free &&
        o.linear_solver == WG_LM_LINEAR_CHOLESKY);
  /* the joint fits' steps: conjugate gradients from WG_PANEL_PCG_PANELS
     panels, auto kept when the count is not known, a choice kept */
  CHECK_STATUS(wg_panel_resolve_options(NULL, WG_PANEL_PCG_PANELS, &o2, NULL),
               WG_OK);
  CHECK(o2.linear_solver == WG_LM_LINEAR_PCG);
  CHECK_STATUS(
      wg_panel_resolve_options(NULL, WG_PANEL_PCG_PANELS - 1, &o2, NULL), WG_OK);
  CHECK(o2.linear_solver == WG_LM_LINEAR_CHOLESKY);
  CHECK_STATUS(wg_panel_resolve_options(NULL, 0, &o2, NULL), WG_OK);
  CHECK(o2.linear_solver == WG_LM_LINEAR_DEFAULT);
  in = o;
  in.linear_solver = WG_LM_LINEAR_PCG;
  CHECK_STATUS(wg_panel_resolve_options(&in, n, &o2, NULL), WG_OK);
  CHECK(o2.linear_solver == WG_LM_LINEAR_PCG);
  CHECK_STATUS(wg_panel_resolve_options(&o, n, &o2, NULL), WG_OK);
  CHECK(memcmp(&o, &o2, sizeof o) == 0);
  CHECK_STATUS(wg_panel_resolve_options(NULL, 0, &o2, NULL), WG_OK);
  CHECK(o2.molds == 0 && o2.max_iterations == WG_PANEL_JOINT_ITERATIONS);
  /* a given cap applies to both fits, as before the baseline had its own */
  memset(&in, 0, sizeof in);
  in.max_iterations = 7;
  CHECK_STATUS(wg_panel_resolve_options(&in, n, &o2, NULL), WG_OK);
  CHECK(o2.max_iterations == 7 && o2.baseline_iterations == 7);
  in.max_iterations = -1;
  CHECK_STATUS(wg_panel_resolve_options(&in, n, &o2, NULL), WG_OK);
  CHECK(o2.max_iterations == -1 && o2.baseline_iterations == -1);
  for (i = 0; i < n; i++) lab[i] = i % 4;
  in.labels = lab;
  CHECK_STATUS(wg_panel_resolve_options(&in, n, &o2, NULL), WG_OK);
  CHECK(o2.molds == 4);
  /* the resolved copy panels the same as the zero options, bit for bit */
  memset(&in, 0, sizeof in);
  if (m) {
    CHECK_STATUS(wg_panel_solve(m, &in, &a, NULL), WG_OK);
    CHECK_STATUS(wg_panel_solve(m, &o, &b, NULL), WG_OK);
    CHECK(a && b && same_fit(a, b));
    wg_panel_result_free(b);
    b = NULL;
    /* the baseline's own cap: the shared fit as before, the baseline
       capped at 1 iteration (one mold per panel: a different cost) */
    in.baseline_iterations = 1;
    CHECK_STATUS(wg_panel_solve(m, &in, &b, NULL), WG_OK);
    CHECK(a && b && a->report.cost == b->report.cost &&
          a->lm_iterations == b->lm_iterations &&
          b->baseline.cost > a->baseline.cost);
  }
  wg_panel_result_free(a);
  wg_panel_result_free(b);
  /* refused */
  memset(&in, 0, sizeof in);
  in.molds = n + 1;
  CHECK_STATUS(wg_panel_resolve_options(&in, n, &o2, &e), WG_ERR_INVALID_ARG);
  in.molds = 0;
  in.baseline_iterations = -2;
  CHECK_STATUS(wg_panel_resolve_options(&in, n, &o2, &e), WG_ERR_INVALID_ARG);
  CHECK(strstr(e.what, "baseline_iterations -2") != NULL);
  in.baseline_iterations = 0;
  in.shape = (wg_mold_shape)7;
  CHECK_STATUS(wg_panel_resolve_options(&in, n, &o2, &e), WG_ERR_INVALID_ARG);
  in.shape = WG_MOLD_DEFAULT;
  in.allocator.alloc = o.allocator.alloc; /* partial */
  CHECK_STATUS(wg_panel_resolve_options(&in, n, &o2, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_panel_resolve_options(NULL, -1, &o2, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_panel_resolve_options(NULL, n, NULL, &e), WG_ERR_INVALID_ARG);
  wg_mesh_free(m);
}

/* Histograms count every sample; user spacing sets the sample count. */
static void test_report_fields(void) {
  double s = 2.0;
  wg_mesh *m = grid(enneper, &s, 6, 6, -1.0, 1.0, -1.0, 1.0, 0);
  wg_panel_options o;
  wg_panel_result *r = NULL;
  int i, hg = 0, hk = 0, h;
  double mx = 0;
  if (!m) {
    CHECK(m != NULL);
    return;
  }
  memset(&o, 0, sizeof o);
  o.seam_spacing = 1e9; /* one sample per interior edge */
  o.skip_baseline = 1;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, NULL), WG_OK);
  if (r) {
    int interior = 0;
    for (h = 0; h < m->num_halfedges; h++) interior += m->he_twin[h] > h;
    CHECK(r->num_seam_samples == interior && interior == 2 * 5 * 4);
    for (i = 0; i < WG_PANEL_HIST_BINS; i++) {
      hg += r->report.gap_hist[i];
      hk += r->report.kink_hist[i];
    }
    CHECK(hg == r->num_seam_samples && hk == r->num_seam_samples);
    for (i = 0; i < r->num_seam_samples; i++)
      if (r->seam_gap[i] > mx) mx = r->seam_gap[i];
    CHECK_NEAR(r->report.gap_max, mx, 0);
    CHECK(!r->have_baseline);
    CHECK(r->num_molds == 5);
  }
  wg_panel_result_free(r);
  wg_mesh_free(m);
}

static void test_invalid(void) {
  double s = 1.0;
  wg_mesh *m = grid(enneper, &s, 4, 4, -1.0, 1.0, -1.0, 1.0, 0);
  wg_panel_options o;
  wg_panel_result *r = (wg_panel_result *)&o;
  wg_error e;
  int labels[9] = {0, 1, 2, 0, 1, 2, 0, 1, 2};
  double k1[9] = {1, 1, 1, 1, 1, 1, 1, 1, 1};
  wgt_counting cnt;
  if (!m) {
    CHECK(m != NULL);
    return;
  }
  memset(&o, 0, sizeof o);
  CHECK_STATUS(wg_panel_solve(NULL, &o, &r, &e), WG_ERR_INVALID_ARG);
  CHECK(r == NULL);
  CHECK_STATUS(wg_panel_solve(m, &o, NULL, &e), WG_ERR_INVALID_ARG);
  o.molds = 10;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, &e), WG_ERR_INVALID_ARG);
  o.molds = -1;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, &e), WG_ERR_INVALID_ARG);
  o.molds = 2;
  o.labels = labels;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, &e), WG_ERR_INVALID_ARG);
  CHECK(e.index == 2);
  labels[2] = -1;
  o.molds = 0;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, &e), WG_ERR_INVALID_ARG);
  o.labels = NULL;
  o.shape = (wg_mold_shape)9;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, &e), WG_ERR_INVALID_ARG);
  o.shape = WG_MOLD_DEFAULT;
  o.feature = (wg_panel_feature)5;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, &e), WG_ERR_INVALID_ARG);
  o.feature = WG_FEATURE_DEFAULT;
  o.cluster_method = (wg_cluster_method)5;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, &e), WG_ERR_INVALID_ARG);
  o.cluster_method = WG_CLUSTER_BEST;
  o.tol_gap = -1;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, &e), WG_ERR_INVALID_ARG);
  o.tol_gap = 0;
  o.seam_spacing = strtod("nan", NULL);
  CHECK_STATUS(wg_panel_solve(m, &o, &r, &e), WG_ERR_INVALID_ARG);
  o.seam_spacing = 0;
  o.ref_grid = 1;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, &e), WG_ERR_INVALID_ARG);
  o.ref_grid = 0;
  o.max_iterations = -2;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, &e), WG_ERR_INVALID_ARG);
  o.max_iterations = 0;
  o.face_k1 = k1;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, &e), WG_ERR_INVALID_ARG);
  o.face_k2 = k1;
  k1[4] = strtod("inf", NULL);
  CHECK_STATUS(wg_panel_solve(m, &o, &r, &e), WG_ERR_NONFINITE);
  CHECK(e.index == 4);
  o.face_k1 = o.face_k2 = NULL;
  o.allocator = wgt_counting_allocator(&cnt, 0);
  o.allocator.realloc = NULL;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, &e), WG_ERR_INVALID_ARG);
  CHECK(r == NULL);
  wg_mesh_free(m);
}

/* Every allocation failing in turn: WG_ERR_NOMEM and nothing leaked. */
static void test_nomem(void) {
  double s = 1.0;
  wg_mesh *m = grid(enneper, &s, 4, 3, -1.0, 1.0, -1.0, 1.0, 0);
  long k;
  int ok = 1, done = 0;
  if (!m) {
    CHECK(m != NULL);
    return;
  }
  for (k = 1; k < 2000 && !done; k++) {
    wgt_counting cnt;
    wg_panel_options o;
    wg_panel_result *r = NULL;
    wg_status st;
    memset(&o, 0, sizeof o);
    o.max_iterations = 1;
    o.allocator = wgt_counting_allocator(&cnt, k);
    st = wg_panel_solve(m, &o, &r, NULL);
    if (st == WG_OK) {
      done = 1;
      wg_panel_result_free(r);
      ok &= cnt.live == 0;
    } else {
      ok &= st == WG_ERR_NOMEM && r == NULL && cnt.live == 0;
    }
  }
  CHECKF(ok && done, "allocation failure at every k (stopped at %ld)", k);
  wg_mesh_free(m);
}

/* The progress callback sees every trial step of the joint fit of the
 * shared molds (not the baseline's): as many calls as lm_iterations, the
 * cost never rising; returning nonzero stops the fit (stop: callback).
 * baseline_progress sees the baseline's steps (at most its cap, the cost
 * never rising), and stopping it leaves the baseline where it stopped
 * (a higher cost than the finished one's). */
typedef struct progress_log {
  int calls, stop_at, rising;
  double last;
} progress_log;

static int log_progress(const wg_lm_iteration *it, void *user) {
  progress_log *p = (progress_log *)user;
  if (p->calls > 0 && it->cost > p->last * (1 + 1e-12)) p->rising++;
  p->last = it->cost;
  p->calls++;
  return p->stop_at && p->calls >= p->stop_at;
}

static void test_progress(void) {
  double scale = 1.0;
  wg_mesh *m = grid(enneper, &scale, 7, 6, -1, 1, -1, 1, 0);
  wg_panel_options o;
  wg_panel_result *r = NULL;
  progress_log lg, bl;
  double base_cost = 0;
  if (!m) {
    CHECK(m != NULL);
    return;
  }
  memset(&o, 0, sizeof o);
  memset(&lg, 0, sizeof lg);
  memset(&bl, 0, sizeof bl);
  o.molds = 4;
  o.max_iterations = 30; /* the baseline's cap too */
  o.progress = log_progress;
  o.progress_user = &lg;
  o.baseline_progress = log_progress;
  o.baseline_progress_user = &bl;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, NULL), WG_OK);
  if (r) {
    CHECKF(lg.calls == r->lm_iterations && lg.calls > 0 && lg.rising == 0,
           "progress: %d calls, %d iterations, %d rises", lg.calls,
           r->lm_iterations, lg.rising);
    CHECKF(r->have_baseline && bl.calls > 2 && bl.calls <= 30 && bl.rising == 0,
           "baseline progress: %d calls (cap 30), %d rises", bl.calls, bl.rising);
    base_cost = r->baseline.cost;
  }
  wg_panel_result_free(r);
  r = NULL;
  memset(&lg, 0, sizeof lg);
  memset(&bl, 0, sizeof bl);
  lg.stop_at = 3;
  bl.stop_at = 2;
  CHECK_STATUS(wg_panel_solve(m, &o, &r, NULL), WG_OK);
  if (r) {
    CHECKF(lg.calls == 3 && r->lm_stop == WG_LM_STOP_CALLBACK,
           "stopped by the callback: %d calls, stop %d", lg.calls, (int)r->lm_stop);
    CHECKF(bl.calls == 2 && r->have_baseline && r->baseline.cost > base_cost,
           "baseline stopped by its callback: %d calls, cost %.6g (finished "
           "%.6g)", bl.calls, r->baseline.cost, base_cost);
  }
  wg_panel_result_free(r);
  wg_mesh_free(m);
}

/* options.anderson: the joint fits accelerated (wg_lm_options.anderson).
 * On an 11 x 11 Enneper grid (100 panels, 10 molds), where the plain fit
 * stops on its plateau test at cost 22419 (53 iterations), depth 3 ends
 * at 19069 (75): the bar is 0.9 x the plain cost. Depths outside 0-8 are
 * rejected with the option named. (The effect is not a lower cost
 * everywhere: on the 6 x 6 and 16 x 16 grids the two end within 1e-4 of
 * each other, either side; docs/panel.md, "Anderson".) */
static void test_anderson(void) {
  double scale = 1.0, cost[2] = {0, 0};
  wg_mesh *m = grid(enneper, &scale, 11, 11, -1, 1, -1, 1, 0);
  wg_panel_options o;
  wg_panel_result *r = NULL;
  wg_error e;
  int aa;
  if (!m) {
    CHECK(m != NULL);
    return;
  }
  for (aa = 0; aa < 2; aa++) {
    memset(&o, 0, sizeof o);
    o.skip_baseline = 1;
    o.anderson = 3 * aa;
    CHECK_STATUS(wg_panel_solve(m, &o, &r, NULL), WG_OK);
    if (r) cost[aa] = r->report.cost;
    wg_panel_result_free(r);
    r = NULL;
  }
  CHECKF(cost[0] > 0 && cost[1] <= 0.9 * cost[0],
         "anderson 3: joint cost %.6g against %.6g plain", cost[1], cost[0]);
  memset(&o, 0, sizeof o);
  o.anderson = 9;
  CHECK(wg_panel_solve(m, &o, &r, &e) == WG_ERR_INVALID_ARG && !r &&
        strstr(e.what, "anderson 9"));
  o.anderson = -1;
  CHECK(wg_panel_solve(m, &o, &r, &e) == WG_ERR_INVALID_ARG && !r);
  wg_mesh_free(m);
}

int main(void) {
  test_progress();
  test_anderson();
  test_mold_eval();
  test_seam_measure();
  test_plane();
  test_features_sphere();
  test_features_from_curvature();
  test_revolution_bands();
  test_joint_improves();
  test_joint_converges();
  test_report_fields();
  test_resolve_options();
  test_invalid();
  test_nomem();
  return wgt_summary();
}
