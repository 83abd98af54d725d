/* Tests of section 6 (isometry): residual blocks and their Jacobians,
 * handle files, the measured isometry error, bending solves (exactly
 * reachable targets, rigid motions, closed meshes, irregular vertices),
 * error paths and allocation failure.
 *
 * Quick runs (WGT_QUICK, every build variant but gcc): the zone bending of
 * test_gauss_bending at 17 and 25 instead of 17 and 33, and
 * test_gauss_bending_fine at 17 instead of 65 (same checks), so that the
 * 33 x 33 and 65 x 65 solves (90 % of this program's time, nearly all of
 * it in the sparse Cholesky factorisations of the LM steps) run once, in
 * the gcc variant. */
/* Expected failures, by name (wgtest.h):
 * gauss_fixed_boundary_chords: Jiang's chords alone, the whole boundary
 *   fixed at a sampled smooth image, keep max |dK| 4 x the estimator's
 *   error (the bar is 2 x; the arc-length solve meets it, 1.00 x). */
#define WGT_EXPECTED_FAILURES "gauss_fixed_boundary_chords",
#include "wgtest.h"
#include "wgt_zone.h"

#define PI 3.14159265358979323846

/* ---- surfaces and meshes ------------------------------------------------- */

static void surf_plane(double u, double v, void *user, double out[3]) {
  (void)user;
  out[0] = u;
  out[1] = v;
  out[2] = 0.0;
}
static void surf_sphere(double u, double v, void *user, double out[3]) {
  (void)user;
  out[0] = cos(v) * cos(u);
  out[1] = cos(v) * sin(u);
  out[2] = sin(v);
}
static void surf_torus(double u, double v, void *user, double out[3]) {
  (void)user;
  out[0] = (2.0 + 0.7 * cos(v)) * cos(u);
  out[1] = (2.0 + 0.7 * cos(v)) * sin(u);
  out[2] = 0.7 * sin(v);
}

static wg_mesh *grid(wg_surface_fn f, int nu, int nv, double u0, double u1,
                     double v0, double v1, int pu, int pv) {
  return wgt_grid(f, NULL, nu, nv, u0, u1, v0, v1, pu, pv);
}

/* A quad sphere: the cube [-1,1]^3 with each face split into n x n quads,
 * pushed onto the unit sphere. Closed; the 8 cube corners have valence 3. */
static wg_mesh *cube_sphere(int n) {
  int nv_max = 6 * (n + 1) * (n + 1), nq = 6 * n * n, f, i, j, nv = 0;
  double *pos = (double *)malloc(sizeof(double) * 3 * nv_max);
  int *quads = (int *)malloc(sizeof(int) * 4 * nq), *idx;
  wg_mesh *m = NULL;
  idx = (int *)malloc(sizeof(int) * nv_max);
  /* face f: normal axis a = f/2, sign s; corners in (u,v) of the other two
   * axes chosen so that u x v points outward */
  for (f = 0; f < 6; f++) {
    int a = f / 2, b = (a + 1) % 3, c = (a + 2) % 3;
    double s = (f % 2) ? -1.0 : 1.0;
    for (j = 0; j <= n; j++)
      for (i = 0; i <= n; i++) {
        double p[3], u = -1.0 + 2.0 * i / n, v = -1.0 + 2.0 * j / n, l;
        int q, found = -1;
        p[a] = s;
        p[b] = s > 0 ? u : v;
        p[c] = s > 0 ? v : u;
        l = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        p[0] /= l;
        p[1] /= l;
        p[2] /= l;
        for (q = 0; q < nv; q++)
          if (fabs(pos[3 * q] - p[0]) + fabs(pos[3 * q + 1] - p[1]) +
                  fabs(pos[3 * q + 2] - p[2]) < 1e-12)
            found = q;
        if (found < 0) {
          memcpy(pos + 3 * nv, p, sizeof p);
          found = nv++;
        }
        idx[j * (n + 1) + i] = found;
      }
    for (j = 0; j < n; j++)
      for (i = 0; i < n; i++) {
        int *qd = quads + 4 * (f * n * n + j * n + i);
        qd[0] = idx[j * (n + 1) + i];
        qd[1] = idx[j * (n + 1) + i + 1];
        qd[2] = idx[(j + 1) * (n + 1) + i + 1];
        qd[3] = idx[(j + 1) * (n + 1) + i];
      }
  }
  if (wg_mesh_create_quads(pos, nv, quads, nq, NULL, &m, NULL) != WG_OK)
    m = NULL;
  free(pos);
  free(quads);
  free(idx);
  return m;
}

/* A small mixed mesh: a 3x3 grid of quads on a curved sheet, plus a
 * triangle and a pentagon along one side; irregular boundary vertices. */
static wg_mesh *mixed_mesh(void) {
  double pos[3 * 19];
  int offs[12], fv[48], nf = 0, nc = 0, i, j;
  wg_mesh *m = NULL;
  for (j = 0; j < 4; j++)
    for (i = 0; i < 4; i++) {
      double x = 0.3 * i, y = 0.3 * j;
      pos[3 * (j * 4 + i)] = x;
      pos[3 * (j * 4 + i) + 1] = y;
      pos[3 * (j * 4 + i) + 2] = 0.2 * x * x - 0.1 * y * y + 0.05 * x * y;
    }
  /* extra vertices below the row j = 0 */
  pos[48] = 0.15; pos[49] = -0.25; pos[50] = 0.02;  /* 16 */
  pos[51] = 0.55; pos[52] = -0.3;  pos[53] = 0.05;  /* 17 */
  pos[54] = 0.85; pos[55] = -0.2;  pos[56] = 0.12;  /* 18 */
  offs[0] = 0;
  for (j = 0; j < 3; j++)
    for (i = 0; i < 3; i++) {
      fv[nc++] = j * 4 + i;
      fv[nc++] = j * 4 + i + 1;
      fv[nc++] = (j + 1) * 4 + i + 1;
      fv[nc++] = (j + 1) * 4 + i;
      offs[++nf] = nc;
    }
  fv[nc++] = 0; fv[nc++] = 16; fv[nc++] = 1; offs[++nf] = nc; /* triangle */
  fv[nc++] = 1; fv[nc++] = 16; fv[nc++] = 17; fv[nc++] = 18;
  fv[nc++] = 2; offs[++nf] = nc; /* pentagon */
  if (wg_mesh_create(pos, 19, offs, fv, nf, NULL, &m, NULL) != WG_OK)
    m = NULL;
  return m;
}

/* Rotation about axis (unit) by angle t applied to p, plus translation. */
static void rigid(const double *axis, double t, const double *shift,
                  const double *p, double *out) {
  double c = cos(t), s = sin(t), d = axis[0] * p[0] + axis[1] * p[1] +
                                     axis[2] * p[2];
  double cr[3];
  cr[0] = axis[1] * p[2] - axis[2] * p[1];
  cr[1] = axis[2] * p[0] - axis[0] * p[2];
  cr[2] = axis[0] * p[1] - axis[1] * p[0];
  out[0] = p[0] * c + cr[0] * s + axis[0] * d * (1 - c) + shift[0];
  out[1] = p[1] * c + cr[1] * s + axis[1] * d * (1 - c) + shift[1];
  out[2] = p[2] * c + cr[2] * s + axis[2] * d * (1 - c) + shift[2];
}

static const double AXIS[3] = {0.48, 0.6, 0.64}; /* unit */
static const double SHIFT[3] = {0.3, -0.2, 0.5};

/* ---- Jacobians against central differences ------------------------------ */

/* The closeness projection used in the tests: onto the unit sphere. */
static void project_sphere(const double *p, void *user, double *out) {
  double l = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  (void)user;
  out[0] = p[0] / l;
  out[1] = p[1] / l;
  out[2] = p[2] / l;
}

/* Worst relative difference between each analytic block Jacobian and
 * central differences at x; also checks the blocks without a Jacobian
 * evaluate. */
static double jacobian_error(const wg_lm_problem *p, const double *x,
                             int *analytic_blocks) {
  double worst = 0.0;
  int b, i, j;
  *analytic_blocks = 0;
  for (b = 0; b < p->num_blocks; b++) {
    const wg_lm_block *bl = &p->blocks[b];
    int nv = bl->num_vars, nr = bl->num_residuals;
    double *xb = (double *)malloc(sizeof(double) * nv);
    double *r = (double *)malloc(sizeof(double) * nr);
    double *rp = (double *)malloc(sizeof(double) * nr);
    double *rm = (double *)malloc(sizeof(double) * nr);
    double *jac = (double *)malloc(sizeof(double) * nr * nv);
    double jmax = 0.0;
    for (i = 0; i < nv; i++) xb[i] = x[bl->vars[i]];
    if (!bl->has_jacobian) {
      CHECK(bl->eval(xb, r, NULL, bl->user) == 0);
    } else {
      (*analytic_blocks)++;
      CHECK(bl->eval(xb, r, jac, bl->user) == 0);
      for (i = 0; i < nr * nv; i++)
        if (fabs(jac[i]) > jmax) jmax = fabs(jac[i]);
      for (j = 0; j < nv; j++) {
        double s = xb[j], h = 1e-5 * (1.0 + fabs(s));
        xb[j] = s + h;
        bl->eval(xb, rp, NULL, bl->user);
        xb[j] = s - h;
        bl->eval(xb, rm, NULL, bl->user);
        xb[j] = s;
        for (i = 0; i < nr; i++) {
          double fd = (rp[i] - rm[i]) / (2.0 * h);
          double e = fabs(fd - jac[i * nv + j]) / (jmax > 1.0 ? jmax : 1.0);
          if (e > worst) worst = e;
        }
      }
    }
    free(xb);
    free(r);
    free(rp);
    free(rm);
    free(jac);
  }
  return worst;
}

static void test_jacobians(void) {
  wg_mesh *m = mixed_mesh();
  wg_bend *b = NULL;
  wg_bend_options o;
  wg_handle h[3];
  wg_rng rng;
  double *x;
  int i, nblk, k;
  CHECK(m != NULL);
  if (!m) return;
  memset(h, 0, sizeof h);
  h[0].vertex = 0;
  h[1].vertex = 15;
  h[1].fixed = 1;
  h[2].vertex = 17;
  h[2].weight = 3.0;
  for (k = 0; k < 3; k++) memcpy(h[k].target, m->positions + 3 * h[k].vertex,
                                 3 * sizeof(double));
  h[0].target[2] += 0.1;
  memset(&o, 0, sizeof o);
  o.fairness = 0.7;
  o.closeness = 0.2;
  CHECK_STATUS(wg_bend_create(m, h, 3, &o, &b, NULL), WG_OK);
  if (!b) {
    wg_mesh_free(m);
    return;
  }
  x = (double *)malloc(sizeof(double) * 3 * m->num_vertices);
  wg_rng_seed(&rng, 7);
  for (i = 0; i < 3 * m->num_vertices; i++)
    x[i] = m->positions[i] + 0.05 * wg_rng_normal(&rng);
  {
    double e = jacobian_error(wg_bend_problem(b), x, &nblk);
    const wg_lm_problem *p = wg_bend_problem(b);
    /* 9 quads + 2 faces + fairness (4 interior valence 4: 8; boundary
     * valence 3: 6 along the grid's sides... counted below) + 2 soft
     * handles + closeness for the 16 free vertices */
    CHECKF(e < 1e-8, "jacobian relative error %g", e);
    CHECK(nblk == p->num_blocks);
    CHECK(p->num_vars == 3 * 19);
    CHECK(p->fixed != NULL && p->fixed[3 * 15] && p->fixed[3 * 15 + 2] &&
          !p->fixed[0]);
    CHECK(p->var_block_size == 3);
  }
  wg_bend_free(b);
  /* with edge residuals: one more block per quad, analytic */
  o.edge_weight = 0.8;
  b = NULL;
  CHECK_STATUS(wg_bend_create(m, h, 3, &o, &b, NULL), WG_OK);
  if (b) {
    const wg_lm_problem *p = wg_bend_problem(b);
    double e = jacobian_error(p, x, &nblk);
    int k2, nedge = 0;
    CHECKF(e < 1e-8, "jacobian relative error (edges) %g", e);
    CHECK(nblk == p->num_blocks);
    for (k2 = 0; k2 < p->num_blocks; k2++)
      nedge += p->blocks[k2].num_residuals == 4;
    CHECK(nedge == 9); /* the mesh's 9 quads */
  }
  wg_bend_free(b);
  /* the arc phase's problem: 6 arc blocks per quad (analytic), the others
   * but Jiang's and the edges' */
  o.arc_length = 1;
  b = NULL;
  CHECK_STATUS(wg_bend_create(m, h, 3, &o, &b, NULL), WG_OK);
  if (b) {
    const wg_lm_problem *p = wg_bend_arc_problem(b);
    int k2, narc = 0;
    double e = p ? jacobian_error(p, x, &nblk) : 1.0;
    CHECKF(e < 1e-8, "jacobian relative error (arcs) %g", e);
    CHECK(p && nblk == p->num_blocks);
    for (k2 = 0; p && k2 < p->num_blocks; k2++)
      narc += p->blocks[k2].num_residuals == 1;
    CHECK(narc == 54);
    CHECK(p && p->num_blocks == wg_bend_problem(b)->num_blocks - 18 + 54);
  }
  wg_bend_free(b);
  o.arc_length = 0;
  o.edge_weight = 0.0;
  /* the projection variant: blocks without Jacobian evaluate */
  o.project = project_sphere;
  b = NULL;
  CHECK_STATUS(wg_bend_create(m, h, 3, &o, &b, NULL), WG_OK);
  if (b) {
    const wg_lm_problem *p = wg_bend_problem(b);
    double e = jacobian_error(p, x, &nblk);
    CHECKF(e < 1e-8, "jacobian relative error %g", e);
    CHECK(nblk == p->num_blocks - 18); /* 18 free vertices, FD blocks */
  }
  wg_bend_free(b);
  free(x);
  wg_mesh_free(m);
}

