/* Tests of section 5 (curvature): the fixed-size kernels of the vertex
 * fits against the general least-squares code, and refilling a result in
 * place (wg_curvature_vertices_into, wg_curvature_faces_into).
 *
 * 1. Equality to rounding: every vertex of jittered meshes (quads, mixed
 *    triangles and quads, triangles; open, closed, strongly jittered) is
 *    estimated twice, by default (fixed-size kernels where they apply) and
 *    with options.general_fit = 1 (the general code everywhere, the
 *    implementation the kernels replaced), for every option set; k1, k2,
 *    H, K relative to the largest curvature, the normals, and the
 *    principal directions (up to sign, scaled by the eigenvalue gap that
 *    conditions them) must agree within 1e-10, the flags exactly.
 * 2. The _into entry points: same results as a fresh call (bit for bit),
 *    the result's arrays reused, sizes or kinds that do not match and bad
 *    input rejected with their statuses and the result left untouched,
 *    allocation failure at every k. */
#include "wgtest.h"
#include "wgt_surfaces.h"

#include <stdint.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ---- surfaces and jittered grids --------------------------------------- */

static const surface SURFACES[5] = {
    {"ellipsoid", s_ellipsoid, -0.8, 0.8, -0.8, 0.8, 0, 0},
    {"torus", s_torus, 0, 2 * M_PI, 0, 2 * M_PI, 1, 1},
    {"saddle", s_saddle, -1, 1, -1, 1, 0, 0},
    {"helicoid", s_helicoid, 0.3, 2.0, 0, 3, 0, 0},
    {"sphere", s_sphere, 0, 2 * M_PI, -1.2, 1.2, 1, 0}};

typedef struct grid {
  const surface *s;
  int nu, nv;
  double jitter; /* fraction of a cell */
  uint64_t seed;
} grid;

static double cell_u(const grid *g) {
  return (g->s->u1 - g->s->u0) / (g->s->periodic_u ? g->nu : g->nu - 1);
}
static double cell_v(const grid *g) {
  return (g->s->v1 - g->s->v0) / (g->s->periodic_v ? g->nv : g->nv - 1);
}

/* Point of grid vertex (i, j), its parameters moved within the cell
 * (along the boundary only on a boundary line). */
static void grid_point(const grid *g, int i, int j, double *out) {
  double ju = 0, jv = 0;
  wg_rng r;
  wg_rng_seed(&r, g->seed * 1000003ull + (uint64_t)j * 65537ull + (uint64_t)i);
  ju = g->jitter * (2 * wg_rng_uniform(&r) - 1);
  jv = g->jitter * (2 * wg_rng_uniform(&r) - 1);
  if (!g->s->periodic_u && (i == 0 || i == g->nu - 1)) ju = 0;
  if (!g->s->periodic_v && (j == 0 || j == g->nv - 1)) jv = 0;
  g->s->X(g->s->u0 + (i + ju) * cell_u(g), g->s->v0 + (j + jv) * cell_v(g),
          out);
}

/* kind 0: quads; 1: quads with some split along either diagonal
 * (valences 4-6); 2: every quad split (triangles). */
