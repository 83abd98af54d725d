/* Tests of section 5 (curvature): jet-fitting curvature against analytic
 * surfaces (regular and jittered sampling, several resolutions, observed
 * order of convergence, interior and boundary vertices apart), closed and
 * irregular meshes, the shared external meshes, sign conventions,
 * degenerate input, error paths and allocation failure at every k.
 *
 * Reference values: the curvature of the exact parametrisation X(u, v) at
 * each vertex's own parameters, from its fundamental forms with 4th-order
 * central differences (step 1e-3: error ~1e-10), itself checked against
 * closed forms (sphere, cylinder, torus, ellipsoid, helicoid, catenoid,
 * Enneper) in test_reference. Lines starting "info:" are the measured
 * figures quoted in docs/curvature.md. */
#include "wgtest.h"
#include "wgt_surfaces.h"

#include <stdint.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ---- analytic surfaces (wgt_surfaces.h) --------------------------------- */

static const surface S_SPHERE = {"sphere", s_sphere, 0, 2 * M_PI, -1.2, 1.2, 1, 0};
static const surface S_SPHERE_IN = {"sphere-inward", s_sphere_in, 0, 2 * M_PI, -1.2, 1.2, 1, 0};
static const surface S_CYLINDER = {"cylinder", s_cylinder, 0, 2 * M_PI, 0, 3, 1, 0};
static const surface S_TORUS = {"torus", s_torus, 0, 2 * M_PI, 0, 2 * M_PI, 1, 1};
static const surface S_ELLIPSOID = {"ellipsoid", s_ellipsoid, -0.8, 0.8, -0.8, 0.8, 0, 0};
static const surface S_SADDLE = {"saddle", s_saddle, -1, 1, -1, 1, 0, 0};
static const surface S_HELICOID = {"helicoid", s_helicoid, 0.3, 2.0, 0, 3, 0, 0};
static const surface S_CATENOID = {"catenoid", s_catenoid, 0, 2 * M_PI, -1, 1, 1, 0};
static const surface S_ENNEPER = {"enneper", s_enneper, -1, 1, -1, 1, 0, 0};

/* Reference curvature of X at (u, v): k1 >= k2, principal direction of
 * k1 and the unit normal along X_u x X_v. */
typedef struct ref_pt {
  double k1, k2, d1[3], n[3];
} ref_pt;