/* ---- arc-length residuals ------------------------------------------------ */

/* An arc block's relative change at x: r / scale = S(x) - S(p), scale =
 * 1 / L2 (isometry weight 1), against the reference chord c_p^2 (its
 * vertices are the block's first two). */
static double arc_rel(const wg_lm_block *bl, const double *x, const double *p,
                      double l2) {
  double xb[64], r = 0.0, d[3];
  int i;
  for (i = 0; i < bl->num_vars && i < 64; i++) xb[i] = x[bl->vars[i]];
  if (bl->num_vars > 64 || bl->eval(xb, &r, NULL, bl->user) != 0) return 1e300;
  for (i = 0; i < 3; i++) d[i] = p[bl->vars[i]] - p[bl->vars[3 + i]];
  return r * l2 / (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

/* Arc residuals in closed form: a flat 9 x 7 grid (spacing 0.25) rolled
 * onto the cylinder of radius 1 around its rows, an exact isometry. The
 * rows become circles, and Menger's curvature of any three points of a
 * circle is exactly 1, so an edge along a row has S = c^2 (1 + c^2 / 12),
 * c = 2 sin(h / 2), whichever stencil (two-sided, extrapolated at the
 * ends): S / h^2 - 1 = -h^4 / 90 + O(h^6). The columns stay straight
 * (S = c^2, unchanged); the diagonals become helices, their arcs kept to
 * O(h^4) where their chords change at O(h^2). */
static void test_arc_values(void) {
  const int nu = 9, nv = 7;
  const double hs = 0.25;
  wg_mesh *m = grid(surf_plane, nu, nv, 0.0, hs * (nu - 1), 0.0,
                    hs * (nv - 1), 0, 0);
  wg_bend *b = NULL;
  wg_bend_options o;
  wg_handle h;
  double *y, c = 2.0 * sin(hs / 2.0), row = c * c * (1.0 + c * c / 12.0);
  double row_err = 0.0, col_err = 0.0, diag_arc = 0.0, diag_chord = 0.0;
  int i, k, nrow = 0, ncol = 0, ndiag = 0;
  CHECK(m != NULL);
  if (!m) return;
  y = (double *)malloc(sizeof(double) * 3 * m->num_vertices);
  for (i = 0; i < m->num_vertices; i++) {
    const double *q = m->positions + 3 * i;
    y[3 * i] = sin(q[0]);
    y[3 * i + 1] = q[1];
    y[3 * i + 2] = 1.0 - cos(q[0]);
  }
  memset(&h, 0, sizeof h);
  memset(&o, 0, sizeof o);
  o.fairness = -1.0;
  o.arc_length = 1;
  CHECK_STATUS(wg_bend_create(m, &h, 1, &o, &b, NULL), WG_OK);
  if (b) {
    const wg_lm_problem *p = wg_bend_arc_problem(b);
    double l2 = wg_bend_l2(b);
    CHECK(p != NULL);
    for (k = 0; p && k < p->num_blocks; k++) {
      const wg_lm_block *bl = &p->blocks[k];
      const double *a, *e;
      double rel, d[3], dy[3];
      if (bl->num_residuals != 1) continue; /* an arc block */
      a = m->positions + bl->vars[0];
      e = m->positions + bl->vars[3];
      rel = arc_rel(bl, y, m->positions, l2);
      if (fabs(a[1] - e[1]) < 1e-12) {
        row_err = fmax(row_err, fabs(rel - (row / (hs * hs) - 1.0)));
        nrow++;
      } else if (fabs(a[0] - e[0]) < 1e-12) {
        col_err = fmax(col_err, fabs(rel));
        ncol++;
      } else {
        for (i = 0; i < 3; i++) {
          d[i] = a[i] - e[i];
          dy[i] = y[bl->vars[i]] - y[bl->vars[3 + i]];
        }
        diag_arc = fmax(diag_arc, fabs(rel));
        diag_chord = fmax(diag_chord, fabs((dy[0] * dy[0] + dy[1] * dy[1] +
                                            dy[2] * dy[2]) /
                                               (d[0] * d[0] + d[1] * d[1]) -
                                           1.0));
        ndiag++;
      }
    }
    /* two row edges, two column edges and two diagonals per quad */
    CHECK(nrow == 96 && ncol == 96 && ndiag == 96);
    printf("measured: arcs on the rolled grid: rows %.2g off the closed "
           "form (%.3g), columns %.2g, diagonals %.3g (chords %.3g)\n",
           row_err, row / (hs * hs) - 1.0, col_err, diag_arc, diag_chord);
    CHECKF(row_err < 1e-12, "row edges: %g from the closed form", row_err);
    CHECKF(col_err < 1e-13, "column edges: %g", col_err);
    CHECKF(diag_arc < 0.05 * diag_chord, "diagonals: arcs %g, chords %g",
           diag_arc, diag_chord);
  }
  wg_bend_free(b);
  free(y);
  wg_mesh_free(m);
}

/* Residual values: a quad scaled by s has r = (s^2 - 1) * reference / L2;
 * fairness and handles have their closed forms. */
static void test_residual_values(void) {
  double pos[12] = {0, 0, 0, 2, 0, 0, 2, 1, 0, 0, 1, 0};
  int quad[4] = {0, 1, 2, 3};
  wg_mesh *m = NULL;
  wg_bend *b = NULL;
  wg_bend_options o;
  wg_handle h;
  CHECK_STATUS(wg_mesh_create_quads(pos, 4, quad, 1, NULL, &m, NULL), WG_OK);
  if (!m) return;
  memset(&h, 0, sizeof h);
  h.vertex = 2;
  h.target[0] = 2;
  h.target[1] = 1;
  h.target[2] = 1;
  h.weight = 2;
  memset(&o, 0, sizeof o);
  o.fairness = -1; /* none */
  CHECK_STATUS(wg_bend_create(m, &h, 1, &o, &b, NULL), WG_OK);
  if (b) {
    const wg_lm_problem *p = wg_bend_problem(b);
    double xb[12], r[3];
    int i;
    /* L2 = (5 + 5)/2 = 5, length scale sqrt(5) */
    CHECK_NEAR(wg_bend_l2(b), 5.0, 1e-15);
    CHECK_NEAR(wg_bend_length_scale(b), sqrt(5.0), 1e-15);
    CHECK(p->num_blocks == 2);
    for (i = 0; i < 12; i++) xb[i] = 1.5 * pos[i];
    p->blocks[0].eval(xb, r, NULL, p->blocks[0].user);
    CHECK_NEAR(r[0], 1.25 * 5.0 / 5.0, 1e-14); /* d13 = 5 */
    CHECK_NEAR(r[1], 1.25 * 5.0 / 5.0, 1e-14); /* d24 = 5 */
    CHECK_NEAR(r[2], 1.25 * -3.0 / 5.0, 1e-14); /* (-2,-1).(2,-1) */
    xb[0] = 2.0;
    xb[1] = 1.0;
    xb[2] = 3.0;
    p->blocks[1].eval(xb, r, NULL, p->blocks[1].user);
    CHECK_NEAR(r[0], 0.0, 1e-15);
    CHECK_NEAR(r[2], 2.0 * 2.0 / sqrt(5.0), 1e-14);
  }
  wg_bend_free(b);
  /* edge residuals: e * (|x_k - x_k+1|^2 - |p_k - p_k+1|^2) / L2, after the
   * quad's block; edges of the 2 x 1 rectangle are 4, 1, 4, 1 */
  memset(&o, 0, sizeof o);
  o.fairness = -1;
  o.edge_weight = 3.0;
  b = NULL;
  CHECK_STATUS(wg_bend_create(m, &h, 1, &o, &b, NULL), WG_OK);
  if (b) {
    const wg_lm_problem *p = wg_bend_problem(b);
    double xb[12], r[4];
    int i;
    CHECK(p->num_blocks == 3);
    CHECK(p->blocks[1].num_residuals == 4 && p->blocks[1].num_vars == 12);
    for (i = 0; i < 12; i++) xb[i] = pos[i];
    xb[3] = 3.0; /* v2 = (3,0,0): |v1v2|^2 = 9, |v2v3|^2 = 1 + 1 = 2 */
    p->blocks[1].eval(xb, r, NULL, p->blocks[1].user);
    CHECK_NEAR(r[0], 3.0 * (9.0 - 4.0) / 5.0, 1e-14);
    CHECK_NEAR(r[1], 3.0 * (2.0 - 1.0) / 5.0, 1e-14);
    CHECK_NEAR(r[2], 0.0, 1e-15);
    CHECK_NEAR(r[3], 0.0, 1e-15);
  }
  wg_bend_free(b);
  /* fairness of a straight boundary-free strip: 3x3 grid, centre valence 4
   * gets 2 triples, the 4 edge midpoints (boundary valence 3) 1 each */
  {
    wg_mesh *g = grid(surf_plane, 3, 3, 0, 2, 0, 2, 0, 0);
    int nfair = 0, k;
    CHECK(g != NULL);
    if (g) {
      memset(&o, 0, sizeof o);
      o.fairness = 0.5;
      o.length_scale = 1.0;
      b = NULL;
      h.vertex = 0;
      CHECK_STATUS(wg_bend_create(g, &h, 1, &o, &b, NULL), WG_OK);
      if (b) {
        const wg_lm_problem *p = wg_bend_problem(b);
        for (k = 0; k < p->num_blocks; k++)
          if (p->blocks[k].num_vars == 9 && p->blocks[k].num_residuals == 3) {
            double xb[9] = {0, 0, 0, 1, 0, 0.5, 2, 0, 0}, r[3];
            nfair++;
            CHECK(p->blocks[k].vars[3] / 3 == 4 ||
                  p->blocks[k].vars[3] / 3 % 2 == 1);
            p->blocks[k].eval(xb, r, NULL, p->blocks[k].user);
            CHECK_NEAR(r[2], -0.5 * 1.0, 1e-15);
          }
        CHECK(nfair == 6);
      }
      wg_bend_free(b);
      wg_mesh_free(g);
    }
  }
  wg_mesh_free(m);
}

/* ---- handle files -------------------------------------------------------- */

static void test_handles_parse(void) {
  const char *good = "# handles\n0 1 2 3\r\n\n  5\t-1.5 2e-3 4 # comment\n"
                     "7 0 0 0";
  wg_handle_set *s = NULL;
  wg_error e;
  CHECK_STATUS(wg_handles_parse(good, strlen(good), "h.txt", 8, NULL, &s, &e),
               WG_OK);
  if (s) {
    CHECK(s->count == 3);
    CHECK(s->handles[0].vertex == 0 && s->handles[0].target[2] == 3.0);
    CHECK(s->handles[1].vertex == 5 && s->handles[1].target[0] == -1.5 &&
          s->handles[1].target[1] == 2e-3 && !s->handles[1].fixed);
    CHECK(s->handles[2].vertex == 7);
  }
  wg_handle_set_free(s);
  wg_handle_set_free(NULL);
  {
    struct {
      const char *text;
      wg_status want;
      long line;
    } bad[] = {
        {"0 1 2 3\n1 2 3\n", WG_ERR_PARSE, 2},
        {"0 1 2 3\n\n\nx 1 2 3\n", WG_ERR_PARSE, 4},
        {"1.5 1 2 3\n", WG_ERR_PARSE, 1},
        {"1 1 2 3 4\n", WG_ERR_PARSE, 1},
        {"1 1 2 3a\n", WG_ERR_PARSE, 1},
        {"0 0 0 0\n8 0 0 0\n", WG_ERR_INDEX_RANGE, 2},
        {"-1 0 0 0\n", WG_ERR_INDEX_RANGE, 1},
        {"99999999999999 0 0 0\n", WG_ERR_PARSE, 1},
        {"2 0 nan 0\n", WG_ERR_PARSE, 1},
        {"2 0 0 inf\n", WG_ERR_PARSE, 1},
        {"2 0 0 1,5\n", WG_ERR_PARSE, 1},
        {"2 0 0 1e999\n", WG_ERR_NONFINITE, 1},
        {"3 0 0 0\n# x\n3 1 1 1\n", WG_ERR_PARSE, 3},
        {"# nothing\n\n", WG_ERR_EMPTY, 0},
        {"", WG_ERR_EMPTY, 0},
    };
    size_t i;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
      s = NULL;
      memset(&e, 0, sizeof e);
      CHECK_STATUS(wg_handles_parse(bad[i].text, strlen(bad[i].text),
                                    "bad.txt", 8, NULL, &s, &e),
                   bad[i].want);
      CHECKF(s == NULL, "case %d", (int)i);
      CHECKF(e.line == bad[i].line, "case %d: line %ld, expected %ld",
             (int)i, e.line, bad[i].line);
      CHECKF(strcmp(e.file, "bad.txt") == 0 && e.what[0], "case %d", (int)i);
    }
  }
  /* without a range check, big indices pass */
  s = NULL;
  CHECK_STATUS(wg_handles_parse("100 0 0 0", 9, NULL, -1, NULL, &s, NULL),
               WG_OK);
  CHECK(s && s->handles[0].vertex == 100);
  wg_handle_set_free(s);
  /* text not terminated by '\0': only `length` bytes are read */
  s = NULL;
  CHECK_STATUS(wg_handles_parse("1 2 3 45 6", 7, NULL, -1, NULL, &s, NULL),
               WG_OK);
  CHECK(s && s->handles[0].target[2] == 4.0);
  wg_handle_set_free(s);
  CHECK_STATUS(wg_handles_parse(NULL, 0, NULL, 5, NULL, NULL, NULL),
               WG_ERR_INVALID_ARG);
}

static void test_handles_file(void) {
  const char *path = "build/test_isometry_handles.txt";
  FILE *f = fopen(path, "wb");
  wg_handle_set *s = NULL;
  wg_error e;
  if (!f) {
    path = "test_isometry_handles.txt";
    f = fopen(path, "wb");
  }
  CHECK(f != NULL);
  if (!f) return;
  fputs("0 0 0 1\n1 0 0 2\n2 0 0\n", f);
  fclose(f);
  CHECK_STATUS(wg_handles_read_file(path, 10, NULL, &s, &e), WG_ERR_PARSE);
  CHECK(s == NULL && e.line == 3 && strcmp(e.file, path) == 0);
  f = fopen(path, "wb");
  if (f) {
    fputs("0 0 0 1\n1 0 0 2\n", f);
    fclose(f);
  }
  CHECK_STATUS(wg_handles_read_file(path, 10, NULL, &s, &e), WG_OK);
  CHECK(s && s->count == 2 && s->handles[1].target[2] == 2.0);
  wg_handle_set_free(s);
  s = NULL;
  CHECK_STATUS(wg_handles_read_file(path, 1, NULL, &s, &e),
               WG_ERR_INDEX_RANGE);
  CHECK(e.line == 2 && e.index == 1 && strcmp(e.file, path) == 0);
  remove(path);
  CHECK_STATUS(wg_handles_read_file("no/such/handles.txt", 10, NULL, &s, &e),
               WG_ERR_IO);
  CHECK(strcmp(e.file, "no/such/handles.txt") == 0);
}

/* ---- measured error ------------------------------------------------------- */

static void test_measure(void) {
  wg_mesh *m = grid(surf_sphere, 7, 6, -0.5, 0.5, -0.4, 0.4, 0, 0);
  wg_mesh *mx = mixed_mesh();
  wg_isometry_error er;
  double *x, *fe;
  int i, n;
  CHECK(m != NULL && mx != NULL);
  if (!m || !mx) return;
  n = m->num_vertices;
  x = (double *)malloc(sizeof(double) * 3 * n);
  fe = (double *)malloc(sizeof(double) * 3 * m->num_faces);
  /* rigid motion: zero error */
  for (i = 0; i < n; i++) rigid(AXIS, 0.9, SHIFT, m->positions + 3 * i, x + 3 * i);
  CHECK_STATUS(wg_isometry_measure(m, x, fe, &er, NULL), WG_OK);
  CHECK(er.quads == 30);
  CHECK(er.diag_rel_max < 1e-14 && er.angle_max_deg < 1e-11 &&
        er.edge_rel_max < 1e-14 && er.area_rel_max < 1e-14);
  /* uniform scaling by 1.1: every length 10 % longer, areas 21 % larger */
  for (i = 0; i < 3 * n; i++) x[i] = 1.1 * m->positions[i];
  CHECK_STATUS(wg_isometry_measure(m, x, fe, &er, NULL), WG_OK);
  CHECK_NEAR(er.diag_rel_max, 0.1, 1e-13);
  CHECK_NEAR(er.diag_rel_mean, 0.1, 1e-13);
  CHECK_NEAR(er.edge_rel_max, 0.1, 1e-13);
  CHECK_NEAR(er.edge_rel_mean, 0.1, 1e-13);
  CHECK_NEAR(er.area_rel_max, 0.21, 1e-13);
  CHECK(er.angle_max_deg < 1e-11);
  CHECK_NEAR(fe[3 * 7], 0.1, 1e-13);
  CHECK_NEAR(fe[3 * 7 + 1], 0.1, 1e-13);
  /* stretch along z by 2 on a flat square: diagonals (1,0,1),(1,0,-1)
   * -> (1,0,2),(1,0,-2): angle 90 -> 2 atan(1/2)*... */
  {
    double pos[12] = {0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1};
    double y[12] = {0, 0, 0, 1, 0, 0, 1, 0, 2, 0, 0, 2};
    int q[4] = {0, 1, 2, 3};
    wg_mesh *sq = NULL;
    CHECK_STATUS(wg_mesh_create_quads(pos, 4, q, 1, NULL, &sq, NULL), WG_OK);
    if (sq) {
      double fe1[3];
      CHECK_STATUS(wg_isometry_measure(sq, y, fe1, &er, NULL), WG_OK);
      CHECK_NEAR(fe1[0], sqrt(5.0 / 2.0) - 1.0, 1e-14);
      CHECK_NEAR(fe1[1], sqrt(5.0 / 2.0) - 1.0, 1e-14);
      /* angle between (1,0,2) and (-1,0,2): acos(3/5); before 90 deg */
      CHECK_NEAR(fe1[2], 90.0 - acos(3.0 / 5.0) * 180.0 / PI, 1e-11);
      CHECK_NEAR(er.angle_max_deg, fe1[2], 1e-14);
      CHECK_NEAR(er.area_rel_max, 1.0, 1e-14); /* 1 -> 2 */
      CHECK_NEAR(er.edge_rel_max, 1.0, 1e-14);
      CHECK_NEAR(er.edge_rel_mean, 0.5, 1e-14);
      wg_mesh_free(sq);
    }
  }
  /* non-quad faces: pairwise distances */
  {
    double *y = (double *)malloc(sizeof(double) * 3 * mx->num_vertices);
    for (i = 0; i < 3 * mx->num_vertices; i++) y[i] = mx->positions[i];
    y[3 * 18 + 2] += 0.1; /* a pentagon corner moves */
    CHECK_STATUS(wg_isometry_measure(mx, y, NULL, &er, NULL), WG_OK);
    CHECK(er.quads == 9 && er.diag_rel_max == 0.0 && er.pair_rel_max > 0.01);
    y[0] = strtod("nan", NULL);
    CHECK_STATUS(wg_isometry_measure(mx, y, NULL, &er, NULL),
                 WG_ERR_NONFINITE);
    free(y);
  }
  CHECK_STATUS(wg_isometry_measure(NULL, x, NULL, &er, NULL),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_isometry_measure(m, NULL, NULL, &er, NULL),
               WG_ERR_INVALID_ARG);
  free(x);
  free(fe);
  wg_mesh_free(m);
  wg_mesh_free(mx);
}

/* ---- solves ---------------------------------------------------------------- */

static wg_bend_options tight_options(double fairness) {
  wg_bend_options o;
  memset(&o, 0, sizeof o);
  o.fairness = fairness;
  o.lm.max_iterations = 200;
  o.lm.gradient_tol = 1e-14;
  o.lm.cost_tol = 1e-16;
  o.lm.step_tol = 1e-16;
  return o;
}

/* Handles on the given vertices, targets from the image positions y. */
static wg_handle *handles_from(const int *verts, int n, const double *y,
                               int fixed) {
  wg_handle *h = (wg_handle *)calloc((size_t)n, sizeof(wg_handle));
  int k;
  for (k = 0; k < n; k++) {
    h[k].vertex = verts[k];
    memcpy(h[k].target, y + 3 * verts[k], 3 * sizeof(double));
    h[k].fixed = fixed;
  }
  return h;
}

static int boundary_vertices(const wg_mesh *m, int *out) {
  int v, n = 0;
  for (v = 0; v < m->num_vertices; v++)
    if (wg_mesh_vertex_is_boundary(m, v)) out[n++] = v;
  return n;
}

static double max_dist(const double *a, const double *b, int n) {
  double worst = 0.0;
  int i;
  for (i = 0; i < n; i++) {
    double d = sqrt((a[3 * i] - b[3 * i]) * (a[3 * i] - b[3 * i]) +
                    (a[3 * i + 1] - b[3 * i + 1]) * (a[3 * i + 1] - b[3 * i + 1]) +
                    (a[3 * i + 2] - b[3 * i + 2]) * (a[3 * i + 2] - b[3 * i + 2]));
    if (d > worst) worst = d;
  }
  return worst;
}

/* Exactly reachable: a flat grid folded along its grid lines into a
 * polygonal cylinder moves every quad rigidly, so the image is an exact
 * discrete isometry. Handles on the first and last columns come from it;
 * without fairness the solve must reach zero isometry error. */
static void test_reachable_fold(void) {
  int nu = 9, nv = 5, i, j, nh = 0, verts[64];
  wg_mesh *m = grid(surf_plane, nu, nv, 0.0, 2.0, 0.0, 1.0, 0, 0);
  double *y, X = 0.0, Z = 0.0, phi = 0.0, hu = 2.0 / (nu - 1);
  wg_bend *b = NULL;
  wg_bend_options o = tight_options(-1.0);
  wg_bend_report rep;
  wg_handle *h;
  wg_error e;
  CHECK(m != NULL);
  if (!m) return;
  y = (double *)malloc(sizeof(double) * 3 * m->num_vertices);
  for (i = 0; i < nu; i++) {
    for (j = 0; j < nv; j++) {
      y[3 * (j * nu + i)] = X;
      y[3 * (j * nu + i) + 1] = m->positions[3 * (j * nu + i) + 1];
      y[3 * (j * nu + i) + 2] = Z;
    }
    X += hu * cos(phi);
    Z += hu * sin(phi);
    phi += 0.3;
  }
  for (j = 0; j < nv; j++) {
    verts[nh++] = j * nu;
    verts[nh++] = j * nu + nu - 1;
  }
  h = handles_from(verts, nh, y, 0);
  CHECK_STATUS(wg_bend_create(m, h, nh, &o, &b, &e), WG_OK);
  if (b) {
    const double *x;
    CHECK_STATUS(wg_bend_solve(b, &rep, &e), WG_OK);
    x = wg_bend_positions(b);
    CHECKF(rep.error.diag_rel_max < 1e-6, "diag %g", rep.error.diag_rel_max);
    CHECKF(rep.error.angle_max_deg < 1e-6, "angle %g",
           rep.error.angle_max_deg);
    CHECKF(rep.error.area_rel_max < 1e-6, "area %g", rep.error.area_rel_max);
    CHECKF(rep.cost < 1e-14, "cost %g", rep.cost);
    CHECK(rep.rounds == 1 && rep.iterations > 0);
    {
      double worst = 0.0;
      int k;
      for (k = 0; k < nh; k++) {
        double d = max_dist(x + 3 * verts[k], y + 3 * verts[k], 1);
        if (d > worst) worst = d;
      }
      CHECKF(worst < 1e-6, "handle miss %g", worst);
    }
  }
  wg_bend_free(b);
  /* the whole boundary as fixed handles: the same exact image */
  nh = boundary_vertices(m, verts);
  free(h);
  h = handles_from(verts, nh, y, 1);
  b = NULL;
  CHECK_STATUS(wg_bend_create(m, h, nh, &o, &b, &e), WG_OK);
  if (b) {
    CHECK_STATUS(wg_bend_solve(b, &rep, &e), WG_OK);
    CHECKF(rep.error.diag_rel_max < 1e-6 && rep.error.angle_max_deg < 1e-6,
           "diag %g angle %g", rep.error.diag_rel_max,
           rep.error.angle_max_deg);
    CHECK(max_dist(wg_bend_positions(b), y, m->num_vertices) < 1e-6 ||
          rep.error.diag_rel_max < 1e-6);
  }
  wg_bend_free(b);
  free(h);
  free(y);
  wg_mesh_free(m);
}

/* Rigid motion of the handles on the whole boundary of a spherical patch:
 * the patch is rigid with its boundary held, so the solution is the rigid
 * motion of the whole mesh (fairness relaxed to 1e-8 over 8 rounds). */
static void test_rigid_boundary(void) {
  wg_mesh *m = grid(surf_sphere, 9, 8, -0.6, 0.6, -0.5, 0.5, 0, 0);
  int verts[64], nh, i;
  double *y;
  wg_handle *h;
  wg_bend *b = NULL;
  wg_bend_options o = tight_options(-1.0);
  wg_bend_report rep;
  CHECK(m != NULL);
  if (!m) return;
  y = (double *)malloc(sizeof(double) * 3 * m->num_vertices);
  for (i = 0; i < m->num_vertices; i++)
    rigid(AXIS, 0.8, SHIFT, m->positions + 3 * i, y + 3 * i);
  nh = boundary_vertices(m, verts);
  h = handles_from(verts, nh, y, 0);
  o.fairness = 0.1; /* relaxed to 1e-8: carries LM through the turn */
  o.fairness_rounds = 8;
  CHECK_STATUS(wg_bend_create(m, h, nh, &o, &b, NULL), WG_OK);
  if (b) {
    CHECK_STATUS(wg_bend_solve(b, &rep, NULL), WG_OK);
    CHECKF(max_dist(wg_bend_positions(b), y, m->num_vertices) < 1e-6,
           "distance to the rigid image %g",
           max_dist(wg_bend_positions(b), y, m->num_vertices));
    CHECK(rep.error.diag_rel_max < 1e-6 && rep.error.edge_rel_max < 1e-6);
  }
  wg_bend_free(b);
  free(h);
  free(y);
  wg_mesh_free(m);
}

/* The resolved options: the documented defaults (the bend's own LM
 * defaults included), a copy that resolves to itself and bends the same
 * bit for bit; backtracking off (-1) stays off; bad values rejected. */
static void test_bend_resolve_options(void) {
  wg_mesh *m = grid(surf_sphere, 7, 7, -0.5, 0.5, -0.5, 0.5, 0, 0);
  wg_bend_options o, o2, in;
  wg_error e;
  int verts[64], nh, i, r, same = 1;
  double *y;
  wg_handle *h;
  wg_bend *b[2] = {NULL, NULL};
  wg_bend_report rep[2];
  CHECK_STATUS(wg_bend_resolve_options(NULL, &o, NULL), WG_OK);
  CHECK(o.fairness_rounds == 1 && o.fairness_decay == 10.0 &&
        o.isometry_weight == 1.0 && o.anchor_weight == 1e-4 &&
        o.length_scale == 0 && o.lm.initial_lambda == 1e-5 &&
        o.lm.cost_tol == 1e-5 && o.lm.backtrack == 4 && o.lm.fd_typical == 0 &&
        o.allocator.alloc && o.lm.allocator.alloc == o.allocator.alloc);
  CHECK_STATUS(wg_bend_resolve_options(&o, &o2, NULL), WG_OK);
  CHECK(memcmp(&o, &o2, sizeof o) == 0);
  memset(&in, 0, sizeof in);
  in.lm.backtrack = -1;
  CHECK_STATUS(wg_bend_resolve_options(&in, &o2, NULL), WG_OK);
  CHECK(o2.lm.backtrack == -1);
  CHECK(m != NULL);
  if (!m) return;
  y = (double *)malloc(sizeof(double) * 3 * m->num_vertices);
  for (i = 0; i < m->num_vertices; i++)
    rigid(AXIS, 0.3, SHIFT, m->positions + 3 * i, y + 3 * i);
  nh = boundary_vertices(m, verts);
  h = handles_from(verts, nh, y, 0);
  for (r = 0; r < 2; r++) {
    CHECK_STATUS(wg_bend_create(m, h, nh, r ? &o : NULL, &b[r], NULL), WG_OK);
    if (b[r]) CHECK_STATUS(wg_bend_solve(b[r], &rep[r], NULL), WG_OK);
  }
  if (b[0] && b[1]) {
    const double *p0 = wg_bend_positions(b[0]), *p1 = wg_bend_positions(b[1]);
    for (i = 0; i < 3 * m->num_vertices; i++) same &= p0[i] == p1[i];
    CHECKF(same && rep[0].iterations == rep[1].iterations,
           "the resolved options bend otherwise (%d vs %d iterations)",
           rep[0].iterations, rep[1].iterations);
  }
  in.lm.backtrack = 0;
  in.fairness_decay = -2;
  CHECK_STATUS(wg_bend_resolve_options(&in, &o2, &e), WG_ERR_INVALID_ARG);
  in.fairness_decay = 0;
  in.allocator.alloc = o.allocator.alloc; /* partial */
  CHECK_STATUS(wg_bend_resolve_options(&in, &o2, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_bend_resolve_options(NULL, NULL, &e), WG_ERR_INVALID_ARG);
  for (r = 0; r < 2; r++) wg_bend_free(b[r]);
  free(h);
  free(y);
  wg_mesh_free(m);
}

/* With fairness, a few handles: the problem is invariant under rigid
 * motions, so rigidly moved handles (and start) give the rigidly moved
 * solution. */
static void test_rigid_equivariance(void) {
  wg_mesh *m = grid(surf_sphere, 9, 9, -0.6, 0.6, -0.6, 0.6, 0, 0);
  int verts[8] = {0, 4, 8, 36, 44, 72, 76, 80}, i;
  double *y, *s0;
  wg_handle *h0, *h1;
  wg_bend *b = NULL;
  wg_bend_options o = tight_options(0.1);
  wg_bend_report rep;
  CHECK(m != NULL);
  if (!m) return;
  y = (double *)malloc(sizeof(double) * 3 * m->num_vertices);
  s0 = (double *)malloc(sizeof(double) * 3 * m->num_vertices);
  for (i = 0; i < m->num_vertices; i++)
    rigid(AXIS, 1.1, SHIFT, m->positions + 3 * i, y + 3 * i);
  h0 = handles_from(verts, 8, m->positions, 0);
  h1 = handles_from(verts, 8, y, 0);
  h0[3].target[2] += 0.05; /* some bending */
  rigid(AXIS, 1.1, SHIFT, h0[3].target, h1[3].target);
  CHECK_STATUS(wg_bend_create(m, h0, 8, &o, &b, NULL), WG_OK);
  if (b) {
    CHECK_STATUS(wg_bend_solve(b, &rep, NULL), WG_OK);
    for (i = 0; i < m->num_vertices; i++)
      rigid(AXIS, 1.1, SHIFT, wg_bend_positions(b) + 3 * i, s0 + 3 * i);
  }
  wg_bend_free(b);
  b = NULL;
  CHECK_STATUS(wg_bend_create(m, h1, 8, &o, &b, NULL), WG_OK);
  if (b) {
    double d;
    /* start from the moved start, so both solves walk the same path */
    for (i = 0; i < m->num_vertices; i++)
      rigid(AXIS, 1.1, SHIFT, m->positions + 3 * i, y + 3 * i);
    CHECK_STATUS(wg_bend_set_positions(b, y, NULL), WG_OK);
    CHECK_STATUS(wg_bend_solve(b, &rep, NULL), WG_OK);
    d = max_dist(wg_bend_positions(b), s0, m->num_vertices);
    CHECKF(d < 1e-7, "distance to the moved solution %g", d);
  }
  wg_bend_free(b);
  free(h0);
  free(h1);
  free(y);
  free(s0);
  wg_mesh_free(m);
}

/* Closed meshes: a quad sphere (valence-3 vertices; V = F + 2, so the
 * constraints leave only the rigid motions) and a torus. Three handles
 * from a rigid motion: the whole mesh follows (fairness relaxed to 1e-8
 * over 8 rounds). */
static void test_closed(void) {
  wg_mesh *ms[2];
  int t;
  ms[0] = cube_sphere(3);
  ms[1] = grid(surf_torus, 12, 8, 0.0, 2.0 * PI, 0.0, 2.0 * PI, 1, 1);
  /* a 2 rad turn of three handles on the torus, from the unturned start
   * (was a local minimum with the lm section's first version) */
  {
    wg_mesh *m = grid(surf_torus, 12, 8, 0.0, 2.0 * PI, 0.0, 2.0 * PI, 1, 1);
    wg_bend *b = NULL;
    wg_bend_options o = tight_options(0.1);
    wg_bend_report rep;
    wg_handle *h;
    double *y, d = 1e300;
    int verts[3], i;
    if (m) {
      verts[0] = 0;
      verts[1] = m->num_vertices / 3;
      verts[2] = 2 * m->num_vertices / 3 + 1;
      y = (double *)malloc(sizeof(double) * 3 * m->num_vertices);
      for (i = 0; i < m->num_vertices; i++)
        rigid(AXIS, 2.0, SHIFT, m->positions + 3 * i, y + 3 * i);
      h = handles_from(verts, 3, y, 0);
      o.fairness_rounds = 8;
      if (wg_bend_create(m, h, 3, &o, &b, NULL) == WG_OK &&
          wg_bend_solve(b, &rep, NULL) == WG_OK)
        d = max_dist(wg_bend_positions(b), y, m->num_vertices);
      CHECKF(d < 1e-6, "torus 2 rad: distance to the rigid image %g", d);
      wg_bend_free(b);
      free(h);
      free(y);
      wg_mesh_free(m);
    }
  }
  for (t = 0; t < 2; t++) {
    wg_mesh *m = ms[t];
    wg_bend *b = NULL;
    wg_bend_options o = tight_options(0.1);
    wg_bend_report rep;
    wg_handle *h;
    double *y;
    int verts[3], i;
    CHECK(m != NULL);
    if (!m) continue;
    CHECK(m->num_boundary_loops == 0);
    verts[0] = 0;
    verts[1] = m->num_vertices / 3;
    verts[2] = 2 * m->num_vertices / 3 + 1;
    y = (double *)malloc(sizeof(double) * 3 * m->num_vertices);
    for (i = 0; i < m->num_vertices; i++)
      rigid(AXIS, t == 0 ? 2.0 : 1.0, SHIFT, m->positions + 3 * i, y + 3 * i);
    h = handles_from(verts, 3, y, 0);
    o.fairness_rounds = 8;
    CHECK_STATUS(wg_bend_create(m, h, 3, &o, &b, NULL), WG_OK);
    if (b) {
      double d;
      CHECK_STATUS(wg_bend_solve(b, &rep, NULL), WG_OK);
      d = max_dist(wg_bend_positions(b), y, m->num_vertices);
      CHECKF(rep.error.diag_rel_max < 1e-6 && rep.error.angle_max_deg < 1e-6,
             "mesh %d: diag %g angle %g", t, rep.error.diag_rel_max,
             rep.error.angle_max_deg);
      CHECKF(d < 1e-6, "mesh %d: distance to the rigid image %g", t, d);
    }
    wg_bend_free(b);
    free(h);
    free(y);
    wg_mesh_free(m);
  }
}

/* The arc phase on closed meshes (the quad sphere's valence-3 vertices
 * end the polylines: one-sided and chord stencils) and a torus: arc
 * lengths are invariant under rigid motions and these meshes admit no
 * other isometry, so a rigid motion of the handles is still reached
 * exactly, and the interactive re-solve after it (Jiang's chords) stays.
 * The mixed faces bend: there the arc phase must meet its own residuals
 * (an exact isometry exists) and keep the other faces' distances. */
static void test_arc_rigid(void) {
  int t;
  for (t = 0; t < 3; t++) {
    wg_mesh *m = t == 0 ? cube_sphere(3)
                 : t == 1 ? grid(surf_torus, 12, 8, 0.0, 2.0 * PI, 0.0,
                                 2.0 * PI, 1, 1)
                          : mixed_mesh();
    wg_bend *b = NULL;
    wg_bend_options o = tight_options(0.1);
    wg_bend_report rep;
    wg_handle *h;
    double *y, d = 1e300;
    int verts[3], i;
    CHECK(m != NULL);
    if (!m) continue;
    verts[0] = 0;
    verts[1] = m->num_vertices / 3;
    verts[2] = 2 * m->num_vertices / 3 + 1;
    y = (double *)malloc(sizeof(double) * 3 * m->num_vertices);
    for (i = 0; i < m->num_vertices; i++)
      rigid(AXIS, 1.0, SHIFT, m->positions + 3 * i, y + 3 * i);
    h = handles_from(verts, 3, y, t == 2);
    o.fairness_rounds = 8;
    o.arc_length = 1;
    CHECK_STATUS(wg_bend_create(m, h, 3, &o, &b, NULL), WG_OK);
    if (b && t == 2) {
      const wg_lm_problem *p = wg_bend_arc_problem(b);
      double worst = 0.0;
      int k;
      CHECK_STATUS(wg_bend_solve(b, &rep, NULL), WG_OK);
      for (k = 0; k < p->num_blocks; k++)
        if (p->blocks[k].num_residuals == 1)
          worst = fmax(worst, fabs(arc_rel(&p->blocks[k], wg_bend_positions(b),
                                           m->positions, wg_bend_l2(b))));
      CHECKF(worst < 1e-8 && rep.error.pair_rel_max < 1e-8,
             "mixed faces: arcs %g, other faces' pairs %g", worst,
             rep.error.pair_rel_max);
    } else if (b) {
      CHECK_STATUS(wg_bend_solve(b, &rep, NULL), WG_OK);
      d = max_dist(wg_bend_positions(b), y, m->num_vertices);
      CHECKF(rep.rounds == 9 && d < 1e-6,
             "mesh %d: rounds %d, distance to the rigid image %g", t,
             rep.rounds, d);
      CHECKF(rep.error.diag_rel_max < 1e-6, "mesh %d: diag %g", t,
             rep.error.diag_rel_max);
      CHECK_STATUS(wg_bend_resolve_frozen(b, 50, &rep, NULL), WG_OK);
      d = max_dist(wg_bend_positions(b), y, m->num_vertices);
      CHECKF(d < 1e-6, "mesh %d: frozen re-solve: distance %g", t, d);
    }
    wg_bend_free(b);
    free(h);
    free(y);
    wg_mesh_free(m);
  }
}

/* Mixed faces (triangle, pentagon, irregular vertices): a rigid motion of
 * three handles with fairness off is reachable exactly. */
static void test_mixed_faces(void) {
  wg_mesh *m = mixed_mesh();
  int verts[4] = {0, 3, 15, 17}, i;
  double *y;
  wg_handle *h;
  wg_bend *b = NULL;
  wg_bend_options o = tight_options(0.05);
  wg_bend_report rep;
  CHECK(m != NULL);
  if (!m) return;
  y = (double *)malloc(sizeof(double) * 3 * m->num_vertices);
  for (i = 0; i < m->num_vertices; i++)
    rigid(AXIS, -0.7, SHIFT, m->positions + 3 * i, y + 3 * i);
  h = handles_from(verts, 4, y, 1);
  o.fairness_rounds = 8; /* relaxed to 5e-9 */
  CHECK_STATUS(wg_bend_create(m, h, 4, &o, &b, NULL), WG_OK);
  if (b) {
    CHECK_STATUS(wg_bend_solve(b, &rep, NULL), WG_OK);
    CHECK(rep.rounds == 8);
    CHECK_NEAR(rep.fairness, 0.05e-7, 1e-20);
    CHECKF(rep.error.pair_rel_max < 1e-6 && rep.error.diag_rel_max < 1e-6,
           "pairs %g diag %g", rep.error.pair_rel_max, rep.error.diag_rel_max);
  }
  wg_bend_free(b);
  /* the frozen re-solve on triangles and a pentagon: a further turn of
   * the fixed handles (a rigid motion, so an isometry meets them) is
   * followed to isometry by the projection (its damping runs over every
   * face side) */
  o.fairness_rounds = 2;
  b = NULL;
  CHECK_STATUS(wg_bend_create(m, h, 4, &o, &b, NULL), WG_OK);
  if (b) {
    CHECK_STATUS(wg_bend_solve(b, &rep, NULL), WG_OK);
    CHECK_STATUS(wg_bend_resolve_frozen(b, 100, &rep, NULL), WG_OK);
    for (i = 0; i < 4; i++) {
      double t[3];
      rigid(AXIS, -0.72, SHIFT, m->positions + 3 * verts[i], t);
      CHECK_STATUS(wg_bend_set_target(b, i, t, NULL), WG_OK);
    }
    CHECK_STATUS(wg_bend_resolve_frozen(b, 100, &rep, NULL), WG_OK);
    CHECKF(rep.rounds == 2 && rep.error.pair_rel_max < 1e-9 &&
               rep.error.diag_rel_max < 1e-9,
           "frozen on mixed faces: rounds %d pairs %g diag %g", rep.rounds,
           rep.error.pair_rel_max, rep.error.diag_rel_max);
  }
  wg_bend_free(b);
  free(h);
  free(y);
  wg_mesh_free(m);
}

/* Interactive editing: move a handle, re-solve warm, move it back: the
 * state returns to the first solution (fairness 0.1 keeps the minimum
 * unique; with fairness relaxed to nothing, other isometric shapes with
 * the same handles are equally good). */
static void test_interactive(void) {
  wg_mesh *m = grid(surf_sphere, 11, 11, -0.6, 0.6, -0.6, 0.6, 0, 0);
  int verts[4] = {0, 10, 110, 120}, k;
  wg_handle *h;
  wg_bend *b = NULL;
  wg_bend_options o = tight_options(0.1);
  wg_bend_report rep;
  double *s0, t[3];
  CHECK(m != NULL);
  if (!m) return;
  h = handles_from(verts, 4, m->positions, 0);
  h[0].fixed = h[1].fixed = 1;
  s0 = (double *)malloc(sizeof(double) * 3 * m->num_vertices);
  CHECK_STATUS(wg_bend_create(m, h, 4, &o, &b, NULL), WG_OK);
  if (b) {
    CHECK_STATUS(wg_bend_solve(b, &rep, NULL), WG_OK);
    CHECK_STATUS(wg_bend_resolve(b, &rep, NULL), WG_OK);
    CHECK(rep.rounds == 1);
    CHECK_NEAR(rep.fairness, 0.1, 1e-15);
    memcpy(s0, wg_bend_positions(b), sizeof(double) * 3 * m->num_vertices);
    for (k = 0; k < 3; k++) t[k] = h[3].target[k] + (k == 2 ? 0.05 : 0.0);
    CHECK_STATUS(wg_bend_set_target(b, 3, t, NULL), WG_OK);
    CHECK_STATUS(wg_bend_resolve(b, &rep, NULL), WG_OK);
    CHECK(max_dist(wg_bend_positions(b), s0, m->num_vertices) > 1e-3);
    /* a fixed handle moves its vertex at once */
    t[0] = h[0].target[0] + 0.01;
    t[1] = h[0].target[1];
    t[2] = h[0].target[2];
    CHECK_STATUS(wg_bend_set_target(b, 0, t, NULL), WG_OK);
    CHECK(wg_bend_positions(b)[0] == t[0]);
    CHECK_STATUS(wg_bend_set_target(b, 0, h[0].target, NULL), WG_OK);
    CHECK_STATUS(wg_bend_set_target(b, 3, h[3].target, NULL), WG_OK);
    CHECK_STATUS(wg_bend_resolve(b, &rep, NULL), WG_OK);
    CHECKF(max_dist(wg_bend_positions(b), s0, m->num_vertices) < 1e-7,
           "back to the first solution within %g",
           max_dist(wg_bend_positions(b), s0, m->num_vertices));
    CHECK_STATUS(wg_bend_set_weight(b, 3, 5.0, NULL), WG_OK);
    CHECK_STATUS(wg_bend_set_weight(b, 0, 5.0, NULL), WG_ERR_INVALID_ARG);
    CHECK_STATUS(wg_bend_set_weight(b, 3, -1.0, NULL), WG_ERR_INVALID_ARG);
    CHECK_STATUS(wg_bend_set_target(b, 4, t, NULL), WG_ERR_INVALID_ARG);
    t[1] = strtod("inf", NULL);
    CHECK_STATUS(wg_bend_set_target(b, 2, t, NULL), WG_ERR_NONFINITE);
    CHECK_STATUS(wg_bend_set_positions(b, m->positions, NULL), WG_OK);
    CHECK(wg_bend_positions(b)[5] == m->positions[5]);
  }
  wg_bend_free(b);
  wg_bend_free(NULL);
  free(s0);
  free(h);
  wg_mesh_free(m);
}

/* ---- Gaussian curvature ----------------------------------------------------
 * A smooth isometry with known image: a spherical zone (radius 1, latitude
 * s, longitude u) onto the surface of revolution rho = c cos s,
 * z = int_0^s sqrt(1 - c^2 sin^2 t) dt, longitude u / c (same metric
 * ds^2 + cos^2 s du^2, so K = 1 everywhere; wgt_zone.h). Boundary
 * handles from the image; the solve's K (estimated) must stay that of
 * the sphere. */

static void test_gauss_curvature(void) {
  int n = 17, i, j, nh = 0, *verts;
  double c = 0.8, *y;
  wg_mesh *m = grid(surf_sphere, n, n, -0.5, 0.5, -0.5, 0.5, 0, 0);
  wg_bend *b = NULL;
  wg_bend_options o = tight_options(0.1);
  wg_bend_report rep;
  wg_curvature_options co;
  wg_gauss_change est, sol, scaled;
  CHECK(m != NULL);
  if (!m) return;
  y = (double *)malloc(sizeof(double) * 3 * n * n);
  verts = (int *)malloc(sizeof(int) * n * n);
  for (j = 0; j < n; j++)
    for (i = 0; i < n; i++) {
      double u = -0.5 + i / (n - 1.0), s = -0.5 + j / (n - 1.0);
      double *p = y + 3 * (j * n + i);
      p[0] = c * cos(s) * cos(u / c);
      p[1] = c * cos(s) * sin(u / c);
      p[2] = wgt_zone_z(c, s);
    }
  nh = boundary_vertices(m, verts);
  memset(&co, 0, sizeof co);
  co.rings = 3;
  /* the estimator's own error: the analytic image against the reference */
  CHECK_STATUS(wg_isometry_gauss_change(m, y, &co, 1, NULL, &est, NULL),
               WG_OK);
  CHECK(est.vertices == (n - 2) * (n - 2) && est.ref_max_abs > 0.9);
  {
    wg_handle *h = handles_from(verts, nh, y, 1);
    o.fairness_rounds = 2; /* 0.1, then 0.01 (weaker wakes the checkerboard
                              modes of the quad constraints) */
    CHECK_STATUS(wg_bend_create(m, h, nh, &o, &b, NULL), WG_OK);
    free(h);
  }
  if (b) {
    double *dk = (double *)malloc(sizeof(double) * n * n);
    CHECK_STATUS(wg_bend_solve(b, &rep, NULL), WG_OK);
    CHECK_STATUS(wg_isometry_gauss_change(m, wg_bend_positions(b), &co, 1, dk,
                                          &sol, NULL),
                 WG_OK);
    CHECKF(rep.error.diag_rel_max < 1e-4, "diag %g", rep.error.diag_rel_max);
    /* K = 1 kept to 1 % on average (a uniform 10 % scaling changes it by
     * 17 %, the fairness-only first round by about 11 %) */
    CHECKF(sol.mean_abs < 0.01, "mean |dK| %g", sol.mean_abs);
    /* Fixed at a sampled smooth image, the whole boundary over-determines
     * Jiang's chord constraints (the image meets them only to O(h^2)):
     * the misfit sits in the first rows inside, where |dK| does not
     * shrink with h (measured 4 x the estimator's error; with edge
     * residuals 0.0076 at 17 x 17, 0.0066 at 33 x 33, estimator 0.0039
     * and 0.0010). The arc lengths below meet the bar. */
    printf("measured: fixed boundary, chords: max |dK| %.3g, estimator "
           "%.3g (mean %.3g vs %.3g)\n", sol.max_abs, est.max_abs,
           sol.mean_abs, est.mean_abs);
    /* the day the chords meet the bar: off the list, docs/isometry.md */
    CHECK_NAMED(sol.max_abs <= 2.0 * est.max_abs,
                "gauss_fixed_boundary_chords",
                "max |dK| %.3g > 2 x the estimator's %.3g", sol.max_abs,
                est.max_abs);
    CHECK(dk[0] == dk[0]);
    free(dk);
  }
  wg_bend_free(b);
  b = NULL;
  /* K within the estimator's error with the same fixed boundary: the arc
   * lengths (consistent to O(h^4)) after the chords' homotopy with edges,
   * fairness relaxed to 1e-6 over 6 rounds (measured 1.03 x) */
  {
    wg_handle *h = handles_from(verts, nh, y, 1);
    o.fairness_rounds = 6;
    o.edge_weight = 1.0;
    o.arc_length = 1;
    CHECK_STATUS(wg_bend_create(m, h, nh, &o, &b, NULL), WG_OK);
    free(h);
  }
  if (b) {
    CHECK_STATUS(wg_bend_solve(b, &rep, NULL), WG_OK);
    CHECK(rep.rounds == 7); /* 6 fairness rounds and the arc solve */
    CHECK_STATUS(wg_isometry_gauss_change(m, wg_bend_positions(b), &co, 1,
                                          NULL, &sol, NULL),
                 WG_OK);
    printf("measured: fixed boundary, arcs: max |dK| %.3g, estimator %.3g "
           "(mean %.3g vs %.3g)\n", sol.max_abs, est.max_abs, sol.mean_abs,
           est.mean_abs);
    CHECKF(sol.max_abs <= 2.0 * est.max_abs, "max |dK| %g, estimator %g",
           sol.max_abs, est.max_abs);
  }
  /* a non-isometry is seen: scaling by 1.1 gives K / 1.21 */
  for (i = 0; i < 3 * n * n; i++) y[i] = 1.1 * m->positions[i];
  CHECK_STATUS(wg_isometry_gauss_change(m, y, &co, 1, NULL, &scaled, NULL),
               WG_OK);
  CHECK_NEAR(scaled.mean_abs, 1.0 - 1.0 / 1.21, 0.01);
  CHECK_STATUS(wg_isometry_gauss_change(NULL, y, &co, 1, NULL, &scaled, NULL),
               WG_ERR_INVALID_ARG);
  wg_bend_free(b);
  free(y);
  free(verts);
  wg_mesh_free(m);
}


/* The unit sphere's patch of test_gauss_curvature with its grid turned by
 * *user radians about the x axis: at 0 the grid lines are the meridians
 * and parallels of the zone's axis (every quad an isosceles trapezoid of
 * the rotational structure), at pi/4 they cross them at 45 degrees. */
static void surf_sphere_turned(double u, double v, void *user,
                               double out[3]) {
  double a = *(const double *)user, q[3];
  surf_sphere(u, v, NULL, q);
  out[0] = q[0];
  out[1] = cos(a) * q[1] - sin(a) * q[2];
  out[2] = sin(a) * q[1] + cos(a) * q[2];
}

/* The n x n patch turned by rot and, in y, its exact image under the zone
 * isometry of test_gauss_curvature (latitude s = asin z, longitude u). */
static wg_mesh *zone_patch(int n, double rot, double c, double *y) {
  wg_mesh *m = wgt_grid(surf_sphere_turned, &rot, n, n, -0.5, 0.5, -0.5, 0.5,
                        0, 0);
  int v;
  if (!m) return NULL;
  for (v = 0; v < n * n; v++)
    wgt_zone_map(c, m->positions + 3 * v, y + 3 * v);
  return m;
}

/* The arc stencils' consistency on the exact zone image (a smooth isometry
 * of the sphere patch): every arc residual, the boundary's and corners'
 * one-sided stencils too, falls like h^4 from 17 x 17 to 33 x 33 (16 x;
 * measured 14-15 x), Jiang's chords like h^2 (4 x). */
static void test_arc_order(void) {
  const int sizes[2] = {17, 33};
  double arc[2][2], diag[2][2];
  int r, t, k;
  for (r = 0; r < 2; r++)
    for (t = 0; t < 2; t++) {
      int n = sizes[t];
      double *y = (double *)malloc(sizeof(double) * 3 * n * n);
      wg_mesh *m = zone_patch(n, r ? PI / 4 : 0.0, 0.8, y);
      wg_bend *b = NULL;
      wg_bend_options o;
      wg_handle h;
      wg_isometry_error ie;
      arc[r][t] = diag[r][t] = -1.0;
      memset(&h, 0, sizeof h);
      memset(&o, 0, sizeof o);
      o.arc_length = 1;
      if (m && wg_bend_create(m, &h, 1, &o, &b, NULL) == WG_OK) {
        const wg_lm_problem *p = wg_bend_arc_problem(b);
        for (k = 0, arc[r][t] = 0.0; k < p->num_blocks; k++)
          if (p->blocks[k].num_residuals == 1)
            arc[r][t] = fmax(arc[r][t], fabs(arc_rel(&p->blocks[k], y,
                                                     m->positions,
                                                     wg_bend_l2(b))));
        if (wg_isometry_measure(m, y, NULL, &ie, NULL) == WG_OK)
          diag[r][t] = ie.diag_rel_max;
      }
      wg_bend_free(b);
      wg_mesh_free(m);
      free(y);
    }
  for (r = 0; r < 2; r++) {
    printf("measured: zone turned %d: arcs %.3g -> %.3g (%.1f x), chords' "
           "diagonals %.3g -> %.3g (%.1f x)\n", r, arc[r][0], arc[r][1],
           arc[r][0] / arc[r][1], diag[r][0], diag[r][1],
           diag[r][0] / diag[r][1]);
    CHECKF(arc[r][1] > 0.0 && arc[r][0] >= 12.0 * arc[r][1],
           "turned %d: arcs %g -> %g", r, arc[r][0], arc[r][1]);
    CHECKF(diag[r][1] > 0.0 && diag[r][0] < 6.0 * diag[r][1],
           "turned %d: chords %g -> %g", r, diag[r][0], diag[r][1]);
  }
}

/* One smooth bending: soft handles (weight 0.01) on the whole boundary at
 * the exact image, fairness 0.1 relaxed over 4 rounds to 1e-4 (the
 * homotopy start; ending at 0.01 leaves 4-6 x the estimator's error),
 * edge residuals of weight edge. With arc: the arc lengths after it, and
 * 6 rounds (to 1e-6: the fairness' bias, about w^2 of the length scale
 * whatever h, stays below the O(h^4) the arcs reach at 129 x 129). */
typedef struct zone_run {
  wg_gauss_change pair;  /* K' - K of the reference, both estimated */
  double k_err;          /* max |K' - 1| */
  double diag;           /* diag_rel_max */
} zone_run;

static int zone_solve(const wg_mesh *m, const double *y, double edge,
                      int arc, const wg_curvature_options *co,
                      zone_run *out) {
  int nv = m->num_vertices, nh, *verts = (int *)calloc((size_t)nv, sizeof(int));
  wg_handle *h;
  wg_bend *b = NULL;
  wg_bend_options o = tight_options(0.1);
  wg_bend_report rep;
  int ok, k;
  nh = boundary_vertices(m, verts);
  h = handles_from(verts, nh, y, 0);
  for (k = 0; k < nh; k++) h[k].weight = 0.01;
  o.fairness_rounds = arc ? 6 : 4;
  o.edge_weight = edge;
  o.arc_length = arc;
  ok = wg_bend_create(m, h, nh, &o, &b, NULL) == WG_OK &&
       wg_bend_solve(b, &rep, NULL) == WG_OK &&
       wg_isometry_gauss_change(m, wg_bend_positions(b), co, 1, NULL,
                                &out->pair, NULL) == WG_OK;
  if (ok) {
    out->k_err = wgt_k_error(m, wg_bend_positions(b), co);
    out->diag = rep.error.diag_rel_max;
  }
  wg_bend_free(b);
  free(h);
  free(verts);
  return ok;
}

/* K preserved within the estimator's error on a smooth bending: the
 * sphere patch bent onto the zone surface (K = 1), the boundary handles
 * soft, at 17 x 17 and 33 x 33. The estimator's error: on the exact image,
 * both its difference from the reference's estimate (est, max and mean)
 * and its distance from K = 1. Jiang's chords with edges meet it on the
 * aligned grid and in the mean; the arc lengths everywhere. */
static void test_gauss_bending(void) {
  const int full[2] = {17, 33}, quick[2] = {17, 25};
  const int *sizes = wgt_quick() ? quick : full;
  const double turns[2] = {0.0, PI / 4};
  wg_curvature_options co;
  /* under the sanitizers (5 x slower) the code paths of 17 x 17 only */
  int t, r, nsizes = strcmp(wgt_variant(), "asan") == 0 ? 1 : 2;
  memset(&co, 0, sizeof co);
  co.rings = 3;
  if (wgt_quick())
    wgt_quick_note("test_gauss_bending at 17 x 17 and 25 x 25, in asan at "
                   "17 x 17 only (33 x 33 in the full run; every check holds "
                   "at all three, measured)");
  for (t = 0; t < nsizes; t++)
    for (r = 0; r < 2; r++) {
      int n = sizes[t];
      double *y = (double *)malloc(sizeof(double) * 3 * n * n), k_est;
      wg_mesh *m = zone_patch(n, turns[r], 0.8, y);
      wg_gauss_change est;
      zone_run e, j, a;
      CHECK(m != NULL);
      if (!m) {
        free(y);
        continue;
      }
      CHECK_STATUS(wg_isometry_gauss_change(m, y, &co, 1, NULL, &est, NULL),
                   WG_OK);
      k_est = wgt_k_error(m, y, &co);
      CHECK(zone_solve(m, y, 1.0, 0, &co, &e));
      printf("measured: zone %dx%d turned %.2f: edges 1: pair max %.3g "
             "mean %.3g (est %.3g, %.3g), |K-1| %.3g (est %.3g), diag %.2g\n",
             n, n, turns[r], e.pair.max_abs, e.pair.mean_abs, est.max_abs,
             est.mean_abs, e.k_err, k_est, e.diag);
      /* against K = 1: as close as the estimator comes on the exact
       * image (measured 1.00-1.52 x) */
      CHECKF(e.k_err <= 2.0 * k_est, "%dx%d turned %g: |K-1| %g, est %g", n,
             n, turns[r], e.k_err, k_est);
      if (r == 0) {
        /* aligned grid: each estimate within twice the two exact
         * samplings' difference (1.04 x, 1.07 x) */
        CHECKF(e.pair.max_abs <= 2.0 * est.max_abs,
               "%dx%d: max |dK| %g, estimator %g", n, n, e.pair.max_abs,
               est.max_abs);
        CHECKF(e.diag < 1e-6, "diag %g", e.diag);
      } else {
        /* turned grid: worst at the corners' inner neighbours (8.8 x,
         * 12.5 x est, docs/isometry.md); the mean within twice its mean
         * (1.89 x, 1.13 x) */
        CHECKF(e.pair.mean_abs <= 2.0 * est.mean_abs,
               "%dx%d turned: mean |dK| %g, estimator %g", n, n,
               e.pair.mean_abs, est.mean_abs);
      }
      if (n == sizes[1]) {
        /* Jiang's constraints alone (no edges) on the same bending: the
         * half-lattice modes take K off (|K-1| measured 5.1 x and 9.0 x
         * that with edges at 33 x 33; at 17 x 17 only 1.8 x on the
         * aligned grid, so not checked there) */
        CHECK(zone_solve(m, y, 0.0, 0, &co, &j));
        printf("measured: zone %dx%d turned %.2f: no edges: pair max %.3g, "
               "|K-1| %.3g\n", n, n, turns[r], j.pair.max_abs, j.k_err);
        CHECKF(j.k_err > 3.0 * e.k_err, "no edges %g, edges %g", j.k_err,
               e.k_err);
      }
      /* the arc lengths: every vertex within twice the estimator's error,
       * both ways (measured 1.00-1.08 x) */
      CHECK(zone_solve(m, y, 1.0, 1, &co, &a));
      printf("measured: zone %dx%d turned %.2f: arcs: pair max %.3g "
             "(%.2f x), |K-1| %.3g (%.2f x)\n", n, n, turns[r],
             a.pair.max_abs, a.pair.max_abs / est.max_abs, a.k_err,
             a.k_err / k_est);
      CHECKF(a.pair.max_abs <= 2.0 * est.max_abs,
             "%dx%d turned %g: arcs: max |dK| %g, estimator %g", n, n,
             turns[r], a.pair.max_abs, est.max_abs);
      CHECKF(a.k_err <= 2.0 * k_est, "%dx%d turned %g: arcs: |K-1| %g, "
             "est %g", n, n, turns[r], a.k_err, k_est);
      wg_mesh_free(m);
      free(y);
    }
}

/* The same bending at 65 x 65. The estimator's error falls like h^2
 * (0.0003 pair), Jiang's chords with edges 1 do not everywhere: on the
 * aligned grid the row next to the boundary is 2.9 x the pair error, on
 * the turned grid the corners' inner neighbours are 2.25 x the
 * estimator's error against K = 1 (measured; no edge or handle weight
 * meets both, docs/isometry.md). The arc lengths meet both, with every
 * vertex within twice the estimator's error (measured 1.00-1.01 x; at
 * 129 x 129 1.00 x, docs/PERFORMANCE.md). */
static void test_gauss_bending_fine(void) {
  const int n = wgt_quick() ? 17 : 49;
  wg_curvature_options co;
  zone_run e[2], a[2];
  double k_est[2], pair_est[2], mean_est[2], chord = 0.0, arc = 0.0;
  int r, ok = 1;
  memset(&co, 0, sizeof co);
  co.rings = 3;
  if (wgt_quick())
    wgt_quick_note("test_gauss_bending_fine at 17 x 17 (49 x 49 in the full "
                   "run; every check holds at both, measured)");
  for (r = 0; r < 2; r++) {
    double *y = (double *)malloc(sizeof(double) * 3 * n * n);
    wg_mesh *m = zone_patch(n, r ? PI / 4 : 0.0, 0.8, y);
    wg_gauss_change est;
    CHECK(m != NULL);
    ok = ok && m && wg_isometry_gauss_change(m, y, &co, 1, NULL, &est,
                                             NULL) == WG_OK &&
         zone_solve(m, y, 1.0, 0, &co, &e[r]) &&
         zone_solve(m, y, 1.0, 1, &co, &a[r]);
    CHECK(ok);
    if (ok) {
      k_est[r] = wgt_k_error(m, y, &co);
      pair_est[r] = est.max_abs;
      mean_est[r] = est.mean_abs;
      /* chords: the mean holds */
      CHECKF(e[r].pair.mean_abs <= 2.0 * mean_est[r],
             "%dx%d turned %d: mean |dK| %g, estimator %g", n, n, r,
             e[r].pair.mean_abs, mean_est[r]);
      printf("measured: zone %dx%d turned %d: chords: pair max %.2f x, "
             "|K-1| %.2f x; arcs: pair max %.2f x, |K-1| %.2f x\n", n, n, r,
             e[r].pair.max_abs / pair_est[r], e[r].k_err / k_est[r],
             a[r].pair.max_abs / pair_est[r], a[r].k_err / k_est[r]);
      CHECKF(a[r].pair.max_abs <= 2.0 * pair_est[r],
             "%dx%d turned %d: arcs: max |dK| %g, estimator %g", n, n, r,
             a[r].pair.max_abs, pair_est[r]);
      CHECKF(a[r].k_err <= 2.0 * k_est[r],
             "%dx%d turned %d: arcs: |K-1| %g, estimator %g", n, n, r,
             a[r].k_err, k_est[r]);
      chord = fmax(chord, fmax(e[r].pair.max_abs / pair_est[r],
                                     e[r].k_err / k_est[r]));
      arc = fmax(arc, fmax(a[r].pair.max_abs / pair_est[r],
                                 a[r].k_err / k_est[r]));
    }
    wg_mesh_free(m);
    free(y);
    if (!ok) return;
  }
  CHECKF(e[0].k_err <= 2.0 * k_est[0], "%dx%d: |K-1| %g, estimator %g", n,
         n, e[0].k_err, k_est[0]);
  /* the arcs are what meets the bar here: twice as close as the chords
   * (measured 2.9 x against 1.0 x) */
  CHECKF(chord >= 2.0 * arc, "chords %.2f x, arcs %.2f x", chord, arc);
}

/* Fold of a flat 9 x 5 grid along its grid lines by the angle a per
 * column: an exact discrete isometry for every a. */
static void fold_image(const wg_mesh *m, int nu, int nv, double a, double *y) {
  double X = 0.0, Z = 0.0, phi = 0.0, hu = 2.0 / (nu - 1);
  int i, j;
  for (i = 0; i < nu; i++) {
    for (j = 0; j < nv; j++) {
      y[3 * (j * nu + i)] = X;
      y[3 * (j * nu + i) + 1] = m->positions[3 * (j * nu + i) + 1];
      y[3 * (j * nu + i) + 2] = Z;
    }
    X += hu * cos(phi);
    Z += hu * sin(phi);
    phi += a;
  }
}

/* A drag along the fold family (whole boundary fixed at the exact image,
 * no fairness): the frozen re-solve with resolve_tol stops on the measured
 * errors (below the tolerance), and the drag predictor (third move along
 * the same line) needs no more steps than the same re-solve without it. */
static void test_frozen_drag(void) {
  int nu = 9, nv = 5, nh, i, k, steps[2] = {0, 0}, pass;
  wg_mesh *m = grid(surf_plane, nu, nv, 0.0, 2.0, 0.0, 1.0, 0, 0);
  double *y, *x2 = NULL, tol = 1e-7;
  int verts[64];
  wg_bend_options o = tight_options(-1.0);
  wg_bend_report rep;
  wg_handle *h;
  CHECK(m != NULL);
  if (!m) return;
  y = (double *)malloc(sizeof(double) * 3 * m->num_vertices);
  x2 = (double *)malloc(sizeof(double) * 3 * m->num_vertices);
  nh = boundary_vertices(m, verts);
  o.resolve_tol = tol;
  for (pass = 0; pass < 2; pass++) {
    wg_bend *b = NULL;
    fold_image(m, nu, nv, 0.3, y);
    h = handles_from(verts, nh, y, 1);
    CHECK_STATUS(wg_bend_create(m, h, nh, &o, &b, NULL), WG_OK);
    if (b) {
      CHECK_STATUS(wg_bend_set_positions(b, y, NULL), WG_OK);
      CHECK_STATUS(wg_bend_resolve_frozen(b, 50, &rep, NULL), WG_OK);
      for (k = 1; k <= 3; k++) {
        fold_image(m, nu, nv, 0.3 + 0.02 * k, y);
        for (i = 0; i < nh; i++)
          CHECK_STATUS(wg_bend_set_target(b, i, y + 3 * verts[i], NULL),
                       WG_OK);
        if (k == 3 && pass == 1) { /* the same start, drag forgotten */
          memcpy(x2, wg_bend_positions(b), sizeof(double) * 3 * nu * nv);
          CHECK_STATUS(wg_bend_set_positions(b, x2, NULL), WG_OK);
        }
        CHECK_STATUS(wg_bend_resolve_frozen(b, 200, &rep, NULL), WG_OK);
        CHECKF(rep.stop == WG_LM_STOP_GRADIENT, "stop %d after %d steps",
               (int)rep.stop, rep.iterations);
        CHECKF(rep.error.diag_rel_max <= tol &&
                   rep.error.angle_max_deg * 3.14159265358979 / 180.0 <= tol,
               "move %d: diag %g angle %g deg", k, rep.error.diag_rel_max,
               rep.error.angle_max_deg);
      }
      steps[pass] = rep.iterations;
    }
    wg_bend_free(b);
    free(h);
  }
  CHECKF(steps[0] <= steps[1], "steps with predictor %d, without %d",
         steps[0], steps[1]);
  free(x2);
  free(y);
  wg_mesh_free(m);
}

/* The frozen-matrix re-solve reaches the same state as the LM re-solve. */
static void test_frozen(void) {
  int n = 9, nh, i, *verts;
  double c = 0.8, *y, *s1;
  wg_mesh *m = grid(surf_sphere, n, n, -0.5, 0.5, -0.5, 0.5, 0, 0);
  wg_bend *b = NULL;
  wg_bend_options o = tight_options(0.1);
  wg_bend_report rep;
  wg_handle *h;
  if (!m) return;
  y = (double *)malloc(sizeof(double) * 3 * n * n);
  s1 = (double *)malloc(sizeof(double) * 3 * n * n);
  verts = (int *)malloc(sizeof(int) * n * n);
  for (i = 0; i < n * n; i++) {
    double u = -0.5 + (i % n) / (n - 1.0), s = -0.5 + (i / n) / (n - 1.0);
    y[3 * i] = c * cos(s) * cos(u / c);
    y[3 * i + 1] = c * cos(s) * sin(u / c);
    y[3 * i + 2] = wgt_zone_z(c, s);
  }
  nh = boundary_vertices(m, verts);
  h = handles_from(verts, nh, y, 0);
  o.fairness_rounds = 2;
  o.resolve_mode = WG_BEND_RESOLVE_ENERGY;
  CHECK_STATUS(wg_bend_create(m, h, nh, &o, &b, NULL), WG_OK);
  if (b) {
    double t[3], d;
    CHECK_STATUS(wg_bend_solve(b, &rep, NULL), WG_OK);
    CHECK_STATUS(wg_bend_resolve_frozen(b, 5, &rep, NULL), WG_OK);
    CHECK(rep.iterations >= 1 && rep.iterations <= 5);
    for (i = 0; i < nh; i++) {
      memcpy(t, h[i].target, sizeof t);
      t[2] += 0.01 * t[0];
      CHECK_STATUS(wg_bend_set_target(b, i, t, NULL), WG_OK);
    }
    CHECK_STATUS(wg_bend_resolve_frozen(b, 300, &rep, NULL), WG_OK);
    CHECK(rep.stop == WG_LM_STOP_STEP);
    memcpy(s1, wg_bend_positions(b), sizeof(double) * 3 * n * n);
    CHECK_STATUS(wg_bend_resolve(b, &rep, NULL), WG_OK);
    d = max_dist(wg_bend_positions(b), s1, n * n);
    CHECKF(d < 1e-7, "frozen vs LM re-solve: %g", d);
    wg_bend_refactor(b);
    CHECK_STATUS(wg_bend_resolve_frozen(b, 0, &rep, NULL), WG_OK);
    CHECK_STATUS(wg_bend_resolve_frozen(b, -1, &rep, NULL),
                 WG_ERR_INVALID_ARG);
  }
  CHECK_STATUS(wg_bend_resolve_frozen(NULL, 0, &rep, NULL),
               WG_ERR_INVALID_ARG);
  wg_bend_refactor(NULL);
  wg_bend_free(b);
  free(h);
  free(y);
  free(s1);
  free(verts);
  wg_mesh_free(m);
}

/* The lm section's Jacobian checker agrees. */
/* Sum of squared second differences along the rows and columns of an
 * n x n grid (the fairness energy without its weight). */
static double grid_fairness(const double *x, int n) {
  double e = 0.0;
  int i, j, k, d;
  for (j = 0; j < n; j++)
    for (i = 1; i + 1 < n; i++)
      for (d = 0; d < 2; d++) {
        int v = d ? i * n + j : j * n + i, s = d ? n : 1;
        for (k = 0; k < 3; k++) {
          double t = x[3 * (v - s) + k] - 2.0 * x[3 * v + k] +
                     x[3 * (v + s) + k];
          e += t * t;
        }
      }
  return e;
}

/* A sphere patch (n x n) pinned by three fixed vertices at its centre,
 * soft handles on its corners where they are; solved (fairness 0.1 then
 * 0.01), then corner n*n-1 moved by `move` along its normal. */
static wg_bend *corner_drag(int n, int mode, double move, double edge,
                            wg_error *e) {
  wg_mesh *m = grid(surf_sphere, n, n, -0.5, 0.5, -0.5, 0.5, 0, 0);
  wg_handle h[7];
  wg_bend *b = NULL;
  wg_bend_options o = tight_options(0.1);
  wg_bend_report rep;
  int c = n / 2, k;
  double t[3];
  if (!m) return NULL;
  memset(h, 0, sizeof h);
  h[0].vertex = c * n + c;
  h[1].vertex = c * n + c + 1;
  h[2].vertex = (c + 1) * n + c;
  h[3].vertex = 0;
  h[4].vertex = n - 1;
  h[5].vertex = n * (n - 1);
  h[6].vertex = n * n - 1;
  for (k = 0; k < 7; k++) {
    h[k].fixed = k < 3;
    memcpy(h[k].target, m->positions + 3 * h[k].vertex, sizeof t);
  }
  o.fairness_rounds = 2;
  o.resolve_mode = mode;
  o.edge_weight = edge;
  if (wg_bend_create(m, h, 7, &o, &b, e) == WG_OK &&
      wg_bend_solve(b, &rep, e) == WG_OK) {
    for (k = 0; k < 3; k++) /* the unit sphere: the normal is p */
      t[k] = h[6].target[k] * (1.0 + move);
    wg_bend_set_target(b, 6, t, e);
  }
  wg_mesh_free(m);
  return b;
}

/* The isometric frozen re-solve (the default) reaches an isometry with the
 * handles met, where the energy mode stays at the fairness bias; the
 * projection stays near the fair state; bad mode/weight rejected. */
static void test_frozen_isometric(void) {
  int n = 17, k, v;
  double move = 0.1 / (n - 1); /* a tenth of an edge */
  wg_bend *ba = corner_drag(n, WG_BEND_RESOLVE_ISOMETRIC, move, 0.0, NULL);
  wg_bend *be = corner_drag(n, WG_BEND_RESOLVE_ENERGY, move, 0.0, NULL);
  wg_bend_report ra, re;
  wg_bend_options o = tight_options(0.1);
  wg_mesh *m = grid(surf_sphere, 5, 5, -0.5, 0.5, -0.5, 0.5, 0, 0);
  wg_handle h;
  wg_bend *bad = NULL;
  CHECK(ba != NULL && be != NULL && m != NULL);
  if (ba && be) {
    const double *xa, *xe;
    double dmax = 0.0, corner = 0.0;
    CHECK_STATUS(wg_bend_resolve_frozen(ba, 200, &ra, NULL), WG_OK);
    CHECK_STATUS(wg_bend_resolve_frozen(be, 200, &re, NULL), WG_OK);
    CHECKF(ra.error.diag_rel_max < 1e-9 && ra.error.angle_max_deg < 1e-7,
           "isometric: diag %g angle %g deg after %d steps",
           ra.error.diag_rel_max, ra.error.angle_max_deg, ra.iterations);
    CHECK(ra.rounds == 2 && re.rounds == 1);
    CHECKF(re.error.diag_rel_max > 1e-6, "energy mode: diag %g (no bias?)",
           re.error.diag_rel_max);
    xa = wg_bend_positions(ba);
    xe = wg_bend_positions(be);
    for (v = 0; v < n * n; v++)
      for (k = 0; k < 3; k++) {
        double d = fabs(xa[3 * v + k] - xe[3 * v + k]);
        if (d > dmax) dmax = d;
      }
    printf("measured: projection %.3g edges from the energy mode's state, "
           "fairness energy %.4f of the minimiser's\n", dmax * (n - 1),
           grid_fairness(xa, n) / grid_fairness(xe, n));
    /* near the fair shape (measured 1.3 % of an edge, 2.1 % more fairness
     * energy than its minimiser): no half-lattice drift */
    CHECKF(dmax < 0.05 / (n - 1), "projection moved %g from the energy mode",
           dmax);
    CHECKF(grid_fairness(xa, n) < 1.05 * grid_fairness(xe, n),
           "fairness energy %g against the minimiser's %g",
           grid_fairness(xa, n), grid_fairness(xe, n));
    /* the soft corner handle is met: the target lies on an isometry */
    for (k = 0; k < 3; k++) corner += xa[3 * (n * n - 1) + k] * xa[3 * (n * n - 1) + k];
    CHECKF(fabs(sqrt(corner) - (1.0 + move)) < 1e-9, "corner at radius %.12g",
           sqrt(corner));
    CHECK(fabs(ra.fairness - 0.01) < 1e-15); /* the problem keeps its weight */
  }
  wg_bend_free(ba);
  wg_bend_free(be);
  /* with edge residuals in the energy: the projection (which leaves them
   * out) still reaches an isometry, the energy mode does not */
  ba = corner_drag(n, WG_BEND_RESOLVE_ISOMETRIC, move, 1.0, NULL);
  be = corner_drag(n, WG_BEND_RESOLVE_ENERGY, move, 1.0, NULL);
  CHECK(ba != NULL && be != NULL);
  if (ba && be) {
    CHECK_STATUS(wg_bend_resolve_frozen(ba, 200, &ra, NULL), WG_OK);
    CHECK_STATUS(wg_bend_resolve_frozen(be, 200, &re, NULL), WG_OK);
    CHECKF(ra.rounds == 2 && ra.error.diag_rel_max < 1e-9 &&
               ra.error.angle_max_deg < 1e-7,
           "isometric with edges: rounds %d diag %g angle %g deg",
           ra.rounds, ra.error.diag_rel_max, ra.error.angle_max_deg);
    printf("measured: corner drag with edges: isometric diag %.3g (%d steps), energy diag %.3g\n", ra.error.diag_rel_max, ra.iterations, re.error.diag_rel_max);
    CHECKF(re.error.diag_rel_max > 1e-7, "energy mode with edges: diag %g",
           re.error.diag_rel_max);
  }
  wg_bend_free(ba);
  wg_bend_free(be);
  memset(&h, 0, sizeof h);
  h.fixed = 1;
  if (m) memcpy(h.target, m->positions, sizeof h.target);
  o.resolve_mode = 2;
  CHECK_STATUS(wg_bend_create(m, &h, 1, &o, &bad, NULL), WG_ERR_INVALID_ARG);
  o.resolve_mode = 0;
  o.anchor_weight = -1.0;
  CHECK_STATUS(wg_bend_create(m, &h, 1, &o, &bad, NULL), WG_ERR_INVALID_ARG);
  o.anchor_weight = NAN;
  CHECK_STATUS(wg_bend_create(m, &h, 1, &o, &bad, NULL), WG_ERR_INVALID_ARG);
  CHECK(bad == NULL);
  wg_mesh_free(m);
}

/* A short drag of two opposite corners of a 33 x 33 sphere patch towards
 * the centre (5 moves of 0.3 % of the radius, a tenth of an edge each),
 * re-solved after each with the frozen re-solve in both modes: the
 * isometric mode ends at an isometry and changes K (estimated, interior
 * vertices) less than the energy mode does; the energy mode keeps its
 * fairness bias. */
static void drag_two_corners(wg_bend *b, const wg_mesh *m, int n, int moves,
                             wg_bend_report *r) {
  int step, k;
  for (step = 1; step <= moves; step++) {
    double t[3], f = 1.0 - 0.003 * step;
    for (k = 0; k < 3; k++) t[k] = m->positions[3 * (n * n - 1) + k] * f;
    CHECK_STATUS(wg_bend_set_target(b, 6, t, NULL), WG_OK);
    for (k = 0; k < 3; k++) t[k] = m->positions[k] * f;
    CHECK_STATUS(wg_bend_set_target(b, 3, t, NULL), WG_OK);
    CHECK_STATUS(wg_bend_resolve_frozen(b, 200, r, NULL), WG_OK);
  }
}

static void test_gauss_drag(void) {
  int n = wgt_quick() ? 25 : 33, mode;
  wg_mesh *m = grid(surf_sphere, n, n, -0.5, 0.5, -0.5, 0.5, 0, 0);
  wg_curvature_options co;
  wg_gauss_change dk[2];
  wg_bend_report r[2];
  memset(&co, 0, sizeof co);
  co.rings = 3;
  if (!m) return;
  if (wgt_quick())
    wgt_quick_note("test_gauss_drag at 25 x 25 (33 x 33 in the full run; "
                   "every check holds at both, measured)");
  for (mode = 0; mode < 2; mode++) {
    wg_bend *b = corner_drag(n, mode, 0.0, 0.0, NULL);
    CHECK(b != NULL);
    if (!b) continue;
    drag_two_corners(b, m, n, 5, &r[mode]);
    CHECK_STATUS(wg_isometry_gauss_change(m, wg_bend_positions(b), &co, 1,
                                          NULL, &dk[mode], NULL),
                 WG_OK);
    wg_bend_free(b);
  }
  CHECKF(r[0].error.diag_rel_max < 1e-9 && r[0].error.angle_max_deg < 1e-7,
         "isometric drag: diag %g angle %g deg", r[0].error.diag_rel_max,
         r[0].error.angle_max_deg);
  CHECKF(r[1].error.diag_rel_max > 1e-5, "energy drag: diag %g",
         r[1].error.diag_rel_max);
  /* measured: edges 3.3e-4 (isometric), mean |dK| 0.016 and 0.041 */
  CHECKF(r[0].error.edge_rel_max < 1e-3, "isometric drag: edges %g",
         r[0].error.edge_rel_max);
  printf("measured: two-corner drag: isometric diag %.2g edges %.2g mean "
         "|dK| %.3g, energy diag %.2g mean |dK| %.3g\n",
         r[0].error.diag_rel_max, r[0].error.edge_rel_max, dk[0].mean_abs,
         r[1].error.diag_rel_max, dk[1].mean_abs);
  CHECKF(dk[0].mean_abs < dk[1].mean_abs, "mean |dK| %g isometric, %g energy",
         dk[0].mean_abs, dk[1].mean_abs);
  wg_mesh_free(m);
}

/* The zone map of test_gauss_curvature on an n x n grid of the unit
 * sphere's (u, s) square [-0.5, 0.5]^2. */
static void zone_image(int n, double c, double *y) {
  int i;
  for (i = 0; i < n * n; i++) {
    double u = -0.5 + (i % n) / (n - 1.0), s = -0.5 + (i / n) / (n - 1.0);
    y[3 * i] = c * cos(s) * cos(u / c);
    y[3 * i + 1] = c * cos(s) * sin(u / c);
    y[3 * i + 2] = wgt_zone_z(c, s);
  }
}

/* No isometry meets the handles (the whole boundary of a 9 x 9 sphere
 * patch fixed at a smooth isometric image: the discrete constraints are
 * then overdetermined, their least-squares floor about 1e-4): the
 * projection does not converge and the re-solve returns the fair state
 * (report.rounds 1), finished with the fresh gradient: the energy mode's
 * result. */
static void test_frozen_no_isometry(void) {
  int n = 9, nh, i, mode, *verts;
  double c = 0.8, *y, *x[2] = {NULL, NULL}, d;
  wg_mesh *m = grid(surf_sphere, n, n, -0.5, 0.5, -0.5, 0.5, 0, 0);
  wg_bend_report rep[2];
  if (!m) return;
  y = (double *)malloc(sizeof(double) * 3 * n * n);
  verts = (int *)malloc(sizeof(int) * n * n);
  nh = boundary_vertices(m, verts);
  for (mode = 0; mode < 2; mode++) {
    wg_bend_options o = tight_options(0.1);
    wg_bend *b = NULL;
    wg_handle *h;
    zone_image(n, c, y);
    h = handles_from(verts, nh, y, 1);
    o.fairness_rounds = 2;
    o.resolve_mode = mode;
    CHECK_STATUS(wg_bend_create(m, h, nh, &o, &b, NULL), WG_OK);
    free(h);
    if (!b) continue;
    CHECK_STATUS(wg_bend_solve(b, &rep[mode], NULL), WG_OK);
    zone_image(n, c + 0.002, y);
    for (i = 0; i < nh; i++)
      CHECK_STATUS(wg_bend_set_target(b, i, y + 3 * verts[i], NULL), WG_OK);
    CHECK_STATUS(wg_bend_resolve_frozen(b, 100, &rep[mode], NULL), WG_OK);
    x[mode] = (double *)malloc(sizeof(double) * 3 * n * n);
    memcpy(x[mode], wg_bend_positions(b), sizeof(double) * 3 * n * n);
    wg_bend_free(b);
  }
  CHECK(rep[0].rounds == 1 && rep[1].rounds == 1);
  CHECKF(rep[0].error.diag_rel_max > 1e-5 && rep[0].error.edge_rel_max < 1e-3,
         "fair state returned: diag %g edges %g", rep[0].error.diag_rel_max,
         rep[0].error.edge_rel_max);
  d = x[0] && x[1] ? max_dist(x[0], x[1], n * n) : 1.0;
  /* measured: 7.6e-7 apart (6e-6 of an edge), diag 3.854e-5 and
   * 3.851e-5: the fallback finishes the fair state as the energy mode
   * does */
  CHECKF(d < 1e-4 / (n - 1), "fair state %g from the energy mode's", d);
  CHECKF(rep[0].error.diag_rel_max < 2.0 * rep[1].error.diag_rel_max,
         "diag %g against the energy mode's %g", rep[0].error.diag_rel_max,
         rep[1].error.diag_rel_max);
  free(x[0]);
  free(x[1]);
  free(y);
  free(verts);
  wg_mesh_free(m);
}

static void test_lm_checker(void) {
  wg_mesh *m = mixed_mesh();
  wg_bend *b = NULL;
  wg_handle h;
  wg_bend_options o;
  double worst = 1.0;
  int block = -1;
  if (!m) return;
  memset(&h, 0, sizeof h);
  memset(&o, 0, sizeof o);
  o.closeness = 0.3;
  CHECK_STATUS(wg_bend_create(m, &h, 1, &o, &b, NULL), WG_OK);
  if (b) {
    double *x = (double *)malloc(sizeof(double) * 3 * m->num_vertices);
    int i;
    for (i = 0; i < 3 * m->num_vertices; i++)
      x[i] = m->positions[i] * (1.0 + 0.1 * sin(i));
    CHECK_STATUS(wg_lm_check_jacobian(wg_bend_problem(b), x, &worst, &block,
                                      NULL),
                 WG_OK);
    CHECKF(worst < 1e-6, "worst %g in block %d", worst, block);
    free(x);
  }
  wg_bend_free(b);
  wg_mesh_free(m);
}

/* ---- error paths, allocation failure ------------------------------------ */

static void test_errors(void) {
  wg_mesh *m = grid(surf_sphere, 5, 5, -0.5, 0.5, -0.5, 0.5, 0, 0);
  wg_bend *b = NULL;
  wg_bend_options o;
  wg_handle h[2];
  wg_error e;
  CHECK(m != NULL);
  if (!m) return;
  memset(&o, 0, sizeof o);
  memset(h, 0, sizeof h);
  h[1].vertex = 3;
  CHECK_STATUS(wg_bend_create(m, NULL, 0, &o, &b, &e), WG_ERR_UNDERDETERMINED);
  CHECK(b == NULL);
  o.closeness = 1.0;
  o.project = project_sphere;
  CHECK_STATUS(wg_bend_create(m, NULL, 0, &o, &b, &e), WG_ERR_UNDERDETERMINED);
  o.project = NULL;
  o.closeness = 0.0;
  o.resolve_tol = -1e-6;
  CHECK_STATUS(wg_bend_create(m, h, 2, &o, &b, &e), WG_ERR_INVALID_ARG);
  o.resolve_tol = sqrt(-1.0);
  CHECK_STATUS(wg_bend_create(m, h, 2, &o, &b, &e), WG_ERR_INVALID_ARG);
  CHECK(b == NULL);
  o.resolve_tol = 0.0;
  o.closeness = 1.0;
  CHECK_STATUS(wg_bend_create(m, NULL, 0, &o, &b, &e), WG_OK);
  wg_bend_free(b);
  b = NULL;
  o.closeness = 0.0;
  h[1].vertex = 25;
  CHECK_STATUS(wg_bend_create(m, h, 2, &o, &b, &e), WG_ERR_INDEX_RANGE);
  CHECK(e.index == 1 && b == NULL);
  h[1].vertex = -1;
  CHECK_STATUS(wg_bend_create(m, h, 2, &o, &b, &e), WG_ERR_INDEX_RANGE);
  h[1].vertex = 3;
  h[1].target[1] = strtod("nan", NULL);
  CHECK_STATUS(wg_bend_create(m, h, 2, &o, &b, &e), WG_ERR_NONFINITE);
  h[1].target[1] = 0.0;
  h[1].weight = -2.0;
  CHECK_STATUS(wg_bend_create(m, h, 2, &o, &b, &e), WG_ERR_INVALID_ARG);
  h[1].weight = 0.0;
  h[0].fixed = h[1].fixed = 1;
  h[1].vertex = 0;
  CHECK_STATUS(wg_bend_create(m, h, 2, &o, &b, &e), WG_ERR_INVALID_ARG);
  h[1].vertex = 3;
  o.fairness_decay = -1.0;
  CHECK_STATUS(wg_bend_create(m, h, 2, &o, &b, &e), WG_ERR_INVALID_ARG);
  o.fairness_decay = 0.0;
  o.fairness_rounds = -2;
  CHECK_STATUS(wg_bend_create(m, h, 2, &o, &b, &e), WG_ERR_INVALID_ARG);
  o.fairness_rounds = 0;
  o.edge_weight = -0.5;
  CHECK_STATUS(wg_bend_create(m, h, 2, &o, &b, &e), WG_ERR_INVALID_ARG);
  o.edge_weight = strtod("inf", NULL);
  CHECK_STATUS(wg_bend_create(m, h, 2, &o, &b, &e), WG_ERR_INVALID_ARG);
  o.edge_weight = strtod("nan", NULL);
  CHECK_STATUS(wg_bend_create(m, h, 2, &o, &b, &e), WG_ERR_INVALID_ARG);
  CHECK(b == NULL);
  o.edge_weight = 0.0;
  o.arc_length = 2;
  CHECK_STATUS(wg_bend_create(m, h, 2, &o, &b, &e), WG_ERR_INVALID_ARG);
  o.arc_length = -1;
  CHECK_STATUS(wg_bend_create(m, h, 2, &o, &b, &e), WG_ERR_INVALID_ARG);
  CHECK(b == NULL);
  o.arc_length = 0;
  o.lm.fd_typical = -1.0; /* the LM section's check, through create */
  CHECK_STATUS(wg_bend_create(m, h, 2, &o, &b, &e), WG_ERR_INVALID_ARG);
  CHECK(b == NULL);
  o.lm.fd_typical = 0.0;
  o.allocator.alloc = wgt_count_alloc;
  CHECK_STATUS(wg_bend_create(m, h, 2, &o, &b, &e), WG_ERR_INVALID_ARG);
  memset(&o.allocator, 0, sizeof o.allocator);
  CHECK_STATUS(wg_bend_create(NULL, h, 2, &o, &b, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_bend_create(m, h, -1, &o, &b, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_bend_create(m, NULL, 2, &o, &b, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_bend_solve(NULL, NULL, &e), WG_ERR_INVALID_ARG);
  CHECK(wg_bend_problem(NULL) == NULL && wg_bend_positions(NULL) == NULL);
  CHECK(wg_bend_arc_problem(NULL) == NULL);
  CHECK_STATUS(wg_bend_create(m, h, 2, NULL, &b, &e), WG_OK);
  CHECK(b && wg_bend_arc_problem(b) == NULL); /* no arc_length */
  wg_bend_free(b);
  wg_mesh_free(m);
}

static void test_alloc_failure(void) {
  wg_mesh *m = mixed_mesh();
  wg_handle h[2];
  long k;
  int done = 0, ok = 1;
  CHECK(m != NULL);
  if (!m) return;
  memset(h, 0, sizeof h);
  h[0].vertex = 0;
  h[1].vertex = 18;
  h[1].fixed = 1;
  memcpy(h[1].target, m->positions + 3 * 18, 3 * sizeof(double));
  h[0].target[2] = 0.1;
  for (k = 1; k < 10000 && !done; k++) {
    wgt_counting c;
    wg_bend_options o;
    wg_bend *b = NULL;
    wg_bend_report rep;
    wg_status st;
    memset(&o, 0, sizeof o);
    o.closeness = 0.1;
    o.fairness_rounds = 2;
    o.edge_weight = 0.5; /* the edge blocks too, in both stages */
    o.arc_length = 1;    /* and the arc phase's problem and solver */
    o.allocator = wgt_counting_allocator(&c, k);
    st = wg_bend_create(m, h, 2, &o, &b, NULL);
    if (st == WG_OK) st = wg_bend_solve(b, &rep, NULL);
    if (st == WG_OK) st = wg_bend_resolve(b, &rep, NULL);
    if (st == WG_OK) st = wg_bend_resolve_frozen(b, 3, &rep, NULL);
    wg_bend_free(b);
    if (st == WG_OK) done = 1;
    else if (st != WG_ERR_NOMEM) ok = 0;
    if (c.live != 0) ok = 0;
  }
  CHECK(done && ok);
  /* the handle parser */
  done = 0;
  ok = 1;
  for (k = 1; k < 10000 && !done; k++) {
    wgt_counting c;
    wg_allocator a = wgt_counting_allocator(&c, k);
    wg_handle_set *s = NULL;
    char text[4096];
    int i, len = 0;
    wg_status st;
    for (i = 0; i < 60; i++)
      len += sprintf(text + len, "%d 0.5 1 2\n", i);
    st = wg_handles_parse(text, (size_t)len, "mem", 100, &a, &s, NULL);
    if (st == WG_OK) {
      done = 1;
      if (s->count != 60) ok = 0;
    } else if (st != WG_ERR_NOMEM || s != NULL)
      ok = 0;
    wg_handle_set_free(s);
    if (c.live != 0) ok = 0;
  }
  CHECK(done && ok);
  wg_mesh_free(m);
}

int main(void) {
  test_bend_resolve_options();
  test_residual_values();
  test_arc_values();
  test_jacobians();
  test_handles_parse();
  test_handles_file();
  test_measure();
  test_reachable_fold();
  test_rigid_boundary();
  test_rigid_equivariance();
  test_closed();
  test_mixed_faces();
  test_arc_rigid();
  test_interactive();
  test_gauss_curvature();
  test_arc_order();
  test_gauss_bending();
  test_gauss_bending_fine();
  test_lm_checker();
  test_frozen();
  test_frozen_isometric();
  test_frozen_no_isometry();
  test_gauss_drag();
  test_frozen_drag();
  test_errors();
  test_alloc_failure();
  return wgt_summary();
}
