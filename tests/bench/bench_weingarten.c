/* bench_weingarten: layout-free Weingarten design (issue "Weingarten
 * surface design", targets).
 *
 * Recovery: a patch of an exact Weingarten surface of revolution (profile
 * ODE, tests/wgt_revolution.h; s in [-0.6, 0.6], angle [0, 1.2], r0 = 1,
 * vertical tangent at s = 0), perturbed along the normal by a bump of
 * 0.5 % of the bounding-box diagonal and 0.2 % of an edge of noise, two
 * boundary rings held; the default design options. Printed per relation
 * and n: |F| (median distance over median |k|) of the exact sampling,
 * the perturbed and the designed mesh by both estimators (2-ring cubic /
 * 1-ring quadric), the distance to the exact surface over the diagonal,
 * iterations and seconds. Bars: |F| falls >= 10x and ends <= 1.5x the
 * exact sampling's by both, distance <= 1e-3 (K = -1: falls >= 10x
 * within 1e-2).
 *
 * Speed: the CMC case at 65 x 65 and 129 x 129 (bars < 5 s and < 60 s).
 *
 * S-nets: the diagonal net of a cylinder (exact, constant radius and
 * angle) with 1 % of an edge of noise inside, boundary held, free radius
 * and angle, at 41 x 41 (about 1 600 quads; bars: incidence <= 1e-8 of an
 * edge, radius variation <= 1e-6, angle spread <= 1e-5 deg, within 0.02
 * of an edge of the exact net, <= 50 iterations, < 0.5 s) and 81 x 81.
 *
 * Emergent relation: freeform roofs over 20 x 20 m (roof 0: wg demo's;
 * roofs 1-3: four random Gaussian humps, one a dent, and a twist), at
 * 33 x 33 and 65 x 65, budget 1 % and 2 % of the diagonal: rho before and
 * after by both estimators, the spread kept, the deviation, seconds, and
 * with ceil(sqrt(N)) molds the payoff ratios (after / before) of the
 * cluster spread, median kink, largest kink, median gap and the
 * one-mold-per-panel median kink (bars: rho <= 0.10 at 1 %, <= 0.05 at
 * 2 %; spread >= 0.7x; 0.6, 0.8, 1.0, 1.0, 1.5; < 60 s at 65 x 65);
 * the 2 % rows again with up to 8 passes (wg_emergent_options.passes).
 *
 * Moonshot (issue 13): a bumped catenoid F at 1 % of the diagonal from
 * the exact minimal patch W (3 seeds, 33 x 33), its emergent design at
 * 1 % with one pass and with up to 8: rho by both estimators, the move
 * from F and the distance from W (bar: a Weingarten surface within half
 * the distance, 0.5 %).
 *
 * usage: bench_weingarten [N ...]   (default 41 65 129) */
#define WEINGARTEN_IMPLEMENTATION
#include "../../weingarten.h"
#include "../wgt_revolution.h"
#include "../wgt_weingarten.h"

#include <stdio.h>