static void vcomb(double *o, const double *a, double ca, const double *b,
                  double cb) {
  int i;
  for (i = 0; i < 3; i++) o[i] = ca * a[i] + cb * b[i];
}
static double vdot(const double *a, const double *b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static void vcross(double *o, const double *a, const double *b) {
  o[0] = a[1] * b[2] - a[2] * b[1];
  o[1] = a[2] * b[0] - a[0] * b[2];
  o[2] = a[0] * b[1] - a[1] * b[0];
}

static void reference(const surface *s, double u, double v, ref_pt *r) {
  const double h = 1e-3;
  double P[5][5][3], Xu[3], Xv[3], Xuu[3], Xvv[3], Xuv[3], N[3], nn;
  double E, F, G, L, M, Nn, det, a, b, c, d, tr, disc, e1u, e1v;
  static const double c1[5] = {1.0 / 12, -2.0 / 3, 0, 2.0 / 3, -1.0 / 12};
  static const double c2[5] = {-1.0 / 12, 4.0 / 3, -5.0 / 2, 4.0 / 3, -1.0 / 12};
  int i, j, k;
  for (i = 0; i < 5; i++)
    for (j = 0; j < 5; j++) s->X(u + (i - 2) * h, v + (j - 2) * h, P[i][j]);
  for (k = 0; k < 3; k++) {
    Xu[k] = Xv[k] = Xuu[k] = Xvv[k] = Xuv[k] = 0;
    for (i = 0; i < 5; i++) {
      Xu[k] += c1[i] * P[i][2][k] / h;
      Xv[k] += c1[i] * P[2][i][k] / h;
      Xuu[k] += c2[i] * P[i][2][k] / (h * h);
      Xvv[k] += c2[i] * P[2][i][k] / (h * h);
      for (j = 0; j < 5; j++) Xuv[k] += c1[i] * c1[j] * P[i][j][k] / (h * h);
    }
  }
  vcross(N, Xu, Xv);
  nn = sqrt(vdot(N, N));
  for (k = 0; k < 3; k++) N[k] /= nn;
  E = vdot(Xu, Xu);
  F = vdot(Xu, Xv);
  G = vdot(Xv, Xv);
  L = vdot(Xuu, N);
  M = vdot(Xuv, N);
  Nn = vdot(Xvv, N);
  det = E * G - F * F;
  /* S = -I^-1 II (sign: positive where the surface bends away from N) */
  a = -(G * L - F * M) / det;
  b = -(G * M - F * Nn) / det;
  c = -(E * M - F * L) / det;
  d = -(E * Nn - F * M) / det;
  tr = a + d;
  disc = sqrt(fmax(0.0, 0.25 * (a - d) * (a - d) + b * c));
  r->k1 = 0.5 * tr + disc;
  r->k2 = 0.5 * tr - disc;
  /* eigenvector of S for k1 in (u, v) */
  if (fabs(b) + fabs(r->k1 - a) > fabs(c) + fabs(r->k1 - d)) {
    e1u = b;
    e1v = r->k1 - a;
  } else {
    e1u = r->k1 - d;
    e1v = c;
  }
  if (fabs(e1u) + fabs(e1v) == 0) e1u = 1;
  vcomb(r->d1, Xu, e1u, Xv, e1v);
  nn = sqrt(vdot(r->d1, r->d1));
  for (k = 0; k < 3; k++) r->d1[k] /= nn;
  for (k = 0; k < 3; k++) r->n[k] = N[k];
}

/* ---- jittered grids ---------------------------------------------------- */

typedef struct grid_user {
  const surface *s;
  int nu, nv;
  double jitter; /* fraction of a cell */
  uint64_t seed;
} grid_user;

static double grid_du(const grid_user *g) {
  return (g->s->u1 - g->s->u0) / (g->s->periodic_u ? g->nu : g->nu - 1);
}
static double grid_dv(const grid_user *g) {
  return (g->s->v1 - g->s->v0) / (g->s->periodic_v ? g->nv : g->nv - 1);
}

/* Parameters of grid vertex (i, j): moved within its cell, along the
 * boundary only on a boundary line, corners fixed. */
static void grid_params(const grid_user *g, int i, int j, double *u,
                        double *v) {
  double ju = 0, jv = 0;
  if (g->jitter > 0) {
    wg_rng r;
    wg_rng_seed(&r, g->seed * 1000003ull + (uint64_t)j * 65537ull + (uint64_t)i);
    ju = g->jitter * (2 * wg_rng_uniform(&r) - 1);
    jv = g->jitter * (2 * wg_rng_uniform(&r) - 1);
    if (!g->s->periodic_u && (i == 0 || i == g->nu - 1)) ju = 0;
    if (!g->s->periodic_v && (j == 0 || j == g->nv - 1)) jv = 0;
  }
  *u = g->s->u0 + (i + ju) * grid_du(g);
  *v = g->s->v0 + (j + jv) * grid_dv(g);
}

static void grid_cb(double u, double v, void *user, double out[3]) {
  const grid_user *g = (const grid_user *)user;
  int i = (int)floor((u - g->s->u0) / grid_du(g) + 0.5);
  int j = (int)floor((v - g->s->v0) / grid_dv(g) + 0.5);
  grid_params(g, i, j, &u, &v);
  g->s->X(u, v, out);
}

static wg_mesh *make_grid(const grid_user *g) {
  wg_grid_options d;
  wg_mesh *m = NULL;
  memset(&d, 0, sizeof d);
  d.nu = g->nu;
  d.nv = g->nv;
  d.u0 = g->s->u0;
  d.u1 = g->s->u1;
  d.v0 = g->s->v0;
  d.v1 = g->s->v1;
  d.periodic_u = g->s->periodic_u;
  d.periodic_v = g->s->periodic_v;
  if (wg_mesh_grid(grid_cb, (void *)g, &d, &m, NULL) != WG_OK) return NULL;
  return m;
}

/* The same grid with the quads where (i + j) % 3 == 0 split along one
 * diagonal and those where (i + 2j) % 4 == 1 along the other (all = 1:
 * every quad along the first): mixed tri/quad faces with interior
 * valences 4 to 6 (all triangles: valence 6), built through
 * wg_mesh_create. */
static wg_mesh *make_split(const grid_user *g, int all) {
  int nu = g->nu, nv = g->nv, i, j, nf = 0, nc = 0;
  int qu = g->s->periodic_u ? nu : nu - 1, qv = g->s->periodic_v ? nv : nv - 1;
  double *P = (double *)malloc(sizeof(double) * 3 * (size_t)(nu * nv));
  int *fo = (int *)malloc(sizeof(int) * (size_t)(2 * qu * qv + 1));
  int *fv = (int *)malloc(sizeof(int) * (size_t)(6 * qu * qv));
  wg_mesh *m = NULL;
  for (j = 0; j < nv; j++)
    for (i = 0; i < nu; i++) {
      double u, v;
      grid_params(g, i, j, &u, &v);
      g->s->X(u, v, P + 3 * (j * nu + i));
    }
  for (j = 0; j < qv; j++)
    for (i = 0; i < qu; i++) {
      int a = j * nu + i, b = j * nu + (i + 1) % nu;
      int c = ((j + 1) % nv) * nu + (i + 1) % nu, d = ((j + 1) % nv) * nu + i;
      if (all || (i + j) % 3 == 0) { /* diagonal a-c */
        fo[nf++] = nc;
        fv[nc++] = a;
        fv[nc++] = b;
        fv[nc++] = c;
        fo[nf++] = nc;
        fv[nc++] = a;
        fv[nc++] = c;
        fv[nc++] = d;
      } else if ((i + 2 * j) % 4 == 1) { /* diagonal b-d */
        fo[nf++] = nc;
        fv[nc++] = a;
        fv[nc++] = b;
        fv[nc++] = d;
        fo[nf++] = nc;
        fv[nc++] = b;
        fv[nc++] = c;
        fv[nc++] = d;
      } else {
        fo[nf++] = nc;
        fv[nc++] = a;
        fv[nc++] = b;
        fv[nc++] = c;
        fv[nc++] = d;
      }
    }
  fo[nf] = nc;
  if (wg_mesh_create(P, nu * nv, fo, fv, nf, NULL, &m, NULL) != WG_OK) m = NULL;
  free(P);
  free(fo);
  free(fv);
  return m;
}

/* ---- error measures ---------------------------------------------------- */

typedef struct errs {
  double rms_int, max_int, rms_bnd, max_bnd; /* k1 and k2, / scale */
  double dir_int;   /* max sin of the angle d1 vs reference, interior,
                       where |k1 - k2| > scale / 10 */
  double normal_int; /* max angle (rad) of the normal, interior */
  int ordered, finite, n_int, n_bnd;
} errs;

static double sin_angle(const double *a, const double *b) {
  double x[3];
  vcross(x, a, b);
  return sqrt(vdot(x, x));
}

/* Compare c (per vertex of the grid g) with the reference. */
static errs grid_errors(const grid_user *g, const wg_curvature *c) {
  errs e;
  int i, j, nu = g->nu, nv = g->nv;
  double scale = 0, s_int = 0, s_bnd = 0;
  ref_pt *R = (ref_pt *)malloc(sizeof(ref_pt) * (size_t)(nu * nv));
  memset(&e, 0, sizeof e);
  e.ordered = e.finite = 1;
  for (j = 0; j < nv; j++)
    for (i = 0; i < nu; i++) {
      double u, v;
      ref_pt *r = R + j * nu + i;
      grid_params(g, i, j, &u, &v);
      reference(g->s, u, v, r);
      scale = fmax(scale, fmax(fabs(r->k1), fabs(r->k2)));
    }
  for (j = 0; j < nv; j++)
    for (i = 0; i < nu; i++) {
      int k = j * nu + i;
      const ref_pt *r = R + k;
      int bnd = (!g->s->periodic_u && (i == 0 || i == nu - 1)) ||
                (!g->s->periodic_v && (j == 0 || j == nv - 1));
      double e1 = fabs(c->k1[k] - r->k1) / scale;
      double e2 = fabs(c->k2[k] - r->k2) / scale;
      double em = fmax(e1, e2);
      if (!(c->k1[k] >= c->k2[k])) e.ordered = 0;
      if (!(em - em == 0)) e.finite = 0;
      if (bnd) {
        s_bnd += e1 * e1 + e2 * e2;
        e.max_bnd = fmax(e.max_bnd, em);
        e.n_bnd++;
      } else {
        s_int += e1 * e1 + e2 * e2;
        e.max_int = fmax(e.max_int, em);
        e.n_int++;
        if (r->k1 - r->k2 > 0.1 * scale)
          e.dir_int = fmax(e.dir_int, sin_angle(c->d1 + 3 * k, r->d1));
        e.normal_int = fmax(e.normal_int, asin(fmin(1.0, sin_angle(c->normal + 3 * k, r->n))) +
                           (vdot(c->normal + 3 * k, r->n) < 0 ? M_PI : 0));
      }
    }
  e.rms_int = e.n_int ? sqrt(s_int / (2.0 * e.n_int)) : 0;
  e.rms_bnd = e.n_bnd ? sqrt(s_bnd / (2.0 * e.n_bnd)) : 0;
  free(R);
  return e;
}

static double order_of(double e_coarse, double e_fine, double h_ratio) {
  return log(e_coarse / e_fine) / log(h_ratio);
}

/* ---- convergence on the analytic surfaces ------------------------------ */

typedef struct conv_case {
  const surface *s;
  double jitter;
  int degree, rings, weighting;
  int mesh_kind; /* 0 quad grid (wg_mesh_grid), 1 mixed tri/quad, 2 triangles */
  double min_order_int, min_order_bnd; /* bars on the observed orders */
  double max_rms_int, max_rms_bnd;     /* bars on the errors at n = 65 */
} conv_case;

static int estimate(const wg_mesh *m, int degree, int rings, int weighting,
                    wg_curvature **c) {
  wg_curvature_options o;
  memset(&o, 0, sizeof o);
  o.degree = degree;
  o.rings = rings;
  o.weighting = weighting;
  return wg_curvature_vertices(m, &o, c, NULL) == WG_OK;
}

static wg_mesh *make_kind(const grid_user *g, int kind) {
  if (kind == 0) return make_grid(g);
  return make_split(g, kind == 2);
}

static const char *const KIND_NAMES[3] = {"quads", "mixed", "triangles"};

/* Errors on n = 17, 33, 65 vertices per open direction (h halves; a
 * periodic direction gets 2n - 2 so cells stay near square); checks the
 * observed orders of the last step, the errors at the finest grid, the
 * order k1 >= k2 and finiteness everywhere. Returns the finest errors. */
static errs run_convergence(const conv_case *cc) {
  static const int ns[3] = {17, 33, 65};
  errs e[3];
  int r, ok = 1;
  char tag[64];
  snprintf(tag, sizeof tag, "%s %s deg%d r%d w%d", cc->jitter > 0 ? "jittered" : "regular",
           KIND_NAMES[cc->mesh_kind], cc->degree ? cc->degree : 3,
           cc->rings ? cc->rings : 2, cc->weighting);
  memset(e, 0, sizeof e);
  for (r = 0; r < 3; r++) {
    grid_user g;
    wg_mesh *m;
    wg_curvature *c = NULL;
    g.s = cc->s;
    g.nu = cc->s->periodic_u ? 2 * ns[r] - 2 : ns[r];
    g.nv = ns[r];
    g.jitter = cc->jitter;
    g.seed = 7;
    m = make_kind(&g, cc->mesh_kind);
    if (!m) {
      CHECKF(0, "%s %s: mesh %d not built", cc->s->name, tag, ns[r]);
      return e[2];
    }
    ok = estimate(m, cc->degree, cc->rings, cc->weighting, &c);
    CHECKF(ok, "%s %s: estimate failed", cc->s->name, tag);
    if (!ok) {
      wg_mesh_free(m);
      return e[2];
    }
    e[r] = grid_errors(&g, c);
    CHECKF(e[r].ordered, "%s %s n=%d: k1 < k2 somewhere", cc->s->name, tag, ns[r]);
    CHECKF(e[r].finite, "%s %s n=%d: non-finite", cc->s->name, tag, ns[r]);
    wg_curvature_free(c);
    wg_mesh_free(m);
  }
  {
    double oi = order_of(e[1].rms_int, e[2].rms_int, 2.0);
    double ob = e[2].n_bnd ? order_of(e[1].rms_bnd, e[2].rms_bnd, 2.0) : 0;
    printf("info: %-10s %-32s interior rms %.2e %.2e %.2e order %.2f max %.2e"
           " | boundary rms %.2e %.2e %.2e order %.2f max %.2e | dir %.1e nrm %.1e\n",
           cc->s->name, tag, e[0].rms_int, e[1].rms_int, e[2].rms_int, oi,
           e[2].max_int, e[0].rms_bnd, e[1].rms_bnd, e[2].rms_bnd, ob,
           e[2].max_bnd, e[2].dir_int, e[2].normal_int);
    if (cc->min_order_int > 0)
      CHECKF(oi >= cc->min_order_int, "%s %s: interior order %.2f < %.2f",
             cc->s->name, tag, oi, cc->min_order_int);
    if (e[2].n_bnd && cc->min_order_bnd > 0)
      CHECKF(ob >= cc->min_order_bnd, "%s %s: boundary order %.2f < %.2f",
             cc->s->name, tag, ob, cc->min_order_bnd);
    if (cc->max_rms_int > 0)
      CHECKF(e[2].rms_int <= cc->max_rms_int, "%s %s: interior rms %.3g > %.3g",
             cc->s->name, tag, e[2].rms_int, cc->max_rms_int);
    if (e[2].n_bnd && cc->max_rms_bnd > 0)
      CHECKF(e[2].rms_bnd <= cc->max_rms_bnd, "%s %s: boundary rms %.3g > %.3g",
             cc->s->name, tag, e[2].rms_bnd, cc->max_rms_bnd);
    if (cc->degree != 2) {
      /* sin of the direction error where k1 - k2 > scale / 10 */
      CHECKF(e[2].dir_int <= 0.02, "%s %s: direction error %.3g", cc->s->name,
             tag, e[2].dir_int);
      CHECKF(e[2].normal_int <= 1e-3, "%s %s: normal error %.3g", cc->s->name,
             tag, e[2].normal_int);
    }
  }
  return e[2];
}

/* Default estimator (degree 3, 2 rings): O(h^2) at interior vertices on
 * regular, jittered, mixed tri/quad and triangle grids; at least O(h) at
 * the boundary. The error bars at n = 65 are 1.5 x the measured values
 * (relative to the largest curvature of the surface). */
static void test_convergence(void) {
  static const surface *const surfs[8] = {&S_SPHERE, &S_CYLINDER, &S_TORUS,
                                          &S_ELLIPSOID, &S_SADDLE, &S_HELICOID,
                                          &S_CATENOID, &S_ENNEPER};
  /* measured interior / boundary rms at n = 65 (worst of the samplings) */
  static const double rms_int[8] = {2.31e-3, 1.81e-3, 6.11e-3, 9.28e-4,
                                    2.57e-4, 1.07e-3, 1.29e-3, 1.10e-3};
  static const double rms_bnd[8] = {2.2e-3, 9.4e-3, 0, 8.6e-4,
                                    8.7e-4, 4.2e-3, 1.04e-2, 1.7e-3};
  int i, kind;
  for (i = 0; i < 8; i++) {
    conv_case cc;
    memset(&cc, 0, sizeof cc);
    cc.s = surfs[i];
    cc.min_order_int = 1.8;
    cc.min_order_bnd = 0.9;
    cc.max_rms_int = 1.5 * rms_int[i];
    cc.max_rms_bnd = 1.5 * rms_bnd[i];
    run_convergence(&cc);
    cc.jitter = 0.25;
    for (kind = 0; kind < 3; kind++) {
      cc.mesh_kind = kind;
      if (kind == 2) { /* triangles: 2-rings are smaller, constants larger */
        cc.max_rms_int = 0;
        cc.max_rms_bnd = 0;
      }
      run_convergence(&cc);
    }
  }
}

/* The irregular test meshes really have valences 3 (cube-sphere, below),
 * 4 to 6 (mixed tri/quad), 6 (triangles). */
static void test_valences(void) {
  grid_user g;
  int kind;
  g.s = &S_ELLIPSOID;
  g.nu = g.nv = 17;
  g.jitter = 0.25;
  g.seed = 7;
  for (kind = 1; kind <= 2; kind++) {
    wg_mesh *m = make_split(&g, kind == 2);
    int hist[16], v;
    memset(hist, 0, sizeof hist);
    CHECK(m != NULL);
    if (!m) return;
    for (v = 0; v < m->num_vertices; v++)
      if (!wg_mesh_vertex_is_boundary(m, v)) {
        int val = wg_mesh_vertex_valence(m, v);
        hist[val < 15 ? val : 15]++;
      }
    if (kind == 1) printf("info: mixed mesh valences 3:%d 4:%d 5:%d 6:%d 7:%d 8:%d\n", hist[3], hist[4], hist[5], hist[6], hist[7], hist[8]);
    if (kind == 1) CHECK(hist[4] > 0 && hist[5] > 0 && hist[6] > 0);
    if (kind == 2) CHECK(hist[6] == (17 - 2) * (17 - 2));
    wg_mesh_free(m);
  }
}

/* The other option sets on the jittered ellipsoid: degree 3 keeps O(h^2)
 * with every weighting and ring count; degree 2 is O(h^2) on the regular
 * grid (symmetric stencils) but only O(h) on the jittered one. */
static void test_options(void) {
  conv_case cc;
  errs e;
  int wgt;
  memset(&cc, 0, sizeof cc);
  cc.s = &S_ELLIPSOID;
  cc.jitter = 0.25;
  cc.min_order_int = 1.8;
  cc.min_order_bnd = 0.9;
  for (wgt = 1; wgt <= 3; wgt++) {
    cc.weighting = wgt;
    run_convergence(&cc);
  }
  cc.weighting = 0;
  cc.rings = 3;
  run_convergence(&cc);
  cc.degree = 2;
  cc.rings = 1;
  cc.jitter = 0;
  run_convergence(&cc);
  cc.rings = 2;
  run_convergence(&cc);
  /* degree 2 on jittered sampling: O(h) only; recorded, bar on O(h) */
  cc.jitter = 0.25;
  cc.min_order_int = 0.8;
  cc.rings = 1;
  e = run_convergence(&cc);
  cc.rings = 2;
  e = run_convergence(&cc);
  (void)e;
  /* degree 4: O(h^3) on jittered sampling (the quartic terms fitted, the
   * quintic ones left), at least that at the boundary too (two rings
   * more there, docs/curvature.md) */
  cc.degree = 4;
  cc.rings = 0;
  cc.min_order_int = 2.7;
  cc.min_order_bnd = 2.0;
  run_convergence(&cc);
  cc.jitter = 0;
  run_convergence(&cc);
}

/* The target of issue 4: on the 65 x 65 jittered ellipsoid patch
 * (semi-axes 12, 9, 6; X = (12 cos v cos u, 9 cos v sin u, 6 sin v),
 * u, v in [-0.8, 0.8]; interior vertices' (u, v) moved uniformly within
 * +-1/4 cell, boundary vertices along the boundary, corners fixed) the RMS
 * error in k1 over all vertices relative to the largest curvature must be
 * at most half of CGAL's degree-3 2-ring figure 2.9e-3, i.e. 1.45e-3. */
static void test_cgal_target(void) {
  grid_user g;
  wg_mesh *m;
  int deg;
  g.s = &S_ELLIPSOID;
  g.nu = g.nv = 65;
  g.jitter = 0.25;
  g.seed = 7;
  m = make_grid(&g);
  CHECK(m != NULL);
  if (!m) return;
  for (deg = 2; deg <= 4; deg++) {
    wg_curvature *c = NULL;
    double scale = 0, s2 = 0;
    int i, j;
    if (!estimate(m, deg, 0, 0, &c)) {
      CHECK(0);
      break;
    }
    for (j = 0; j < 65; j++)
      for (i = 0; i < 65; i++) {
        ref_pt r;
        double u, v;
        grid_params(&g, i, j, &u, &v);
        reference(g.s, u, v, &r);
        scale = fmax(scale, fmax(fabs(r.k1), fabs(r.k2)));
        s2 += (c->k1[j * 65 + i] - r.k1) * (c->k1[j * 65 + i] - r.k1);
      }
    s2 = sqrt(s2 / (65.0 * 65.0)) / scale;
    printf("info: cgal-target ellipsoid 65x65 jittered degree %d: rms k1 error "
           "/ max|k| = %.3e (CGAL %s)\n", deg, s2,
           deg == 4 ? "not run" : deg == 3 ? "2.9e-3" : "4.8e-3");
    if (deg == 3)
      CHECKF(s2 <= 1.45e-3, "ellipsoid k1 rms %.3g > 1.45e-3", s2);
    wg_curvature_free(c);
  }
  wg_mesh_free(m);
}

/* The finite-difference reference against closed forms. */
static void test_reference(void) {
  ref_pt r;
  double u = 0.3, v = 0.4, x, y, z, kk, w;
  reference(&S_SPHERE, u, v, &r);
  CHECK_NEAR(r.k1, 0.5, 1e-8);
  CHECK_NEAR(r.k2, 0.5, 1e-8);
  reference(&S_SPHERE_IN, u, v, &r);
  CHECK_NEAR(r.k1, -0.5, 1e-8);
  reference(&S_CYLINDER, u, v, &r);
  CHECK_NEAR(r.k1, 1 / 1.5, 1e-8);
  CHECK_NEAR(r.k2, 0, 1e-8);
  CHECK_NEAR(fabs(r.d1[2]), 0, 1e-6); /* k1 along the circle */
  reference(&S_TORUS, u, v, &r);
  CHECK_NEAR(r.k1, 1.0, 1e-8);
  CHECK_NEAR(r.k2, cos(v) / (3 + cos(v)), 1e-8);
  /* ellipsoid: K = 1 / (a b c)^2 / (x^2/a^4 + y^2/b^4 + z^2/c^4)^2 */
  reference(&S_ELLIPSOID, u, v, &r);
  x = 12 * cos(v) * cos(u);
  y = 9 * cos(v) * sin(u);
  z = 6 * sin(v);
  kk = x * x / pow(12, 4) + y * y / pow(9, 4) + z * z / pow(6, 4);
  CHECK_NEAR(r.k1 * r.k2, 1.0 / (pow(12 * 9 * 6, 2) * kk * kk), 1e-9);
  CHECK(r.k2 > 0);
  /* helicoid (c = 1): K = -1/(1+u^2)^2, H = 0 */
  reference(&S_HELICOID, 0.7, v, &r);
  CHECK_NEAR(r.k1 * r.k2, -1.0 / pow(1 + 0.49, 2), 1e-8);
  CHECK_NEAR(r.k1 + r.k2, 0, 1e-8);
  /* catenoid (c = 1): k = +-1/cosh^2 v */
  reference(&S_CATENOID, u, v, &r);
  CHECK_NEAR(r.k1, 1 / pow(cosh(v), 2), 1e-8);
  CHECK_NEAR(r.k2, -1 / pow(cosh(v), 2), 1e-8);
  /* Enneper: k = +-2/(1+u^2+v^2)^2 */
  reference(&S_ENNEPER, u, v, &r);
  w = 1 + u * u + v * v;
  CHECK_NEAR(r.k1, 2 / (w * w), 1e-8);
  CHECK_NEAR(r.k2, -2 / (w * w), 1e-8);
}

/* Sign and order on spheres with outward and inward normals. */
static void test_sign(void) {
  int pass;
  for (pass = 0; pass < 2; pass++) {
    grid_user g;
    wg_mesh *m;
    wg_curvature *c = NULL;
    int k, ok_sign = 1, ok_order = 1, ok_normal = 1, ok_unit = 1;
    double want = pass == 0 ? 0.5 : -0.5;
    g.s = pass == 0 ? &S_SPHERE : &S_SPHERE_IN;
    g.nu = 64;
    g.nv = 33;
    g.jitter = 0.25;
    g.seed = 3;
    m = make_grid(&g);
    CHECK(m != NULL);
    if (!m) return;
    CHECK(estimate(m, 0, 0, 0, &c));
    if (!c) {
      wg_mesh_free(m);
      return;
    }
    for (k = 0; k < c->count; k++) {
      const double *p = m->positions + 3 * k, *n = c->normal + 3 * k;
      double out = vdot(p, n) / 2.0;
      ok_sign &= fabs(c->k1[k] - want) < 0.05 && fabs(c->k2[k] - want) < 0.05;
      ok_order &= c->k1[k] >= c->k2[k];
      ok_normal &= pass == 0 ? out > 0.999 : out < -0.999;
      ok_unit &= fabs(vdot(n, n) - 1) < 1e-12 &&
                 fabs(vdot(c->d1 + 3 * k, c->d1 + 3 * k) - 1) < 1e-12 &&
                 fabs(vdot(c->d2 + 3 * k, c->d2 + 3 * k) - 1) < 1e-12 &&
                 fabs(vdot(c->d1 + 3 * k, n)) < 1e-12 &&
                 fabs(vdot(c->d2 + 3 * k, n)) < 1e-12 &&
                 fabs(vdot(c->d1 + 3 * k, c->d2 + 3 * k)) < 1e-12;
      ok_unit &= fabs(c->H[k] - 0.5 * (c->k1[k] + c->k2[k])) < 1e-15 &&
                 fabs(c->K[k] - c->k1[k] * c->k2[k]) < 1e-15;
    }
    CHECKF(ok_sign, "sphere %s: k1 = k2 = %g expected", pass ? "inward" : "outward", want);
    CHECK(ok_order);
    CHECKF(ok_normal, "sphere %s: normals not %s", pass ? "inward" : "outward",
           pass ? "inward" : "outward");
    CHECK(ok_unit);
    CHECK(c->mean_k1 == NULL && c->mean_k2 == NULL);
    wg_curvature_free(c);
    wg_mesh_free(m);
  }
}

/* Per-face curvature: at the face centroid's foot point, compared with the
 * reference at the mean parameter of the face's vertices (O(h^2) apart);
 * mean_k1/mean_k2 = means of the vertex values. */
static void test_faces(void) {
  static const surface *const surfs[4] = {&S_ELLIPSOID, &S_TORUS, &S_SADDLE, &S_HELICOID};
  static const int ns[3] = {17, 33, 65};
  int si, r;
  for (si = 0; si < 4; si++) {
    double rms[3] = {0, 0, 0}, nrm = 0;
    int ok_mean = 1, ok_order = 1, ok_flags = 1;
    for (r = 0; r < 3; r++) {
      grid_user g;
      wg_mesh *m;
      wg_curvature *cf = NULL, *cv = NULL;
      double scale = 0, s2 = 0;
      int f, n_int = 0, nu, qu, qv;
      g.s = surfs[si];
      g.nu = g.s->periodic_u ? 2 * ns[r] - 2 : ns[r];
      g.nv = ns[r];
      g.jitter = 0.25;
      g.seed = 11;
      m = make_grid(&g);
      CHECK(m != NULL);
      if (!m) return;
      CHECK_STATUS(wg_curvature_faces(m, NULL, &cf, NULL), WG_OK);
      CHECK_STATUS(wg_curvature_vertices(m, NULL, &cv, NULL), WG_OK);
      if (!cf || !cv) {
        wg_curvature_free(cf);
        wg_curvature_free(cv);
        wg_mesh_free(m);
        return;
      }
      CHECK(cf->count == m->num_faces);
      nu = g.nu;
      qu = g.s->periodic_u ? g.nu : g.nu - 1;
      qv = g.s->periodic_v ? g.nv : g.nv - 1;
      for (f = 0; f < cf->count; f++) {
        int fi = f % qu, fj = f / qu, c, bnd;
        double su = 0, sv = 0, mk1 = 0, mk2 = 0, e1, e2;
        ref_pt rp;
        for (c = 0; c < 4; c++) {
          int i = fi + (c == 1 || c == 2), j = fj + (c >= 2), vtx;
          double u, v;
          /* across a periodic seam: the wrapped vertex, one period on */
          grid_params(&g, i % nu, j % g.nv, &u, &v);
          if (i >= nu) u += g.s->u1 - g.s->u0;
          if (j >= g.nv) v += g.s->v1 - g.s->v0;
          su += u;
          sv += v;
          vtx = (j % g.nv) * nu + (i % nu);
          mk1 += cv->k1[vtx];
          mk2 += cv->k2[vtx];
        }
        ok_mean &= fabs(cf->mean_k1[f] - mk1 / 4) <= 1e-12 * (1 + fabs(mk1)) &&
                   fabs(cf->mean_k2[f] - mk2 / 4) <= 1e-12 * (1 + fabs(mk2));
        reference(g.s, su / 4, sv / 4, &rp);
        scale = fmax(scale, fmax(fabs(rp.k1), fabs(rp.k2)));
        bnd = (!g.s->periodic_u && (fi == 0 || fi == qu - 1)) ||
              (!g.s->periodic_v && (fj == 0 || fj == qv - 1));
        ok_flags &= !!(cf->flags[f] & WG_CURVATURE_BOUNDARY) == bnd;
        ok_order &= cf->k1[f] >= cf->k2[f];
        if (bnd) continue;
        e1 = cf->k1[f] - rp.k1;
        e2 = cf->k2[f] - rp.k2;
        s2 += e1 * e1 + e2 * e2;
        n_int++;
        if (r == 2) nrm = fmax(nrm, sin_angle(cf->normal + 3 * f, rp.n));
      }
      rms[r] = sqrt(s2 / (2.0 * n_int)) / scale;
      wg_curvature_free(cf);
      wg_curvature_free(cv);
      wg_mesh_free(m);
    }
    printf("info: faces %-10s jittered interior rms %.2e %.2e %.2e order %.2f normal %.1e\n",
           surfs[si]->name, rms[0], rms[1], rms[2], order_of(rms[1], rms[2], 2.0), nrm);
    CHECKF(order_of(rms[1], rms[2], 2.0) >= 1.8, "faces %s: order %.2f",
           surfs[si]->name, order_of(rms[1], rms[2], 2.0));
    CHECKF(rms[2] <= 5e-3, "faces %s: rms %.3g", surfs[si]->name, rms[2]);
    /* the reference is taken at the mean parameter, O(h^2) from the foot
     * point: measured 2.1e-3 on the torus at n = 65 */
    CHECKF(nrm <= 4e-3, "faces %s: normal %.3g", surfs[si]->name, nrm);
    CHECK(ok_mean);
    CHECK(ok_order);
    CHECK(ok_flags);
  }
}

/* Closed cube-sphere of radius 2 (valence 3 at the 8 cube corners),
 * through wg_mesh_create: every vertex interior, k1 = k2 = 1/2. */
static wg_mesh *make_cube_sphere(int n) {
  int N1 = n + 1, nv = 0, nf = 0, ax, sg, i, j, k;
  int *id = (int *)malloc(sizeof(int) * (size_t)(N1 * N1 * N1));
  double *P = (double *)malloc(sizeof(double) * 3 * (size_t)(6 * N1 * N1));
  int *fv = (int *)malloc(sizeof(int) * 4 * (size_t)(6 * n * n));
  wg_mesh *m = NULL;
  for (i = 0; i < N1 * N1 * N1; i++) id[i] = -1;
  for (i = 0; i <= n; i++)
    for (j = 0; j <= n; j++)
      for (k = 0; k <= n; k++) {
        double x = 2.0 * i / n - 1, y = 2.0 * j / n - 1, z = 2.0 * k / n - 1, l;
        if (i != 0 && i != n && j != 0 && j != n && k != 0 && k != n) continue;
        l = sqrt(x * x + y * y + z * z);
        id[(i * N1 + j) * N1 + k] = nv;
        P[3 * nv] = 2 * x / l;
        P[3 * nv + 1] = 2 * y / l;
        P[3 * nv + 2] = 2 * z / l;
        nv++;
      }
  for (ax = 0; ax < 3; ax++)
    for (sg = 0; sg < 2; sg++)
      for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
          /* corners in the (b, c) plane of side a = 0 or n; e_b x e_c = e_a */
          int q[4][3], c;
          int b = (ax + 1) % 3, cc = (ax + 2) % 3;
          int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
          for (c = 0; c < 4; c++) {
            int cidx = sg ? c : 3 - c; /* reverse on the negative side */
            q[c][ax] = sg ? n : 0;
            q[c][b] = i + di[cidx];
            q[c][cc] = j + dj[cidx];
          }
          for (c = 0; c < 4; c++)
            fv[4 * nf + c] = id[(q[c][0] * N1 + q[c][1]) * N1 + q[c][2]];
          nf++;
        }
  if (wg_mesh_create_quads(P, nv, fv, nf, NULL, &m, NULL) != WG_OK) m = NULL;
  free(id);
  free(P);
  free(fv);
  return m;
}