static wg_mesh *make_mesh(const grid *g, int kind) {
  int nu = g->nu, nv = g->nv, i, j, nf = 0, nc = 0;
  int qu = g->s->periodic_u ? nu : nu - 1, qv = g->s->periodic_v ? nv : nv - 1;
  double *P = (double *)malloc(sizeof(double) * 3 * (size_t)(nu * nv));
  int *fo = (int *)malloc(sizeof(int) * (size_t)(2 * qu * qv + 1));
  int *fv = (int *)malloc(sizeof(int) * (size_t)(6 * qu * qv));
  wg_mesh *m = NULL;
  for (j = 0; j < nv; j++)
    for (i = 0; i < nu; i++) grid_point(g, i, j, P + 3 * (j * nu + i));
  for (j = 0; j < qv; j++)
    for (i = 0; i < qu; i++) {
      int a = j * nu + i, b = j * nu + (i + 1) % nu;
      int c = ((j + 1) % nv) * nu + (i + 1) % nu, d = ((j + 1) % nv) * nu + i;
      int split = kind == 2 || (kind == 1 && (i + j) % 3 == 0) ? 1
                  : kind == 1 && (i + 2 * j) % 4 == 1       ? 2
                                                            : 0;
      int q[6], n = 0, t;
      if (split == 1) { /* diagonal a-c */
        q[0] = a, q[1] = b, q[2] = c, q[3] = a, q[4] = c, q[5] = d, n = 6;
      } else if (split == 2) { /* diagonal b-d */
        q[0] = a, q[1] = b, q[2] = d, q[3] = b, q[4] = c, q[5] = d, n = 6;
      }
      if (n == 0) {
        fo[nf++] = nc;
        fv[nc++] = a;
        fv[nc++] = b;
        fv[nc++] = c;
        fv[nc++] = d;
      }
      for (t = 0; t < n; t += 3) {
        fo[nf++] = nc;
        fv[nc++] = q[t];
        fv[nc++] = q[t + 1];
        fv[nc++] = q[t + 2];
      }
    }
  fo[nf] = nc;
  if (wg_mesh_create(P, nu * nv, fo, fv, nf, NULL, &m, NULL) != WG_OK) m = NULL;
  free(P);
  free(fo);
  free(fv);
  return m;
}

/* ---- fixed-size kernels vs the general code ----------------------------- */