static void run(const char *name, wg_relation rel, int n) {
  wgt_rev g;
  wg_mesh *m;
  wg_design_options o;
  wg_design_report r;
  double e3, e2, p3, p2, a3, a2, dist, *out;
  memset(&g, 0, sizeof g);
  g.rel = rel;
  g.r0 = 1;
  g.psi0 = 1.5707963267948966;
  g.s0 = -0.6;
  g.s1 = 0.6;
  g.u1 = 1.2;
  g.nu = g.ns = n;
  if (!wgt_rev_profile(&g)) {
    printf("%-10s %4d  profile failed\n", name, n);
    return;
  }
  m = wgt_rev_mesh(&g);
  e3 = wgt_rev_residual(m, &rel, 2, 3);
  e2 = wgt_rev_residual(m, &rel, 1, 2);
  wgt_rev_perturb(&g, m, 0.005, 0.002, 2, 7);
  p3 = wgt_rev_residual(m, &rel, 2, 3);
  p2 = wgt_rev_residual(m, &rel, 1, 2);
  memset(&o, 0, sizeof o);
  o.fixed_rings = 2;
  out = (double *)malloc(sizeof(double) * 3 * (size_t)m->num_vertices);
  if (wg_weingarten_design(m, &rel, NULL, 0, &o, out, &r, NULL) != WG_OK) {
    printf("%-10s %4d  design failed\n", name, n);
  } else {
    memcpy(m->positions, out, sizeof(double) * 3 * (size_t)m->num_vertices);
    a3 = wgt_rev_residual(m, &rel, 2, 3);
    a2 = wgt_rev_residual(m, &rel, 1, 2);
    dist = wgt_rev_deviation(&g, m);
    printf("%-10s %4d  exact %.2e / %.2e  perturbed %.2e / %.2e  designed "
           "%.2e / %.2e  fell %6.1fx / %6.1fx  vs exact %.2f / %.2f  dist "
           "%.2e  %3d it %6.2f s %s\n",
           name, n, e3, e2, p3, p2, a3, a2, p3 / a3, p2 / a2, a3 / e3, a2 / e2,
           dist, r.iterations, r.seconds, wg_lm_stop_string(r.stop));
  }
  fflush(stdout);
  free(out);
  wg_mesh_free(m);
  wgt_rev_free(&g);
}

static void run_snet(int n) {
  double dt = 0.03, dz = 0.018, edge = sqrt(dt * dt + dz * dz), back = 0;
  double *X = (double *)malloc(sizeof(double) * 3 * (size_t)n * n);
  double *P = (double *)malloc(sizeof(double) * 3 * (size_t)n * n);
  int i, v;
  wg_mesh *m = wgt_cylinder_net(n, dt, dz, 0.01, 5, X);
  wg_snet_report r;
  if (m && wg_snet_design(m, NULL, P, &r, NULL) == WG_OK) {
    for (v = 0; v < n * n; v++) {
      double e = 0;
      for (i = 0; i < 3; i++) e += (P[3 * v + i] - X[3 * v + i]) * (P[3 * v + i] - X[3 * v + i]);
      if (sqrt(e) > back) back = sqrt(e);
    }
    printf("snet       %4d  %d quads: incidence %.2e, radius variation %.2e, "
           "angle spread %.2e deg, %.4f edge from the exact net, %d it "
           "%.3f s %s\n", n, m->num_faces, r.incidence_max, r.radius_variation,
           r.angle_spread_deg, back / edge, r.iterations, r.seconds,
           wg_lm_stop_string(r.stop));
  } else {
    printf("snet       %4d  failed\n", n);
  }
  wg_mesh_free(m);
  free(P);
  free(X);
}

static void run_emergent(int id, int n, double budget, int passes) {
  wg_grid_options g;
  wg_mesh *m = NULL, *d = NULL;
  wg_emergent_options o;
  wg_emergent_report rep;
  double *x, b3, b2, before[5], after[5];
  memset(&g, 0, sizeof g);
  g.nu = g.nv = n;
  g.u0 = g.v0 = -10;
  g.u1 = g.v1 = 10;
  if (wg_mesh_grid(wgt_roof, &id, &g, &m, NULL) != WG_OK) return;
  x = (double *)malloc(sizeof(double) * 3 * (size_t)m->num_vertices);
  b3 = wgt_rho(m, 2, 3);
  b2 = wgt_rho(m, 1, 2);
  memset(&o, 0, sizeof o);
  o.max_deviation = budget;
  o.passes = passes;
  if (wg_emergent_design(m, &o, x, &rep, NULL) == WG_OK &&
      wg_mesh_copy(m, &d, NULL) == WG_OK) {
    memcpy(d->positions, x, sizeof(double) * 3 * (size_t)m->num_vertices);
    printf("emergent roof %d %3d x %-3d budget %.2f: rho %.3f -> %.3f (1-ring "
           "%.3f -> %.3f), spread %.2fx, moved %.4f, %d designs in %d "
           "pass%s, %.1f s", id, n, n, budget, b3, wgt_rho(d, 2, 3), b2,
           wgt_rho(d, 1, 2), rep.spread_after / rep.spread_before,
           rep.deviation_max, rep.designs, rep.passes,
           rep.passes == 1 ? "" : "es", rep.seconds);
    if (wgt_panel_figures(m, before, NULL) && wgt_panel_figures(d, after, NULL))
      printf("; payoff: spread %.2fx, kink median %.2fx, max %.2fx, gap median "
             "%.2fx, one-mold kink median %.2fx", after[0] / before[0],
             after[1] / before[1], after[2] / before[2], after[3] / before[3],
             after[4] / before[4]);
    printf("\n");
    fflush(stdout);
  }
  free(x);
  wg_mesh_free(m);
  wg_mesh_free(d);
}