static void test_cube_sphere(void) {
  static const int ns[3] = {8, 16, 32};
  double rms[3], mx[3];
  int r;
  for (r = 0; r < 3; r++) {
    wg_mesh *m = make_cube_sphere(ns[r]);
    wg_curvature *c = NULL;
    double s2 = 0;
    int k, ok = 1;
    mx[r] = 0;
    CHECK(m != NULL);
    if (!m) return;
    CHECK(m->num_boundary_loops == 0);
    CHECK(estimate(m, 0, 0, 0, &c));
    if (!c) {
      wg_mesh_free(m);
      return;
    }
    for (k = 0; k < c->count; k++) {
      double e1 = (c->k1[k] - 0.5) / 0.5, e2 = (c->k2[k] - 0.5) / 0.5;
      s2 += e1 * e1 + e2 * e2;
      mx[r] = fmax(mx[r], fmax(fabs(e1), fabs(e2)));
      ok &= vdot(c->normal + 3 * k, m->positions + 3 * k) > 0 &&
            !(c->flags[k] & (WG_CURVATURE_BOUNDARY | WG_CURVATURE_DEGENERATE));
    }
    CHECK(ok);
    rms[r] = sqrt(s2 / (2.0 * c->count));
    wg_curvature_free(c);
    wg_mesh_free(m);
  }
  printf("info: cube-sphere (valence 3 corners, closed) rms %.2e %.2e %.2e order %.2f"
         " max %.2e %.2e %.2e order %.2f\n", rms[0], rms[1], rms[2],
         order_of(rms[1], rms[2], 2.0), mx[0], mx[1], mx[2], order_of(mx[1], mx[2], 2.0));
  CHECK(order_of(rms[1], rms[2], 2.0) >= 1.8);
  CHECK(order_of(mx[1], mx[2], 2.0) >= 1.8);
  CHECK(rms[2] <= 5e-3); /* measured 3.4e-3 */
  CHECK(mx[2] <= 9e-3);  /* measured 5.9e-3 */
}

