/* Exact Weingarten surfaces of revolution for the weingarten tests and
 * benchmarks: the profile (r(s), z(s)) with tangent angle psi(s) obeys
 * r' = cos psi, z' = sin psi, and the relation fixes psi' = k_meridian
 * from k_parallel = sin(psi) / r (normal (sin psi, -cos psi) in the
 * meridian plane, which is X_u x X_s of the grid (r cos u, r sin u, z):
 * curvature positive where the surface bends away from it, as the
 * library's convention). The profile is integrated by classical RK4 with
 * 64 steps per grid spacing, so its error (~1e-13) is far below the
 * estimators'. Header-only, for tests/ and tests/bench/. */
#ifndef WGT_REVOLUTION_H
#define WGT_REVOLUTION_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

#if defined(__GNUC__) || defined(__clang__)
#define WGT_REV_FN static __attribute__((unused))
#else
#define WGT_REV_FN static
#endif

typedef struct wgt_rev {
  wg_relation rel;  /* the relation the profile obeys */
  double r0, psi0;  /* profile start at s = 0: r, tangent angle (z = 0) */
  double s0, s1;    /* arc-length range */
  double u1;        /* angle range [0, u1] */
  int nu, ns;       /* grid vertices */
  int fine;         /* profile samples per grid spacing (64) */
  double shear;     /* angle offset per unit arc length: 0 the principal
                       (meridian x parallel) net, else a sheared net */
  double *prof;     /* (ns - 1) * fine + 1 samples of (r, z, psi) */
  int nprof;
} wgt_rev;

/* psi' = k_meridian for the relation (k_meridian taken as the a-term). */
WGT_REV_FN double wgt_rev_dpsi(const wg_relation *rel, double r, double psi) {
  double kp = sin(psi) / r;
  switch (rel->kind) {
  case WG_RELATION_MINIMAL: return -kp;
  case WG_RELATION_CMC: return 2.0 * rel->c - kp;
  case WG_RELATION_GAUSS: return rel->c * r / sin(psi);
  case WG_RELATION_LINEAR: return (rel->c - rel->b * kp) / rel->a;
  case WG_RELATION_RATIO: return rel->c * kp;
  case WG_RELATION_TUBE: return rel->c;
  default: return 0.0;
  }
}

WGT_REV_FN void wgt_rev_rhs(const wg_relation *rel, const double *y, double *f) {
  f[0] = cos(y[2]);
  f[1] = sin(y[2]);
  f[2] = wgt_rev_dpsi(rel, y[0], y[2]);
}