/* The moonshot of issue 13: a freeform surface F at 1 % of the diagonal
 * from an exact Weingarten surface W (a minimal catenoid patch, u, v in
 * [-0.8, 0.8]: rho ~1e-8) -- W plus four Gaussian bumps along its normal
 * (centres, widths and signs from the seed), scaled so that the largest
 * is 1 % of W's diagonal. The emergent design of F should find a
 * Weingarten surface within half that distance. */
typedef struct moon_bumps {
  double b[4][4], amp;
} moon_bumps;

static double moon_d(const moon_bumps *B, double u, double v) {
  double d = 0;
  int k;
  for (k = 0; k < 4; k++) {
    const double *b = B->b[k];
    d += b[3] * exp(-((u - b[0]) * (u - b[0]) + (v - b[1]) * (v - b[1])) /
                    (2 * b[2] * b[2]));
  }
  return d;
}

static void moon_surface(double u, double v, void *user, double out[3]) {
  const moon_bumps *B = (const moon_bumps *)user;
  double ch = cosh(v), a = B->amp * moon_d(B, u, v);
  out[0] = ch * cos(u) + a * cos(u) / ch; /* normal (cos u, sin u, -sinh v) / cosh v */
  out[1] = ch * sin(u) + a * sin(u) / ch;
  out[2] = v - a * sinh(v) / ch;
}

static double moon_dist(const wg_mesh *a, const double *x, double diag) {
  double mx = 0;
  int v, k;
  for (v = 0; v < a->num_vertices; v++) {
    double e = 0;
    for (k = 0; k < 3; k++)
      e += (x[3 * v + k] - a->positions[3 * v + k]) *
           (x[3 * v + k] - a->positions[3 * v + k]);
    if (e > mx) mx = e;
  }
  return sqrt(mx) / diag;
}