/* The shared external meshes: chebyshev_sphere.obj (unit sphere: |k| = 1,
 * sign by the normal's side) and hypar.obj (z = 3 - 0.6x - 0.6y + 0.24xy:
 * K = -0.24^2 / (1 + p^2 + q^2)^2, p = -0.6 + 0.24y, q = -0.6 + 0.24x). */
static void test_external(void) {
  char path[512];
  wg_mesh *m = NULL;
  wg_curvature *c = NULL;
  wg_error err;
  int k;
  if (!wgt_shared_path("data/meshes/chebyshev_sphere.obj", path, sizeof path)) {
    wgt_skip("chebyshev_sphere.obj: shared data folder absent");
  } else {
    CHECK_STATUS(wg_mesh_read_file(path, NULL, &m, &err), WG_OK);
    if (m) {
      double s2 = 0, mx = 0, mxb = 0;
      int ok = 1, n = 0;
      CHECK_STATUS(wg_curvature_vertices(m, NULL, &c, &err), WG_OK);
      for (k = 0; c && k < c->count; k++) {
        double side = vdot(c->normal + 3 * k, m->positions + 3 * k) > 0 ? 1 : -1;
        double e = fmax(fabs(c->k1[k] - side), fabs(c->k2[k] - side));
        ok &= fabs(fabs(vdot(c->normal + 3 * k, m->positions + 3 * k)) - 1) < 1e-3;
        if (c->flags[k] & WG_CURVATURE_BOUNDARY) {
          mxb = fmax(mxb, e);
        } else {
          s2 += e * e;
          n++;
          mx = fmax(mx, e);
        }
      }
      printf("info: chebyshev_sphere.obj interior rms %.2e max %.2e boundary max %.2e\n",
             n ? sqrt(s2 / n) : 0, mx, mxb);
      CHECK(ok);
      /* measured 2.5e-2 and 1.24e-1 (h = 0.1 on the unit sphere) */
      CHECKF(mx <= 0.04, "chebyshev sphere interior max error %.3g", mx);
      CHECKF(mxb <= 0.2, "chebyshev sphere boundary max error %.3g", mxb);
      wg_curvature_free(c);
      wg_mesh_free(m);
      c = NULL;
      m = NULL;
    }
  }
  if (!wgt_shared_path("data/meshes/hypar.obj", path, sizeof path)) {
    wgt_skip("hypar.obj: shared data folder absent");
  } else {
    CHECK_STATUS(wg_mesh_read_file(path, NULL, &m, &err), WG_OK);
    if (m) {
      double mx = 0, mxb = 0, kmax = 0;
      CHECK_STATUS(wg_curvature_vertices(m, NULL, &c, &err), WG_OK);
      for (k = 0; c && k < c->count; k++) {
        const double *p = m->positions + 3 * k;
        double pp = -0.6 + 0.24 * p[1], qq = -0.6 + 0.24 * p[0];
        double w = 1 + pp * pp + qq * qq, K = -0.24 * 0.24 / (w * w);
        double e = fabs(c->K[k] - K);
        CHECK_NEAR(p[2], 3 - 0.6 * p[0] - 0.6 * p[1] + 0.24 * p[0] * p[1], 1e-9);
        kmax = fmax(kmax, fabs(K));
        if (c->flags[k] & WG_CURVATURE_BOUNDARY)
          mxb = fmax(mxb, e);
        else
          mx = fmax(mx, e);
      }
      printf("info: hypar.obj max |K error| / max|K| interior %.2e boundary %.2e\n",
             mx / kmax, mxb / kmax);
      /* measured 1.4e-2 and 1.0e-1 (h = 0.625, k h ~ 0.15) */
      CHECKF(mx / kmax <= 2e-2, "hypar interior K error %.3g", mx / kmax);
      CHECKF(mxb / kmax <= 0.15, "hypar boundary K error %.3g", mxb / kmax);
      wg_curvature_free(c);
      wg_mesh_free(m);
    }
  }
}