/* One RK4 step of length h. */
WGT_REV_FN void wgt_rev_step(const wg_relation *rel, double *y, double h) {
  double k1[3], k2[3], k3[3], k4[3], t[3];
  int i;
  wgt_rev_rhs(rel, y, k1);
  for (i = 0; i < 3; i++) t[i] = y[i] + 0.5 * h * k1[i];
  wgt_rev_rhs(rel, t, k2);
  for (i = 0; i < 3; i++) t[i] = y[i] + 0.5 * h * k2[i];
  wgt_rev_rhs(rel, t, k3);
  for (i = 0; i < 3; i++) t[i] = y[i] + h * k3[i];
  wgt_rev_rhs(rel, t, k4);
  for (i = 0; i < 3; i++)
    y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

/* Integrate the profile over [s0, s1] (from s = 0 both ways). 0 on
 * failure (memory, or the profile reaching the axis). */
WGT_REV_FN int wgt_rev_profile(wgt_rev *g) {
  double hs, y[3];
  int n, i, i0;
  if (g->fine <= 0) g->fine = 64;
  n = (g->ns - 1) * g->fine + 1;
  g->prof = (double *)malloc(sizeof(double) * 3 * (size_t)n);
  if (!g->prof) return 0;
  g->nprof = n;
  hs = (g->s1 - g->s0) / (n - 1);
  i0 = (int)floor(-g->s0 / hs + 0.5); /* sample nearest s = 0 */
  /* start exactly at s0 + i0 hs: integrate from 0 to there first */
  y[0] = g->r0; y[1] = 0.0; y[2] = g->psi0;
  {
    double sstart = g->s0 + i0 * hs;
    int k, m = 64;
    for (k = 0; k < m; k++) wgt_rev_step(&g->rel, y, sstart / m);
  }
  memcpy(g->prof + 3 * i0, y, sizeof y);
  for (i = i0 + 1; i < n; i++) {
    wgt_rev_step(&g->rel, y, hs);
    memcpy(g->prof + 3 * i, y, sizeof y);
  }
  memcpy(y, g->prof + 3 * i0, sizeof y);
  for (i = i0 - 1; i >= 0; i--) {
    wgt_rev_step(&g->rel, y, -hs);
    memcpy(g->prof + 3 * i, y, sizeof y);
  }
  for (i = 0; i < n; i++)
    if (!(g->prof[3 * i] > 0.0) || g->prof[3 * i] != g->prof[3 * i])
      return 0;
  return 1;
}

/* The grid mesh (vertex j * nu + i at angle u_i, profile sample s_j). */
WGT_REV_FN wg_mesh *wgt_rev_mesh(const wgt_rev *g) {
  double *P = (double *)malloc(sizeof(double) * 3 * (size_t)g->nu * g->ns);
  int *q = (int *)malloc(sizeof(int) * 4 * (size_t)(g->nu - 1) * (g->ns - 1));
  wg_mesh *m = NULL;
  int i, j, k = 0;
  if (P && q) {
    for (j = 0; j < g->ns; j++)
      for (i = 0; i < g->nu; i++) {
        const double *y = g->prof + 3 * (size_t)j * g->fine;
        double sj = g->s0 + (g->s1 - g->s0) * j / (g->ns - 1);
        double u = g->u1 * i / (g->nu - 1) + g->shear * sj;
        double *p = P + 3 * ((size_t)j * g->nu + i);
        p[0] = y[0] * cos(u);
        p[1] = y[0] * sin(u);
        p[2] = y[1];
      }
    for (j = 0; j + 1 < g->ns; j++)
      for (i = 0; i + 1 < g->nu; i++) {
        q[k++] = j * g->nu + i;
        q[k++] = j * g->nu + i + 1;
        q[k++] = (j + 1) * g->nu + i + 1;
        q[k++] = (j + 1) * g->nu + i;
      }
    if (wg_mesh_create_quads(P, g->nu * g->ns, q, k / 4, NULL, &m, NULL) !=
        WG_OK)
      m = NULL;
  }
  free(P);
  free(q);
  return m;
}

/* Exact curvatures of grid vertex v: (k_meridian, k_parallel). */
WGT_REV_FN void wgt_rev_exact_k(const wgt_rev *g, int v, double *km,
                            double *kp) {
  const double *y = g->prof + 3 * (size_t)(v / g->nu) * g->fine;
  *kp = sin(y[2]) / y[0];
  *km = wgt_rev_dpsi(&g->rel, y[0], y[2]);
}

/* Distance of p from the surface: the distance in its meridian plane from
 * the profile polyline (samples 1/64 of a spacing apart, so the chord
 * error ~ k h^2 / 8 is below 1e-7 of a spacing). */
WGT_REV_FN double wgt_rev_distance(const wgt_rev *g, const double *p) {
  double r = sqrt(p[0] * p[0] + p[1] * p[1]), z = p[2], best = HUGE_VAL;
  int i;
  for (i = 0; i + 1 < g->nprof; i++) {
    const double *a = g->prof + 3 * i, *b = a + 3;
    double dr = b[0] - a[0], dz = b[1] - a[1], l2 = dr * dr + dz * dz, t, er,
           ez, d2;
    t = l2 > 0 ? ((r - a[0]) * dr + (z - a[1]) * dz) / l2 : 0.0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    er = r - a[0] - t * dr;
    ez = z - a[1] - t * dz;
    d2 = er * er + ez * ez;
    if (d2 < best) best = d2;
  }
  return sqrt(best);
}

/* Bounding-box diagonal of m. */
WGT_REV_FN double wgt_rev_diag(const wg_mesh *m) {
  wg_mesh_stats st;
  double d = 0;
  int k;
  wg_mesh_get_stats(m, &st);
  for (k = 0; k < 3; k++)
    d += (st.bbox_max[k] - st.bbox_min[k]) * (st.bbox_max[k] - st.bbox_min[k]);
  return sqrt(d);
}

/* The test perturbation of the weingarten issue: along the exact normal,
 * a Gaussian bump of height `bump` times the diagonal (width a sixth of
 * the grid) and normal noise of `noise` times the mean edge (seeded), on
 * the vertices at least `inside` grid lines from the border (the held
 * rings stay exact). */
WGT_REV_FN void wgt_rev_perturb(const wgt_rev *g, wg_mesh *m, double bump,
                            double noise, int inside, uint64_t seed) {
  wg_mesh_stats st;
  wg_rng r;
  double diag = wgt_rev_diag(m);
  int v, n = g->nu;
  wg_mesh_get_stats(m, &st);
  wg_rng_seed(&r, seed);
  for (v = 0; v < m->num_vertices; v++) {
    int i = v % n, j = v / n, k;
    const double *y = g->prof + 3 * (size_t)j * g->fine;
    double *p = m->positions + 3 * v, u = atan2(p[1], p[0]);
    double N[3], di, dj, a;
    if (i < inside || j < inside || i >= n - inside || j >= g->ns - inside)
      continue;
    N[0] = sin(y[2]) * cos(u);
    N[1] = sin(y[2]) * sin(u);
    N[2] = -cos(y[2]);
    di = (i - (n - 1) / 2.0) / (n / 6.0);
    dj = (j - (g->ns - 1) / 2.0) / (g->ns / 6.0);
    a = bump * diag * exp(-0.5 * (di * di + dj * dj)) +
        noise * st.edge_mean * wg_rng_normal(&r);
    for (k = 0; k < 3; k++) p[k] += a * N[k];
  }
}

/* Largest distance of m's vertices from the surface, over the diagonal. */
WGT_REV_FN double wgt_rev_deviation(const wgt_rev *g, const wg_mesh *m) {
  double mx = 0, diag = wgt_rev_diag(m);
  int v;
  for (v = 0; v < m->num_vertices; v++) {
    double d = wgt_rev_distance(g, m->positions + 3 * v);
    if (d > mx) mx = d;
  }
  return mx / diag;
}

/* The measurement of m by the library's estimator (rings, degree), two
 * rings inside; rel may be NULL. 0 on failure. */
WGT_REV_FN int wgt_measure(const wg_mesh *m, int rings, int degree,
                           const wg_relation *rel, wg_weingarten_measure *me) {
  wg_curvature_options co;
  memset(&co, 0, sizeof co);
  co.rings = rings;
  co.degree = degree;
  return wg_weingarten_measure_mesh(m, &co, 2, rel, me, NULL) == WG_OK;
}

/* Residual (median relation distance over median |k|) of rel on m by the
 * estimator (rings, degree); -1 on failure. */
WGT_REV_FN double wgt_rev_residual(const wg_mesh *m, const wg_relation *rel,
                                   int rings, int degree) {
  wg_weingarten_measure me;
  return wgt_measure(m, rings, degree, rel, &me) ? me.residual : -1;
}

WGT_REV_FN void wgt_rev_free(wgt_rev *g) {
  free(g->prof);
  g->prof = NULL;
}

#endif