static void run_moonshot(int seed, int n, double budget, int passes) {
  moon_bumps B;
  wg_grid_options g;
  wg_mesh *W = NULL, *F = NULL, *d = NULL;
  wg_mesh_stats st;
  wg_emergent_options o;
  wg_emergent_report rep;
  wg_rng rng;
  double *x, diag, dmax = 0;
  int i, j, k;
  wg_rng_seed(&rng, (uint64_t)seed);
  for (k = 0; k < 4; k++) {
    B.b[k][0] = -0.6 + 1.2 * wg_rng_uniform(&rng);
    B.b[k][1] = -0.6 + 1.2 * wg_rng_uniform(&rng);
    B.b[k][2] = 0.25 + 0.2 * wg_rng_uniform(&rng);
    B.b[k][3] = (wg_rng_uniform(&rng) < 0.5 ? -1 : 1) *
                (0.5 + 0.5 * wg_rng_uniform(&rng));
  }
  memset(&g, 0, sizeof g);
  g.nu = g.nv = n;
  g.u0 = g.v0 = -0.8;
  g.u1 = g.v1 = 0.8;
  B.amp = 0;
  if (wg_mesh_grid(moon_surface, &B, &g, &W, NULL) != WG_OK) return;
  wg_mesh_get_stats(W, &st);
  diag = sqrt(pow(st.bbox_max[0] - st.bbox_min[0], 2) +
              pow(st.bbox_max[1] - st.bbox_min[1], 2) +
              pow(st.bbox_max[2] - st.bbox_min[2], 2));
  for (i = 0; i < n; i++)
    for (j = 0; j < n; j++)
      dmax = fmax(dmax, fabs(moon_d(&B, -0.8 + 1.6 * i / (n - 1),
                                    -0.8 + 1.6 * j / (n - 1))));
  B.amp = 0.01 * diag / dmax;
  if (wg_mesh_grid(moon_surface, &B, &g, &F, NULL) != WG_OK) return;
  x = (double *)malloc(sizeof(double) * 3 * (size_t)F->num_vertices);
  memset(&o, 0, sizeof o);
  o.max_deviation = budget;
  o.passes = passes;
  if (x && wg_emergent_design(F, &o, x, &rep, NULL) == WG_OK &&
      wg_mesh_copy(F, &d, NULL) == WG_OK) {
    memcpy(d->positions, x, sizeof(double) * 3 * (size_t)F->num_vertices);
    printf("moonshot seed %d %d x %d budget %.3f passes %d: W rho %.2g, F %.4f "
           "from W, rho %.3f / %.3f -> %.4f / %.4f, moved %.4f, %.4f from W, "
           "%d passes, %d designs, %.1f s\n", seed, n, n, budget, passes,
           wgt_rho(W, 2, 3), moon_dist(W, F->positions, diag), wgt_rho(F, 2, 3),
           wgt_rho(F, 1, 2), wgt_rho(d, 2, 3), wgt_rho(d, 1, 2),
           rep.deviation_max, moon_dist(W, x, diag), rep.passes, rep.designs,
           rep.seconds);
    fflush(stdout);
  }
  free(x);
  wg_mesh_free(W);
  wg_mesh_free(F);
  wg_mesh_free(d);
}

int main(int argc, char **argv) {
  int ns[8] = {41, 65, 129}, nn = 3, i;
  if (argc > 1) {
    nn = 0;
    for (i = 1; i < argc && nn < 8; i++) ns[nn++] = atoi(argv[i]);
    if (nn == 1 && ns[0] == 0) nn = 0; /* "0": only the S-net and emergent rows */
  }
  printf("columns: relation, n, |F| 2-ring cubic / 1-ring quadric\n");
  for (i = 0; i < nn; i++) {
    run("cmc:0.3", wgt_relation(WG_RELATION_CMC, 0, 0, 0.3), ns[i]);
    if (ns[i] > 81) continue; /* the speed row only */
    run("minimal", wgt_relation(WG_RELATION_MINIMAL, 0, 0, 0), ns[i]);
    run("ratio:2", wgt_relation(WG_RELATION_RATIO, 0, 0, 2), ns[i]);
    run("ratio:-0.5", wgt_relation(WG_RELATION_RATIO, 0, 0, -0.5), ns[i]);
    run("lin:2,1,1", wgt_relation(WG_RELATION_LINEAR, 2, 1, 1), ns[i]);
    run("lin:1,.5,1", wgt_relation(WG_RELATION_LINEAR, 1, 0.5, 1), ns[i]);
    run("gauss:-1", wgt_relation(WG_RELATION_GAUSS, 0, 0, -1), ns[i]);
  }
  run_snet(41);
  run_snet(81);
  {
    int id;
    for (id = 0; id < 4; id++) {
      run_emergent(id, 33, 0.01, 1);
      run_emergent(id, 33, 0.02, 1);
    }
    run_emergent(0, 65, 0.01, 1);
    run_emergent(1, 65, 0.01, 1);
    for (id = 0; id < 4; id++) /* opt-in passes */
      run_emergent(id, 33, 0.02, WG_EMERGENT_MAX_PASSES);
  }
  {
    int seed;
    for (seed = 1; seed <= 3; seed++) {
      run_moonshot(seed, 33, 0.01, 1);
      run_moonshot(seed, 33, 0.01, WG_EMERGENT_MAX_PASSES);
    }
  }
  return 0;
}