/* Interior statistics of H on a shared mesh; 0 when the file is absent. */
static int shared_H(const char *rel, double *mean, double *sd, double *max_abs,
                    double *max_k) {
  char path[512];
  wg_mesh *m = NULL;
  wg_curvature *c = NULL;
  double s = 0, ss = 0;
  int k, n = 0;
  if (!wgt_shared_path(rel, path, sizeof path)) {
    wgt_skip("%s: shared data folder absent", rel);
    return 0;
  }
  CHECK_STATUS(wg_mesh_read_file(path, NULL, &m, NULL), WG_OK);
  if (!m) return 0;
  CHECK_STATUS(wg_curvature_vertices(m, NULL, &c, NULL), WG_OK);
  *max_abs = *max_k = 0;
  for (k = 0; c && k < c->count; k++) {
    *max_k = fmax(*max_k, fmax(fabs(c->k1[k]), fabs(c->k2[k])));
    if (c->flags[k] & WG_CURVATURE_BOUNDARY) continue;
    s += c->H[k];
    ss += c->H[k] * c->H[k];
    *max_abs = fmax(*max_abs, fabs(c->H[k]));
    n++;
  }
  *mean = n ? s / n : 0;
  *sd = n ? sqrt(fmax(0.0, ss / n - *mean * *mean)) : 0;
  wg_curvature_free(c);
  wg_mesh_free(m);
  return n > 0;
}