static void cross3(double *o, const double *a, const double *b) {
  o[0] = a[1] * b[2] - a[2] * b[1];
  o[1] = a[2] * b[0] - a[0] * b[2];
  o[2] = a[0] * b[1] - a[1] * b[0];
}
static double norm3(const double *a) {
  return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

typedef struct difference {
  double k;      /* max |k1 - k1'|, |k2 - k2'|, |H - H'| over the largest |k|;
                    |K - K'| over its square */
  double normal; /* max |n - n'| */
  double dir;    /* max sin(d1, d1') and sin(d2, d2') times (k1-k2)/max|k| */
  int flags;     /* vertices whose flags differ */
  int bitwise;   /* vertices whose k1 differs in any bit */
} difference;

static difference compare(const wg_curvature *a, const wg_curvature *b) {
  difference d;
  double scale = 1e-300;
  int v, k;
  memset(&d, 0, sizeof d);
  for (v = 0; v < b->count; v++) {
    if (fabs(b->k1[v]) > scale) scale = fabs(b->k1[v]);
    if (fabs(b->k2[v]) > scale) scale = fabs(b->k2[v]);
  }
  for (v = 0; v < b->count; v++) {
    double e[4], x[3], dn[3], gap = (b->k1[v] - b->k2[v]) / scale;
    e[0] = fabs(a->k1[v] - b->k1[v]) / scale;
    e[1] = fabs(a->k2[v] - b->k2[v]) / scale;
    e[2] = fabs(a->H[v] - b->H[v]) / scale;
    e[3] = fabs(a->K[v] - b->K[v]) / (scale * scale);
    for (k = 0; k < 4; k++)
      if (!(e[k] <= d.k)) d.k = e[k]; /* NaN sticks */
    for (k = 0; k < 3; k++) dn[k] = a->normal[3 * v + k] - b->normal[3 * v + k];
    if (!(norm3(dn) <= d.normal)) d.normal = norm3(dn);
    cross3(x, a->d1 + 3 * v, b->d1 + 3 * v);
    if (!(norm3(x) * gap <= d.dir)) d.dir = norm3(x) * gap;
    cross3(x, a->d2 + 3 * v, b->d2 + 3 * v);
    if (!(norm3(x) * gap <= d.dir)) d.dir = norm3(x) * gap;
    d.flags += a->flags[v] != b->flags[v];
    d.bitwise += memcmp(a->k1 + v, b->k1 + v, sizeof(double)) != 0;
  }
  return d;
}

typedef struct optset {
  int degree, rings, weighting;
} optset;

static const optset OPTSETS[9] = {
    {0, 0, 0}, /* the default: degree 3, 2 rings, uniform */
    {2, 1, 0}, {2, 2, 0}, {3, 1, 0}, /* degree 3 on 1 ring grows */
    {3, 3, 0}, {3, 2, WG_CURVATURE_WEIGHT_GAUSSIAN},
    {3, 2, WG_CURVATURE_WEIGHT_INVERSE}, {2, 2, WG_CURVATURE_WEIGHT_GAUSSIAN},
    {3, 8, 0}}; /* more samples than the fixed-size path takes */

/* Both paths on m with option set os; returns 1 if they agree. */
static int agree(const wg_mesh *m, const optset *os, const char *what,
                 difference *out) {
  wg_curvature_options o;
  wg_curvature *fast = NULL, *gen = NULL;
  int ok;
  memset(&o, 0, sizeof o);
  o.degree = os->degree;
  o.rings = os->rings;
  o.weighting = os->weighting;
  ok = wg_curvature_vertices(m, &o, &fast, NULL) == WG_OK;
  o.general_fit = 1;
  ok &= wg_curvature_vertices(m, &o, &gen, NULL) == WG_OK;
  if (!ok) {
    CHECKF(0, "%s: estimation failed", what);
    wg_curvature_free(fast);
    wg_curvature_free(gen);
    return 0;
  }
  *out = compare(fast, gen);
  ok = out->k <= 1e-10 && out->normal <= 1e-10 && out->dir <= 1e-10 &&
       out->flags == 0;
  CHECKF(ok, "%s deg %d rings %d w %d: fixed-size vs general: k %.2e n %.2e "
         "dir %.2e, %d flags differ",
         what, os->degree, os->rings, os->weighting, out->k, out->normal,
         out->dir, out->flags);
  wg_curvature_free(fast);
  wg_curvature_free(gen);
  return ok;
}

static void test_fast_vs_general(void) {
  static const char *const KINDS[3] = {"quads", "mixed", "triangles"};
  double worst_k = 0, worst_n = 0, worst_d = 0;
  int s, kind, j, cases = 0, identical = 0;
  for (s = 0; s < 5; s++)
    for (kind = 0; kind < 3; kind++)
      for (j = 0; j < 2; j++) { /* jitter 1/4 and 0.45 of a cell */
        grid g;
        wg_mesh *m;
        char what[96];
        size_t q;
        g.s = &SURFACES[s];
        g.nu = 31;
        g.nv = 23;
        g.jitter = j ? 0.45 : 0.25;
        g.seed = 11 + (uint64_t)(3 * s + kind);
        m = make_mesh(&g, kind);
        CHECKF(m != NULL, "%s %s mesh", g.s->name, KINDS[kind]);
        if (!m) continue;
        snprintf(what, sizeof what, "%s %s jitter %.2f", g.s->name,
                 KINDS[kind], g.jitter);
        for (q = 0; q < sizeof OPTSETS / sizeof OPTSETS[0]; q++) {
          difference d;
          if (!agree(m, &OPTSETS[q], what, &d)) continue;
          cases++;
          if (d.k > worst_k) worst_k = d.k;
          if (d.normal > worst_n) worst_n = d.normal;
          if (d.dir > worst_d) worst_d = d.dir;
          identical += d.bitwise == 0;
        }
        wg_mesh_free(m);
      }
  /* the kernels do the general code's operations in its order, so
   * without contraction into fused multiply-adds (which ISO C modes do not
   * do) every case is identical bit for bit; the bar asserted is the
   * tolerance above */
  /* strips three vertices wide: neighbourhoods with enough samples whose
   * cubic fit is singular across the strip, so the kernels' factorisation
   * rejects them and the general code takes over (flag DEGENERATE) */
  for (s = 0; s < 3; s += 2)
    for (kind = 0; kind < 3; kind++) {
      grid g;
      wg_mesh *m;
      char what[96];
      size_t q;
      g.s = &SURFACES[s];
      g.nu = 25;
      g.nv = 3;
      g.jitter = 0.25;
      g.seed = 5;
      m = make_mesh(&g, kind);
      CHECK(m != NULL);
      if (!m) continue;
      snprintf(what, sizeof what, "%s %s strip", g.s->name, KINDS[kind]);
      for (q = 0; q < sizeof OPTSETS / sizeof OPTSETS[0]; q++) {
        difference d;
        if (!agree(m, &OPTSETS[q], what, &d)) continue;
        cases++;
        identical += d.bitwise == 0;
        if (d.k > worst_k) worst_k = d.k;
        if (d.normal > worst_n) worst_n = d.normal;
        if (d.dir > worst_d) worst_d = d.dir;
      }
      wg_mesh_free(m);
    }
  printf("info: fixed-size vs general kernels, %d mesh x option cases (%d "
         "bit for bit identical in k1): max relative k difference %.2e, "
         "normal %.2e, direction x gap %.2e\n",
         cases, identical, worst_k, worst_n, worst_d);
}

/* ---- refilling a result in place ---------------------------------------- */

static int same_arrays(const wg_curvature *a, const wg_curvature *b) {
  size_t n = (size_t)a->count;
  int ok = a->count == b->count;
  ok = ok && !memcmp(a->k1, b->k1, n * sizeof(double)) &&
       !memcmp(a->k2, b->k2, n * sizeof(double)) &&
       !memcmp(a->H, b->H, n * sizeof(double)) &&
       !memcmp(a->K, b->K, n * sizeof(double)) &&
       !memcmp(a->d1, b->d1, 3 * n * sizeof(double)) &&
       !memcmp(a->d2, b->d2, 3 * n * sizeof(double)) &&
       !memcmp(a->normal, b->normal, 3 * n * sizeof(double)) &&
       !memcmp(a->flags, b->flags, n);
  if (ok && a->mean_k1)
    ok = b->mean_k1 && !memcmp(a->mean_k1, b->mean_k1, n * sizeof(double)) &&
         !memcmp(a->mean_k2, b->mean_k2, n * sizeof(double));
  return ok;
}

/* A deep copy through malloc (to compare against after a failed call). */
static wg_curvature *snapshot(const wg_curvature *c) {
  size_t n = (size_t)c->count;
  wg_curvature *s = (wg_curvature *)calloc(1, sizeof *s);
  s->count = c->count;
  s->k1 = (double *)malloc(n * sizeof(double) + 1);
  s->k2 = (double *)malloc(n * sizeof(double) + 1);
  s->H = (double *)malloc(n * sizeof(double) + 1);
  s->K = (double *)malloc(n * sizeof(double) + 1);
  s->d1 = (double *)malloc(3 * n * sizeof(double) + 1);
  s->d2 = (double *)malloc(3 * n * sizeof(double) + 1);
  s->normal = (double *)malloc(3 * n * sizeof(double) + 1);
  s->flags = (unsigned char *)malloc(n + 1);
  memcpy(s->k1, c->k1, n * sizeof(double));
  memcpy(s->k2, c->k2, n * sizeof(double));
  memcpy(s->H, c->H, n * sizeof(double));
  memcpy(s->K, c->K, n * sizeof(double));
  memcpy(s->d1, c->d1, 3 * n * sizeof(double));
  memcpy(s->d2, c->d2, 3 * n * sizeof(double));
  memcpy(s->normal, c->normal, 3 * n * sizeof(double));
  memcpy(s->flags, c->flags, n);
  if (c->mean_k1) {
    s->mean_k1 = (double *)malloc(n * sizeof(double) + 1);
    s->mean_k2 = (double *)malloc(n * sizeof(double) + 1);
    memcpy(s->mean_k1, c->mean_k1, n * sizeof(double));
    memcpy(s->mean_k2, c->mean_k2, n * sizeof(double));
  }
  return s;
}

static void snapshot_free(wg_curvature *s) {
  if (!s) return;
  free(s->k1);
  free(s->k2);
  free(s->H);
  free(s->K);
  free(s->d1);
  free(s->d2);
  free(s->normal);
  free(s->flags);
  free(s->mean_k1);
  free(s->mean_k2);
  free(s);
}

static wg_status run(const wg_mesh *m, const wg_curvature_options *o,
                     wg_curvature **c, int faces) {
  return faces ? wg_curvature_faces(m, o, c, NULL)
               : wg_curvature_vertices(m, o, c, NULL);
}

static wg_status run_into(const wg_mesh *m, const wg_curvature_options *o,
                          wg_curvature *c, int faces, wg_error *e) {
  return faces ? wg_curvature_faces_into(m, o, c, e)
               : wg_curvature_vertices_into(m, o, c, e);
}

/* The result of a moved mesh refilled in place equals a fresh estimate,
 * bit for bit, in the same arrays, and nothing is left allocated. */
static void test_into_reuse(wg_mesh *m, int faces) {
  const char *kind = faces ? "faces" : "vertices";
  wg_curvature *c = NULL, *fresh = NULL;
  wgt_counting cnt_fresh, cnt_into;
  wg_curvature_options o;
  double *k1 = NULL, *nrm = NULL;
  int v, ok;
  CHECK_STATUS(run(m, NULL, &c, faces), WG_OK);
  if (!c) return;
  k1 = c->k1;
  nrm = c->normal;
  for (v = 0; v < 3 * m->num_vertices; v++) m->positions[v] *= 1.5;
  memset(&o, 0, sizeof o);
  o.allocator = wgt_counting_allocator(&cnt_fresh, 0);
  CHECK_STATUS(run(m, &o, &fresh, faces), WG_OK);
  wg_curvature_free(fresh);
  fresh = NULL;
  o.allocator = wgt_counting_allocator(&cnt_into, 0);
  CHECK_STATUS(run_into(m, &o, c, faces, NULL), WG_OK);
  CHECKF(c->k1 == k1 && c->normal == nrm && cnt_into.live == 0 &&
             cnt_into.calls < cnt_fresh.calls,
         "%s _into: result arrays reused (%ld allocations, %ld for a fresh "
         "result), nothing left allocated",
         kind, cnt_into.calls, cnt_fresh.calls);
  CHECK_STATUS(run(m, NULL, &fresh, faces), WG_OK);
  ok = fresh && same_arrays(c, fresh);
  CHECKF(ok, "%s _into: same numbers as a fresh call, bit for bit", kind);
  wg_curvature_free(fresh);
  for (v = 0; v < 3 * m->num_vertices; v++) m->positions[v] /= 1.5;
  wg_curvature_free(c);
}

/* Sizes, kinds and input that do not fit: the status, c untouched. */
static void test_into_errors(const wg_mesh *m, const wg_mesh *other) {
  wg_curvature *cv = NULL, *cf = NULL, *sv, *sf;
  wg_curvature_options o;
  wg_error e;
  wg_mesh *bad = NULL;
  CHECK_STATUS(wg_curvature_vertices(m, NULL, &cv, NULL), WG_OK);
  CHECK_STATUS(wg_curvature_faces(m, NULL, &cf, NULL), WG_OK);
  if (!cv || !cf) {
    wg_curvature_free(cv);
    wg_curvature_free(cf);
    return;
  }
  sv = snapshot(cv);
  sf = snapshot(cf);
  CHECK_STATUS(wg_curvature_vertices_into(other, NULL, cv, &e),
               WG_ERR_INVALID_ARG);
  CHECKF(strstr(e.what, "vertices") != NULL, "size mismatch message: %s",
         e.what);
  CHECK_STATUS(wg_curvature_faces_into(other, NULL, cf, NULL),
               WG_ERR_INVALID_ARG);
  /* m has as many faces as vertices (a torus), so only the kind differs */
  CHECK(m->num_faces == m->num_vertices);
  CHECK_STATUS(wg_curvature_faces_into(m, NULL, cv, &e), WG_ERR_INVALID_ARG);
  CHECKF(strstr(e.what, "vertex result") != NULL, "kind mismatch message: %s",
         e.what);
  CHECK_STATUS(wg_curvature_vertices_into(m, NULL, cf, NULL),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_curvature_vertices_into(NULL, NULL, cv, NULL),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_curvature_vertices_into(m, NULL, NULL, NULL),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_curvature_faces_into(NULL, NULL, cf, NULL),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_curvature_faces_into(m, NULL, NULL, NULL),
               WG_ERR_INVALID_ARG);
  memset(&o, 0, sizeof o);
  o.rings = 9;
  CHECK_STATUS(wg_curvature_vertices_into(m, &o, cv, NULL), WG_ERR_INVALID_ARG);
  o.rings = 0;
  o.degree = 5;
  CHECK_STATUS(wg_curvature_faces_into(m, &o, cf, NULL), WG_ERR_INVALID_ARG);
  /* a NaN coordinate: the vertex named, nothing written */
  if (wg_mesh_create(m->positions, m->num_vertices, m->face_offsets,
                     m->face_vertices, m->num_faces, NULL, &bad,
                     NULL) == WG_OK) {
    bad->positions[3 * 7 + 1] = sqrt(-1.0);
    CHECK_STATUS(wg_curvature_vertices_into(bad, NULL, cv, &e),
                 WG_ERR_NONFINITE);
    CHECK(e.index == 7);
    CHECK_STATUS(wg_curvature_faces_into(bad, NULL, cf, NULL),
                 WG_ERR_NONFINITE);
    wg_mesh_free(bad);
  }
  CHECKF(same_arrays(cv, sv) && same_arrays(cf, sf),
         "_into: results untouched by every failed call");
  /* a missing array is refused, not written through */
  {
    double *keep = cv->H;
    cv->H = NULL;
    CHECK_STATUS(wg_curvature_vertices_into(m, NULL, cv, NULL),
                 WG_ERR_INVALID_ARG);
    cv->H = keep;
  }
  snapshot_free(sv);
  snapshot_free(sf);
  wg_curvature_free(cv);
  wg_curvature_free(cf);
}

/* The k-th allocation fails, for every k until the call succeeds: NOMEM,
 * nothing leaked, c untouched; then the right numbers. */
static void test_into_alloc_failure(const wg_mesh *m, wg_mesh *moved) {
  int faces;
  for (faces = 0; faces < 2; faces++) {
    wg_curvature *c = NULL, *before, *want = NULL;
    long k;
    int ok = 1, done = 0;
    CHECK_STATUS(run(m, NULL, &c, faces), WG_OK);
    CHECK_STATUS(run(moved, NULL, &want, faces), WG_OK);
    if (!c || !want) {
      wg_curvature_free(c);
      wg_curvature_free(want);
      continue;
    }
    before = snapshot(c);
    for (k = 1; k < 100 && !done; k++) {
      wgt_counting cnt;
      wg_curvature_options o;
      wg_status s;
      memset(&o, 0, sizeof o);
      o.allocator = wgt_counting_allocator(&cnt, k);
      s = run_into(moved, &o, c, faces, NULL);
      if (s == WG_OK) {
        done = 1;
        ok &= cnt.failures == 0 && cnt.live == 0 && same_arrays(c, want);
      } else {
        ok &= s == WG_ERR_NOMEM && cnt.live == 0 && same_arrays(c, before);
      }
    }
    CHECKF(done && ok, "%s _into: allocation failure at every k (up to %ld)",
           faces ? "faces" : "vertices", k);
    snapshot_free(before);
    wg_curvature_free(c);
    wg_curvature_free(want);
  }
}

static void test_into(void) {
  grid g, g2;
  wg_mesh *m, *other, *moved = NULL;
  g.s = &SURFACES[1]; /* torus: closed, as many faces as vertices */
  g.nu = 14;
  g.nv = 9;
  g.jitter = 0.25;
  g.seed = 3;
  g2 = g;
  g2.nv = 10;
  m = make_mesh(&g, 0);
  other = make_mesh(&g2, 0);
  CHECK(m != NULL && other != NULL);
  if (m && other) {
    int v;
    test_into_reuse(m, 0);
    test_into_reuse(m, 1);
    test_into_errors(m, other);
    if (wg_mesh_create(m->positions, m->num_vertices, m->face_offsets,
                       m->face_vertices, m->num_faces, NULL, &moved,
                       NULL) == WG_OK) {
      for (v = 0; v < moved->num_vertices; v++)
        moved->positions[3 * v + 2] *= 1.3;
      test_into_alloc_failure(m, moved);
      wg_mesh_free(moved);
    }
  }
  wg_mesh_free(m);
  wg_mesh_free(other);
}

int main(void) {
  test_fast_vs_general();
  test_into();
  return wgt_summary();
}