/* More shared meshes with a known property: the CMC annulus cmc1.obj
 * (H ~ 0.166 per SOURCES.md), the minimal surfaces enneper2.obj and
 * helical-minimal.obj (H = 0). Interior vertices. */
static void test_external_H(void) {
  double mean, sd, mx, km;
  if (shared_H("data/meshes/cmc1.obj", &mean, &sd, &mx, &km)) {
    printf("info: cmc1.obj interior H mean %.4f sd %.2e\n", mean, sd);
    CHECK(fabs(mean) > 0.16 && fabs(mean) < 0.19); /* measured 0.1733 */
    CHECK(sd <= 0.03 * fabs(mean));                /* measured 1.7% */
  }
  if (shared_H("data/meshes/enneper2.obj", &mean, &sd, &mx, &km)) {
    printf("info: enneper2.obj interior max|H| / max|k| %.2e\n", mx / km);
    CHECK(mx <= 0.05 * km); /* measured 3.0e-2 */
  }
  if (shared_H("data/meshes/helical-minimal.obj", &mean, &sd, &mx, &km)) {
    printf("info: helical-minimal.obj interior max|H| / max|k| %.2e\n", mx / km);
    CHECK(mx <= 0.02 * km); /* measured 9.8e-3 */
  }
}

static int all_finite(const wg_curvature *c) {
  int k, i, ok = 1;
  for (k = 0; k < c->count; k++) {
    double s = c->k1[k] + c->k2[k] + c->H[k] + c->K[k];
    for (i = 0; i < 3; i++) s += c->d1[3 * k + i] + c->d2[3 * k + i] + c->normal[3 * k + i];
    ok &= s - s == 0;
    ok &= fabs(vdot(c->normal + 3 * k, c->normal + 3 * k) - 1) < 1e-9;
    ok &= fabs(vdot(c->d1 + 3 * k, c->d1 + 3 * k) - 1) < 1e-9;
    ok &= c->k1[k] >= c->k2[k];
  }
  return ok;
}

static wg_mesh *make_mesh(const double *P, int nv, const int *fo, const int *fv,
                          int nf) {
  wg_mesh *m = NULL;
  wg_error err;
  wg_status s = wg_mesh_create(P, nv, fo, fv, nf, NULL, &m, &err);
  CHECKF(s == WG_OK, "mesh: %s", err.what);
  return s == WG_OK ? m : NULL;
}

/* Degenerate input: flagged, finite, never NaN. */
static void test_degenerate(void) {
  wg_curvature *c = NULL, *cf = NULL;
  wg_mesh *m;
  int k;
  { /* a single triangle plus an isolated vertex */
    static const double P[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5};
    static const int fo[2] = {0, 3}, fv[3] = {0, 1, 2};
    m = make_mesh(P, 4, fo, fv, 1);
    if (m) {
      CHECK_STATUS(wg_curvature_vertices(m, NULL, &c, NULL), WG_OK);
      CHECK_STATUS(wg_curvature_faces(m, NULL, &cf, NULL), WG_OK);
      if (c && cf) {
        CHECK(all_finite(c) && all_finite(cf));
        for (k = 0; k < 4; k++) CHECK(c->flags[k] & WG_CURVATURE_DEGENERATE);
        CHECK(c->k1[3] == 0 && c->k2[3] == 0); /* isolated */
        CHECK(cf->flags[0] & WG_CURVATURE_DEGENERATE);
        CHECK(fabs(c->normal[2] - 1) < 1e-12); /* the triangle's normal */
      }
      wg_curvature_free(c);
      wg_curvature_free(cf);
      c = cf = NULL;
      wg_mesh_free(m);
    }
  }
  { /* one row of quads on a cylinder: two rows of vertices, neighbours on
       two lines only -> no cubic (nor quadratic) across */
    double P[2 * 12 * 3];
    int fo[12], fv[44], i;
    for (i = 0; i < 12; i++) {
      double a = 0.2 * i;
      P[3 * i] = cos(a);
      P[3 * i + 1] = sin(a);
      P[3 * i + 2] = 0;
      P[3 * (12 + i)] = cos(a);
      P[3 * (12 + i) + 1] = sin(a);
      P[3 * (12 + i) + 2] = 0.2;
    }
    for (i = 0; i < 11; i++) {
      fo[i] = 4 * i;
      fv[4 * i] = i;
      fv[4 * i + 1] = 12 + i;
      fv[4 * i + 2] = 12 + i + 1;
      fv[4 * i + 3] = i + 1;
    }
    fo[11] = 44;
    m = make_mesh(P, 24, fo, fv, 11);
    if (m) {
      CHECK_STATUS(wg_curvature_vertices(m, NULL, &c, NULL), WG_OK);
      CHECK_STATUS(wg_curvature_faces(m, NULL, &cf, NULL), WG_OK);
      if (c && cf) {
        int flagged = 1;
        CHECK(all_finite(c) && all_finite(cf));
        for (k = 0; k < 24; k++) flagged &= !!(c->flags[k] & WG_CURVATURE_DEGENERATE);
        CHECK(flagged);
        /* the curvature along the strip is still seen: |k| = 1 */
        CHECK_NEAR(fmax(fabs(c->k1[5]), fabs(c->k2[5])), 1.0, 0.12); /* 1.09 */
      }
      wg_curvature_free(c);
      wg_curvature_free(cf);
      c = cf = NULL;
      wg_mesh_free(m);
    }
  }
  { /* zero-area faces: a 3 x 3 grid all on one line, and coincident points */
    double P[16 * 3];
    int fo[10], fv[36], i, j, f = 0;
    for (j = 0; j < 4; j++)
      for (i = 0; i < 4; i++) {
        P[3 * (4 * j + i)] = i + 0.5 * j;
        P[3 * (4 * j + i) + 1] = 0;
        P[3 * (4 * j + i) + 2] = 0;
      }
    for (j = 0; j < 3; j++)
      for (i = 0; i < 3; i++) {
        fo[f] = 4 * f;
        fv[4 * f] = 4 * j + i;
        fv[4 * f + 1] = 4 * j + i + 1;
        fv[4 * f + 2] = 4 * (j + 1) + i + 1;
        fv[4 * f + 3] = 4 * (j + 1) + i;
        f++;
      }
    fo[9] = 36;
    m = make_mesh(P, 16, fo, fv, 9);
    if (m) {
      int flagged = 1;
      CHECK_STATUS(wg_curvature_vertices(m, NULL, &c, NULL), WG_OK);
      CHECK_STATUS(wg_curvature_faces(m, NULL, &cf, NULL), WG_OK);
      if (c && cf) {
        CHECK(all_finite(c) && all_finite(cf));
        for (k = 0; k < 16; k++) flagged &= !!(c->flags[k] & WG_CURVATURE_DEGENERATE);
        for (k = 0; k < 9; k++) flagged &= !!(cf->flags[k] & WG_CURVATURE_DEGENERATE);
        CHECK(flagged);
      }
      wg_curvature_free(c);
      wg_curvature_free(cf);
      c = cf = NULL;
      for (k = 0; k < 3 * 16; k++) m->positions[k] = 1.0; /* all coincident */
      CHECK_STATUS(wg_curvature_vertices(m, NULL, &c, NULL), WG_OK);
      CHECK_STATUS(wg_curvature_faces(m, NULL, &cf, NULL), WG_OK);
      if (c && cf) {
        CHECK(all_finite(c) && all_finite(cf));
        CHECK(c->flags[5] & WG_CURVATURE_DEGENERATE);
        CHECK(c->k1[5] == 0 && c->k2[5] == 0);
      }
      wg_curvature_free(c);
      wg_curvature_free(cf);
      c = cf = NULL;
      wg_mesh_free(m);
    }
  }
  { /* growth: boundary vertices start one ring larger, and a cubic on
       1-rings (8 samples) needs the 2-ring: flag GREW, not DEGENERATE */
    grid_user g;
    wg_curvature_options o;
    memset(&o, 0, sizeof o);
    g.s = &S_SADDLE;
    g.nu = g.nv = 9;
    g.jitter = 0;
    g.seed = 1;
    m = make_grid(&g);
    if (m) {
      CHECK_STATUS(wg_curvature_vertices(m, NULL, &c, NULL), WG_OK);
      if (c) {
        CHECK(all_finite(c));
        CHECK(c->flags[0] == (WG_CURVATURE_GREW | WG_CURVATURE_BOUNDARY));
        CHECK(c->flags[4] == (WG_CURVATURE_GREW | WG_CURVATURE_BOUNDARY));
        CHECK(c->flags[4 * 9 + 4] == 0);
      }
      wg_curvature_free(c);
      c = NULL;
      o.rings = 1;
      o.degree = 3;
      CHECK_STATUS(wg_curvature_vertices(m, &o, &c, NULL), WG_OK);
      if (c) {
        CHECK(all_finite(c));
        CHECK(c->flags[4 * 9 + 4] == WG_CURVATURE_GREW);
      }
      wg_curvature_free(c);
      c = NULL;
      wg_mesh_free(m);
    }
  }
}

/* Error paths: NULL arguments, options out of range, partial allocator,
 * NaN positions; outputs untouched on failure. */
static void test_errors(void) {
  grid_user g;
  wg_mesh *m;
  wg_curvature *c = NULL, *sentinel = (wg_curvature *)&g;
  wg_curvature_options o;
  wg_error err;
  g.s = &S_SADDLE;
  g.nu = g.nv = 9;
  g.jitter = 0;
  g.seed = 1;
  m = make_grid(&g);
  CHECK(m != NULL);
  if (!m) return;
  CHECK_STATUS(wg_curvature_vertices(NULL, NULL, &c, &err), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_curvature_vertices(m, NULL, NULL, &err), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_curvature_faces(NULL, NULL, &c, &err), WG_ERR_INVALID_ARG);
  memset(&o, 0, sizeof o);
  o.degree = 5;
  c = sentinel;
  CHECK_STATUS(wg_curvature_vertices(m, &o, &c, &err), WG_ERR_INVALID_ARG);
  CHECK(c == sentinel);
  CHECK(strstr(err.what, "degree") != NULL);
  o.degree = 1;
  CHECK_STATUS(wg_curvature_faces(m, &o, &c, &err), WG_ERR_INVALID_ARG);
  o.degree = 0;
  o.rings = -1;
  CHECK_STATUS(wg_curvature_vertices(m, &o, &c, &err), WG_ERR_INVALID_ARG);
  o.rings = 9;
  CHECK_STATUS(wg_curvature_vertices(m, &o, &c, &err), WG_ERR_INVALID_ARG);
  o.rings = 0;
  o.weighting = 4;
  CHECK_STATUS(wg_curvature_vertices(m, &o, &c, &err), WG_ERR_INVALID_ARG);
  o.weighting = -1;
  CHECK_STATUS(wg_curvature_vertices(m, &o, &c, &err), WG_ERR_INVALID_ARG);
  o.weighting = 0;
  o.allocator.alloc = wgt_count_alloc; /* partial allocator */
  CHECK_STATUS(wg_curvature_vertices(m, &o, &c, &err), WG_ERR_INVALID_ARG);
  memset(&o, 0, sizeof o);
  o.rings = 8;
  CHECK_STATUS(wg_curvature_vertices(m, &o, &c, &err), WG_OK); /* upper end ok */
  if (c != sentinel) wg_curvature_free(c);
  c = sentinel;
  m->positions[3 * 40 + 1] = NAN;
  CHECK_STATUS(wg_curvature_vertices(m, NULL, &c, &err), WG_ERR_NONFINITE);
  CHECK(err.index == 40);
  CHECK_STATUS(wg_curvature_faces(m, NULL, &c, &err), WG_ERR_NONFINITE);
  CHECK(c == sentinel);
  wg_curvature_free(NULL);
  wg_mesh_free(m);
}

/* Allocation failure at every k: WG_ERR_NOMEM and nothing alive, until the
 * run succeeds. */
static void test_alloc_failure(void) {
  grid_user g;
  wg_mesh *m;
  int which;
  g.s = &S_TORUS;
  g.nu = 12;
  g.nv = 8;
  g.jitter = 0.2;
  g.seed = 5;
  m = make_grid(&g);
  CHECK(m != NULL);
  if (!m) return;
  for (which = 0; which < 2; which++) {
    long k;
    int ok = 1, done = 0;
    for (k = 1; k < 200 && !done; k++) {
      wgt_counting cnt;
      wg_curvature_options o;
      wg_curvature *c = NULL;
      wg_status s;
      memset(&o, 0, sizeof o);
      o.allocator = wgt_counting_allocator(&cnt, k);
      s = which ? wg_curvature_faces(m, &o, &c, NULL)
                : wg_curvature_vertices(m, &o, &c, NULL);
      if (s == WG_OK) {
        done = 1;
        ok &= cnt.failures == 0 && c != NULL && cnt.live > 0;
        wg_curvature_free(c);
        ok &= cnt.live == 0;
      } else {
        ok &= s == WG_ERR_NOMEM && cnt.live == 0 && c == NULL;
      }
    }
    CHECKF(done && ok, "%s: allocation failure handling (k up to %ld)",
           which ? "faces" : "vertices", k);
  }
  wg_mesh_free(m);
}

/* Boundary faces (issue "wg for the people who build it", defect 2): on
 * the hyperbolic paraboloid z = 3 - 0.6 x - 0.6 y + 0.24 x y over [0, 5]^2
 * (8 x 8 quads, as the shared hypar.obj), every face's k1 and k2 against
 * the exact values at its centroid's (x, y): within 6 % of the largest
 * |k| (measured 3.3 %, at a corner face; a boundary face had k1 0.61
 * for 0.18 before the boundary got its extra ring). */
static void hypar_fn(double u, double v, void *user, double o[3]) {
  (void)user;
  o[0] = u;
  o[1] = v;
  o[2] = 3 - 0.6 * u - 0.6 * v + 0.24 * u * v;
}

static void test_boundary_faces(void) {
  wg_mesh *m = wgt_grid(hypar_fn, NULL, 9, 9, 0, 5, 0, 5, 0, 0);
  wg_curvature *c = NULL;
  double worst = 0, kmax = 0;
  int f, wf = -1;
  if (!m) {
    CHECK(m != NULL);
    return;
  }
  CHECK_STATUS(wg_curvature_faces(m, NULL, &c, NULL), WG_OK);
  for (f = 0; c && f < m->num_faces; f++) {
    double x = 0, y = 0, zx, zy, W, E, F, G, M, K, H, d, k1, k2, e;
    int k;
    for (k = m->face_offsets[f]; k < m->face_offsets[f + 1]; k++) {
      x += 0.25 * m->positions[3 * m->face_vertices[k]];
      y += 0.25 * m->positions[3 * m->face_vertices[k] + 1];
    }
    /* Monge patch, normal +z (the grid's X_u x X_v): L = N = 0 */
    zx = -0.6 + 0.24 * y;
    zy = -0.6 + 0.24 * x;
    W = sqrt(1 + zx * zx + zy * zy);
    E = 1 + zx * zx;
    F = zx * zy;
    G = 1 + zy * zy;
    M = 0.24 / W;
    K = -M * M / (E * G - F * F);
    H = -F * M / (E * G - F * F);
    /* the header's sign: positive where the surface bends away from the
       normal, the opposite of the second fundamental form's sign here */
    H = -H;
    d = sqrt(H * H - K > 0 ? H * H - K : 0);
    k1 = H + d;
    k2 = H - d;
    e = fabs(c->k1[f] - k1) > fabs(c->k2[f] - k2) ? fabs(c->k1[f] - k1)
                                                   : fabs(c->k2[f] - k2);
    if (e > worst) worst = e, wf = f;
    kmax = fabs(k1) > kmax ? fabs(k1) : kmax;
    kmax = fabs(k2) > kmax ? fabs(k2) : kmax;
  }
  CHECKF(c && worst <= 0.06 * kmax, "hypar faces: worst error %.4g at face %d, "
         "%.1f %% of max |k| %.4g", worst, wf, 100 * worst / kmax, kmax);
  wg_curvature_free(c);
  wg_mesh_free(m);
}

/* Sphere of radius 5 over latitude u, longitude v (normal outwards). */
static void sphere5_fn(double u, double v, void *user, double o[3]) {
  (void)user;
  o[0] = 5 * cos(u) * cos(v);
  o[1] = 5 * cos(u) * sin(v);
  o[2] = 5 * sin(u);
}

/* Polygons with straight corners: a sphere patch grouped into bricks of
 * two quads in staggered rows. A vertex in the middle of a brick's side
 * has a 180-degree corner there, and on the boundary that is its only
 * corner: its corner normal e1 x e2 was the side's binormal, a frame
 * tilted off the surface (measured: K 100x off at such a vertex of a
 * brick roof; here k1 = -0.03 instead of -0.2). The grid's normal
 * X_u x X_v points inwards, so k1 = k2 = -1/5. Measured now: 0.0247 at
 * worst (the patch's corners, 12 %; 4 % inside), where the quad mesh's
 * own worst is 0.0094: the bricks' rings hold fewer points. */
static void test_straight_corners(void) {
  int n = 12, i, j, G = 0, grp[144], v, wv = -1;
  wg_mesh *F = wgt_grid(sphere5_fn, NULL, n + 1, n + 1, -0.6, 0.6, -0.6, 0.6,
                        0, 0),
          *M = NULL;
  wg_curvature *c = NULL;
  double worst = 0;
  if (!F) {
    CHECK(F != NULL);
    return;
  }
  for (j = 0; j < n; j++) {
    int gi = -1;
    for (i = 0; i < n; i++) {
      if (i == 0 || (i + j % 2) % 2 == 0) gi = G++;
      grp[j * n + i] = gi;
    }
  }
  CHECK_STATUS(wg_mesh_group_faces(F, grp, G, &M, NULL), WG_OK);
  if (M) CHECK_STATUS(wg_curvature_vertices(M, NULL, &c, NULL), WG_OK);
  for (v = 0; c && v < c->count; v++) {
    double e = fabs(c->k1[v] + 0.2) > fabs(c->k2[v] + 0.2)
                   ? fabs(c->k1[v] + 0.2)
                   : fabs(c->k2[v] + 0.2);
    if (e > worst) worst = e, wv = v;
  }
  CHECKF(c && worst <= 0.15 * 0.2,
         "bricks on a sphere: worst |k + 1/5| %.3g at vertex %d", worst, wv);
  wg_curvature_free(c);
  wg_mesh_free(M);
  wg_mesh_free(F);
}

/* The resolved defaults, as wg_curvature_vertices uses them: rings 2,
 * degree 3, uniform weights, the allocator filled in; the resolved copy
 * gives the same numbers bit for bit; values out of range rejected. */
static void test_resolve_options(void) {
  wg_curvature_options o, bad;
  wg_mesh *m = wgt_grid(hypar_fn, NULL, 9, 9, 0, 5, 0, 5, 0, 0);
  wg_curvature *a = NULL, *b = NULL;
  wg_error e;
  int v, same = 1;
  CHECK_STATUS(wg_curvature_resolve_options(NULL, &o, NULL), WG_OK);
  CHECK(o.rings == 2 && o.degree == 3 &&
        o.weighting == WG_CURVATURE_WEIGHT_UNIFORM && o.general_fit == 0 &&
        o.allocator.alloc && o.allocator.realloc && o.allocator.free);
  if (m) {
    CHECK_STATUS(wg_curvature_vertices(m, NULL, &a, NULL), WG_OK);
    CHECK_STATUS(wg_curvature_vertices(m, &o, &b, NULL), WG_OK);
    for (v = 0; a && b && v < a->count; v++)
      same &= a->k1[v] == b->k1[v] && a->k2[v] == b->k2[v];
    CHECK(a && b && same);
  }
  memset(&bad, 0, sizeof bad);
  bad.rings = 9;
  CHECK_STATUS(wg_curvature_resolve_options(&bad, &o, &e), WG_ERR_INVALID_ARG);
  bad.rings = 0;
  bad.weighting = 7;
  CHECK_STATUS(wg_curvature_resolve_options(&bad, &o, &e), WG_ERR_INVALID_ARG);
  bad.weighting = 0;
  bad.allocator.alloc = o.allocator.alloc; /* partial */
  CHECK_STATUS(wg_curvature_resolve_options(&bad, &o, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_curvature_resolve_options(NULL, NULL, &e), WG_ERR_INVALID_ARG);
  wg_curvature_free(a);
  wg_curvature_free(b);
  wg_mesh_free(m);
}

int main(void) {
  test_resolve_options();
  test_straight_corners();
  test_boundary_faces();
  test_reference();
  test_sign();
  test_convergence();
  test_valences();
  test_faces();
  test_cube_sphere();
  test_external();
  test_external_H();
  test_degenerate();
  test_errors();
  test_alloc_failure();
  test_options();
  test_cgal_target();
  return wgt_summary();
}
