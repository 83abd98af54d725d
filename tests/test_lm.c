/* Tests of section 4 (lm): Levenberg-Marquardt over residual blocks.
 * - small problems against a dense Gauss-Newton / normal-equations solve
 *   written here (same answer);
 * - classic problems with known minima (Moré, Garbow, Hillstrom 1981,
 *   "Testing unconstrained optimization software", ACM TOMS 7(1));
 * - finite-difference Jacobians, the Jacobian checker, fixed variables,
 *   the reusable solver (no allocation in a run);
 * - every error path, and out of memory at every allocation.
 * The NIST StRD problems are in test_lm_nist.c. */
#include "wgtest.h"

/* ---- helpers -------------------------------------------------------------- */

static void sub3(double *o, const double *a, const double *b) {
  o[0] = a[0] - b[0];
  o[1] = a[1] - b[1];
  o[2] = a[2] - b[2];
}
static double norm3(const double *a) {
  return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

static void problem_init(wg_lm_problem *p, int nvars, int nblocks,
                         const wg_lm_block *blocks) {
  memset(p, 0, sizeof *p);
  p->num_vars = nvars;
  p->num_blocks = nblocks;
  p->blocks = blocks;
}

/* Run to the limits of rounding: only the step test ends these. */
static void tight_options(wg_lm_options *o) {
  memset(o, 0, sizeof *o);
  o->max_iterations = 2000;
  o->gradient_tol = -1;
  o->cost_tol = -1;
  o->step_tol = 1e-15;
}

/* Dense Gauss-Newton over a problem's free variables (analytic Jacobians),
 * independent of the solver: full steps from x until they vanish. */
static int dense_gauss_newton(const wg_lm_problem *p, double *x, int iters) {
  enum { MAXV = 16, MAXR = 8 };
  int it, b, n = p->num_vars, i, j, k;
  for (it = 0; it < iters; it++) {
    double A[MAXV * MAXV], g[MAXV], step = 0;
    memset(A, 0, sizeof A);
    memset(g, 0, sizeof g);
    for (b = 0; b < p->num_blocks; b++) {
      const wg_lm_block *blk = &p->blocks[b];
      double xb[MAXV], r[MAXR], J[MAXR * MAXV];
      for (k = 0; k < blk->num_vars; k++) xb[k] = x[blk->vars[k]];
      if (blk->eval(xb, r, J, blk->user)) return 0;
      for (i = 0; i < blk->num_residuals; i++)
        for (j = 0; j < blk->num_vars; j++) {
          int vj = blk->vars[j];
          if (p->fixed && p->fixed[vj]) continue;
          g[vj] -= J[i * blk->num_vars + j] * r[i];
          for (k = 0; k < blk->num_vars; k++) {
            int vk = blk->vars[k];
            if (p->fixed && p->fixed[vk]) continue;
            A[vj * n + vk] += J[i * blk->num_vars + j] * J[i * blk->num_vars + k];
          }
        }
    }
    for (j = 0; j < n; j++)
      if (p->fixed && p->fixed[j]) {
        A[j * n + j] = 1;
        g[j] = 0;
      }
    if (!wgt_spd_solve(A, g, n)) return 0;
    for (j = 0; j < n; j++) {
      x[j] += g[j];
      step += g[j] * g[j];
    }
    if (sqrt(step) < 1e-15) break;
  }
  return 1;
}

/* |J^T r|_inf over the free variables (analytic Jacobians). */
static double gradient_norm(const wg_lm_problem *p, const double *x) {
  double g[16] = {0}, m = 0;
  int b, i, j;
  for (b = 0; b < p->num_blocks; b++) {
    const wg_lm_block *blk = &p->blocks[b];
    double xb[16], r[8], J[128];
    for (j = 0; j < blk->num_vars; j++) xb[j] = x[blk->vars[j]];
    blk->eval(xb, r, J, blk->user);
    for (i = 0; i < blk->num_residuals; i++)
      for (j = 0; j < blk->num_vars; j++)
        g[blk->vars[j]] += J[i * blk->num_vars + j] * r[i];
  }
  for (j = 0; j < p->num_vars; j++)
    if (!(p->fixed && p->fixed[j]) && fabs(g[j]) > m) m = fabs(g[j]);
  return m;
}

/* ---- small problems against the dense solve ------------------------------- */

/* Mildly nonlinear block on two variables: r = (x0 - a x1^2, sin x1 - b +
 * 0.1 x0) with a, b in user. */
static int mild_eval(const double *x, double *r, double *J, void *user) {
  const double *ab = (const double *)user;
  r[0] = x[0] - ab[0] * x[1] * x[1] - ab[2];
  r[1] = sin(x[1]) - ab[1] + 0.1 * x[0];
  if (J) {
    J[0] = 1;
    J[1] = -2 * ab[0] * x[1];
    J[2] = 0.1;
    J[3] = cos(x[1]);
  }
  return 0;
}

static void test_linear_vs_dense(void) {
  /* 8 variables, overlapping random linear blocks, variable 2 fixed: the
   * minimiser is the solution of the normal equations. */
  enum { NV = 8, NB = 10 };
  static int vars[NB][3];
  wgt_linblock L[NB];
  wg_lm_block blocks[NB];
  wg_lm_problem p;
  wg_lm_options o;
  wg_lm_report rep;
  unsigned char fixed[NV] = {0, 0, 1, 0, 0, 0, 0, 0};
  double x[NV], xd[NV], maxdiff = 0;
  wg_rng rng;
  int b, k;
  wg_rng_seed(&rng, 7);
  for (b = 0; b < NB; b++) {
    L[b].nres = 3;
    L[b].nvars = 3;
    for (k = 0; k < 3; k++) vars[b][k] = (b + 3 * k) % NV;
    for (k = 0; k < 9; k++) L[b].M[k] = wg_rng_normal(&rng);
    for (k = 0; k < 3; k++) L[b].c[k] = wg_rng_normal(&rng);
    wgt_lm_block(&blocks[b], 3, 3, vars[b], wgt_linblock_eval, &L[b], 1);
  }
  problem_init(&p, NV, NB, blocks);
  p.fixed = fixed;
  for (k = 0; k < NV; k++) x[k] = xd[k] = 0.5 * k;
  tight_options(&o);
  CHECK_STATUS(wg_lm_solve(&p, x, &o, &rep, NULL), WG_OK);
  CHECK(dense_gauss_newton(&p, xd, 3));
  for (k = 0; k < NV; k++) {
    double d = fabs(x[k] - xd[k]);
    if (d > maxdiff) maxdiff = d;
  }
  CHECKF(maxdiff < 1e-12, "linear LS: max |x - x_dense| = %g", maxdiff);
  CHECK(x[2] == 1.0); /* fixed: untouched */
  CHECK(rep.num_residuals == 3 * NB);
  CHECK(rep.num_unknowns == NV - 1);
  CHECK(rep.jacobian_nnz == (size_t)(NB * 3 * 3 - 3 * 3)); /* var 2 in 3 blocks */
  CHECK(rep.factor_nnz >= (size_t)(NV - 1));
  CHECK(rep.final_cost <= rep.initial_cost);
  CHECK(rep.stop == WG_LM_STOP_STEP);
}

static void test_nonlinear_vs_dense(void) {
  /* a chain of mildly nonlinear blocks x_k, x_{k+1}, and a weak linear
   * anchor on each variable so the minimiser is well conditioned; GN
   * converges */
  enum { NV = 7, NB = NV - 1 };
  static int vars[NB][2], avars[NV][1];
  double ab[NB][3];
  wgt_linblock anchors[NV];
  wg_lm_block blocks[NB + NV];
  wg_lm_problem p;
  wg_lm_options o;
  wg_lm_report rep;
  double x[NV], xd[NV], maxdiff = 0;
  int b, k;
  for (b = 0; b < NB; b++) {
    vars[b][0] = b;
    vars[b][1] = b + 1;
    ab[b][0] = 0.3 + 0.05 * b;
    ab[b][1] = 0.2 * b - 0.4;
    ab[b][2] = 0.1 * b;
    wgt_lm_block(&blocks[b], 2, 2, vars[b], mild_eval, ab[b], 1);
  }
  for (k = 0; k < NV; k++) {
    avars[k][0] = k;
    anchors[k].nres = 1;
    anchors[k].nvars = 1;
    anchors[k].M[0] = 0.3;
    anchors[k].c[0] = 0.03 * k;
    wgt_lm_block(&blocks[NB + k], 1, 1, avars[k], wgt_linblock_eval, &anchors[k], 1);
  }
  problem_init(&p, NV, NB + NV, blocks);
  for (k = 0; k < NV; k++) x[k] = 0.1;
  tight_options(&o);
  CHECK_STATUS(wg_lm_solve(&p, x, &o, &rep, NULL), WG_OK);
  /* the dense solve starts near, not at, the LM answer */
  for (k = 0; k < NV; k++) xd[k] = x[k] + 0.05 * (k % 3 - 1);
  CHECK(dense_gauss_newton(&p, xd, 50));
  for (k = 0; k < NV; k++) {
    double d = fabs(x[k] - xd[k]);
    if (d > maxdiff) maxdiff = d;
  }
  CHECKF(maxdiff < 1e-13, "nonlinear: max |x - x_dense| = %g", maxdiff);
  CHECKF(gradient_norm(&p, x) < 1e-14, "nonlinear: gradient %g",
         gradient_norm(&p, x));
  CHECK(rep.final_cost < rep.initial_cost);
  CHECK(rep.jacobian_evaluations >= 1 && rep.residual_evaluations >= 1);

  /* the same with finite-difference Jacobians: same answer */
  {
    double xf[NV];
    for (b = 0; b < NB; b++) blocks[b].has_jacobian = 0;
    for (k = 0; k < NV; k++) xf[k] = 0.1;
    CHECK_STATUS(wg_lm_solve(&p, xf, &o, &rep, NULL), WG_OK);
    maxdiff = 0;
    for (k = 0; k < NV; k++) {
      double d = fabs(x[k] - xf[k]);
      if (d > maxdiff) maxdiff = d;
    }
    CHECKF(maxdiff < 1e-9, "finite differences: max |x - x_analytic| = %g",
           maxdiff);
  }
}

/* ---- Moré, Garbow, Hillstrom 1981 --------------------------------------- */

typedef struct mgh {
  const char *name;
  int n, m;
  int (*f)(const double *x, double *r, double *J, void *user);
  double start[4];
  double fmin;    /* f = sum r^2 at the minimum, as MGH give it */
  double fmin_alt;/* another minimum the start may lead to; -1 none */
  double xmin[4]; /* the minimiser, or NaN-free zeros when not checked */
  int check_x;
  double ftol;    /* relative (absolute when fmin = 0) */
} mgh;

static int mgh_rosenbrock(const double *x, double *r, double *J, void *u) {
  (void)u;
  r[0] = 10 * (x[1] - x[0] * x[0]);
  r[1] = 1 - x[0];
  if (J) {
    J[0] = -20 * x[0];
    J[1] = 10;
    J[2] = -1;
    J[3] = 0;
  }
  return 0;
}
static int mgh_freudenstein_roth(const double *x, double *r, double *J, void *u) {
  (void)u;
  r[0] = -13 + x[0] + ((5 - x[1]) * x[1] - 2) * x[1];
  r[1] = -29 + x[0] + ((x[1] + 1) * x[1] - 14) * x[1];
  if (J) {
    J[0] = 1;
    J[1] = 10 * x[1] - 3 * x[1] * x[1] - 2;
    J[2] = 1;
    J[3] = 3 * x[1] * x[1] + 2 * x[1] - 14;
  }
  return 0;
}
static int mgh_powell_badly_scaled(const double *x, double *r, double *J, void *u) {
  (void)u;
  r[0] = 1e4 * x[0] * x[1] - 1;
  r[1] = exp(-x[0]) + exp(-x[1]) - 1.0001;
  if (J) {
    J[0] = 1e4 * x[1];
    J[1] = 1e4 * x[0];
    J[2] = -exp(-x[0]);
    J[3] = -exp(-x[1]);
  }
  return 0;
}
static int mgh_brown_badly_scaled(const double *x, double *r, double *J, void *u) {
  (void)u;
  r[0] = x[0] - 1e6;
  r[1] = x[1] - 2e-6;
  r[2] = x[0] * x[1] - 2;
  if (J) {
    J[0] = 1;
    J[1] = 0;
    J[2] = 0;
    J[3] = 1;
    J[4] = x[1];
    J[5] = x[0];
  }
  return 0;
}
static int mgh_beale(const double *x, double *r, double *J, void *u) {
  static const double y[3] = {1.5, 2.25, 2.625};
  int i;
  (void)u;
  for (i = 0; i < 3; i++) {
    double p = pow(x[1], i + 1);
    r[i] = y[i] - x[0] * (1 - p);
    if (J) {
      J[2 * i] = -(1 - p);
      J[2 * i + 1] = x[0] * (i + 1) * pow(x[1], i);
    }
  }
  return 0;
}
static int mgh_jennrich_sampson(const double *x, double *r, double *J, void *u) {
  int i;
  (void)u;
  for (i = 1; i <= 10; i++) {
    r[i - 1] = 2 + 2 * i - (exp(i * x[0]) + exp(i * x[1]));
    if (J) {
      J[2 * (i - 1)] = -i * exp(i * x[0]);
      J[2 * (i - 1) + 1] = -i * exp(i * x[1]);
    }
  }
  return 0;
}
static int mgh_helical_valley(const double *x, double *r, double *J, void *u) {
  const double tpi = 2 * 3.14159265358979323846;
  double th = atan(x[1] / x[0]) / tpi + (x[0] < 0 ? 0.5 : 0.0);
  double q = x[0] * x[0] + x[1] * x[1], s = sqrt(q);
  (void)u;
  if (x[0] == 0) return 1;
  r[0] = 10 * (x[2] - 10 * th);
  r[1] = 10 * (s - 1);
  r[2] = x[2];
  if (J) {
    J[0] = 100 * x[1] / (tpi * q);
    J[1] = -100 * x[0] / (tpi * q);
    J[2] = 10;
    J[3] = 10 * x[0] / s;
    J[4] = 10 * x[1] / s;
    J[5] = 0;
    J[6] = 0;
    J[7] = 0;
    J[8] = 1;
  }
  return 0;
}
static int mgh_bard(const double *x, double *r, double *J, void *u) {
  static const double y[15] = {0.14, 0.18, 0.22, 0.25, 0.29, 0.32, 0.35, 0.39,
                               0.37, 0.58, 0.73, 0.96, 1.34, 2.10, 4.39};
  int i;
  (void)u;
  for (i = 1; i <= 15; i++) {
    double ui = i, vi = 16 - i, wi = ui < vi ? ui : vi, d = vi * x[1] + wi * x[2];
    r[i - 1] = y[i - 1] - (x[0] + ui / d);
    if (J) {
      J[3 * (i - 1)] = -1;
      J[3 * (i - 1) + 1] = ui * vi / (d * d);
      J[3 * (i - 1) + 2] = ui * wi / (d * d);
    }
  }
  return 0;
}
static int mgh_gaussian(const double *x, double *r, double *J, void *u) {
  static const double y[15] = {0.0009, 0.0044, 0.0175, 0.0540, 0.1295,
                               0.2420, 0.3521, 0.3989, 0.3521, 0.2420,
                               0.1295, 0.0540, 0.0175, 0.0044, 0.0009};
  int i;
  (void)u;
  for (i = 1; i <= 15; i++) {
    double t = (8 - i) / 2.0, d = t - x[2], e = exp(-x[1] * d * d / 2);
    r[i - 1] = x[0] * e - y[i - 1];
    if (J) {
      J[3 * (i - 1)] = e;
      J[3 * (i - 1) + 1] = -x[0] * e * d * d / 2;
      J[3 * (i - 1) + 2] = x[0] * e * x[1] * d;
    }
  }
  return 0;
}
static int mgh_box3d(const double *x, double *r, double *J, void *u) {
  int i;
  (void)u;
  for (i = 1; i <= 10; i++) {
    double t = 0.1 * i, c = exp(-t) - exp(-10 * t);
    r[i - 1] = exp(-t * x[0]) - exp(-t * x[1]) - x[2] * c;
    if (J) {
      J[3 * (i - 1)] = -t * exp(-t * x[0]);
      J[3 * (i - 1) + 1] = t * exp(-t * x[1]);
      J[3 * (i - 1) + 2] = -c;
    }
  }
  return 0;
}
static int mgh_powell_singular(const double *x, double *r, double *J, void *u) {
  const double s5 = sqrt(5.0), s10 = sqrt(10.0);
  (void)u;
  r[0] = x[0] + 10 * x[1];
  r[1] = s5 * (x[2] - x[3]);
  r[2] = (x[1] - 2 * x[2]) * (x[1] - 2 * x[2]);
  r[3] = s10 * (x[0] - x[3]) * (x[0] - x[3]);
  if (J) {
    memset(J, 0, 16 * sizeof(double));
    J[0] = 1;
    J[1] = 10;
    J[6] = s5;
    J[7] = -s5;
    J[9] = 2 * (x[1] - 2 * x[2]);
    J[10] = -4 * (x[1] - 2 * x[2]);
    J[12] = 2 * s10 * (x[0] - x[3]);
    J[15] = -2 * s10 * (x[0] - x[3]);
  }
  return 0;
}
static int mgh_wood(const double *x, double *r, double *J, void *u) {
  const double s90 = sqrt(90.0), s10 = sqrt(10.0);
  (void)u;
  r[0] = 10 * (x[1] - x[0] * x[0]);
  r[1] = 1 - x[0];
  r[2] = s90 * (x[3] - x[2] * x[2]);
  r[3] = 1 - x[2];
  r[4] = s10 * (x[1] + x[3] - 2);
  r[5] = (x[1] - x[3]) / s10;
  if (J) {
    memset(J, 0, 24 * sizeof(double));
    J[0] = -20 * x[0];
    J[1] = 10;
    J[4] = -1;
    J[10] = -2 * s90 * x[2];
    J[11] = s90;
    J[14] = -1;
    J[17] = s10;
    J[19] = s10;
    J[21] = 1 / s10;
    J[23] = -1 / s10;
  }
  return 0;
}
static int mgh_brown_dennis(const double *x, double *r, double *J, void *u) {
  int i;
  (void)u;
  for (i = 1; i <= 20; i++) {
    double t = i / 5.0, a = x[0] + t * x[1] - exp(t),
           b = x[2] + x[3] * sin(t) - cos(t);
    r[i - 1] = a * a + b * b;
    if (J) {
      J[4 * (i - 1)] = 2 * a;
      J[4 * (i - 1) + 1] = 2 * a * t;
      J[4 * (i - 1) + 2] = 2 * b;
      J[4 * (i - 1) + 3] = 2 * b * sin(t);
    }
  }
  return 0;
}

static const mgh mgh_problems[] = {
    {"rosenbrock", 2, 2, mgh_rosenbrock, {-1.2, 1}, 0, -1, {1, 1}, 1, 1e-20},
    {"freudenstein_roth", 2, 2, mgh_freudenstein_roth, {0.5, -2}, 0, 48.9842,
     {5, 4}, 0, 1e-6},
    {"powell_badly_scaled", 2, 2, mgh_powell_badly_scaled, {0, 1}, 0, -1,
     {1.098159e-5, 9.106146}, 1, 1e-20},
    /* the relative step test (|h| <= tol |x|, |x| = 1e6) ends this run
     * with x2 = 2e-6 right to about 1e-4: f ~ 5e-20 */
    {"brown_badly_scaled", 2, 3, mgh_brown_badly_scaled, {1, 1}, 0, -1,
     {1e6, 2e-6}, 1, 1e-19},
    {"beale", 2, 3, mgh_beale, {1, 1}, 0, -1, {3, 0.5}, 1, 1e-20},
    {"jennrich_sampson", 2, 10, mgh_jennrich_sampson, {0.3, 0.4}, 124.362, -1,
     {0.2578, 0.2578}, 1, 1e-5},
    {"helical_valley", 3, 3, mgh_helical_valley, {-1, 0, 0}, 0, -1, {1, 0, 0},
     1, 1e-20},
    {"bard", 3, 15, mgh_bard, {1, 1, 1}, 8.21487e-3, 17.4286, {0}, 0, 1e-5},
    {"gaussian", 3, 15, mgh_gaussian, {0.4, 1, 0}, 1.12793e-8, -1, {0}, 0, 1e-5},
    {"box3d", 3, 10, mgh_box3d, {0, 10, 20}, 0, -1, {1, 10, 1}, 1, 1e-20},
    {"powell_singular", 4, 4, mgh_powell_singular, {3, -1, 0, 1}, 0, -1,
     {0, 0, 0, 0}, 0, 1e-20},
    {"wood", 4, 6, mgh_wood, {-3, -1, -3, -1}, 0, 7.87697, {1, 1, 1, 1}, 0,
     1e-20},
    {"brown_dennis", 4, 20, mgh_brown_dennis, {25, 5, -5, -1}, 85822.2, -1,
     {0}, 0, 1e-5}};

/* Whether f (= 2 cost) is the instance's certified minimum (or its
 * documented other local minimum). */
static int mgh_reached(const mgh *t, double f) {
  int ok = t->fmin == 0 ? f <= t->ftol : fabs(f - t->fmin) <= t->ftol * t->fmin;
  if (!ok && t->fmin_alt > 0) ok = fabs(f - t->fmin_alt) <= 1e-5 * t->fmin_alt;
  return ok;
}

static void test_mgh(void) {
  static const int vars[4] = {0, 1, 2, 3};
  size_t k;
  for (k = 0; k < sizeof mgh_problems / sizeof mgh_problems[0]; k++) {
    const mgh *t = &mgh_problems[k];
    int fd;
    for (fd = 0; fd < 2; fd++) {
      wg_lm_block blk;
      wg_lm_problem p;
      wg_lm_options o;
      wg_lm_report rep;
      double x[4], f, err_j;
      int worst, i, ok;
      wgt_lm_block(&blk, t->m, t->n, vars, t->f, NULL, !fd);
      problem_init(&p, t->n, 1, &blk);
      memcpy(x, t->start, sizeof x);
      if (!fd) {
        CHECK_STATUS(wg_lm_check_jacobian(&p, x, &err_j, &worst, NULL), WG_OK);
        CHECKF(err_j < 1e-6 && worst == 0, "%s: Jacobian check %g", t->name,
               err_j);
      }
      tight_options(&o);
      CHECK_STATUS(wg_lm_solve(&p, x, &o, &rep, NULL), WG_OK);
      f = 2 * rep.final_cost;
      ok = mgh_reached(t, f);
      printf("mgh %-20s %s: f = %.6g after %d iterations\n", t->name,
             fd ? "finite differences" : "analytic          ", f,
             rep.iterations);
      CHECKF(ok, "MGH %s (%s): f = %.10g, expected %g", t->name,
             fd ? "fd" : "analytic", f, t->fmin);
      if (t->check_x && f <= t->ftol + 1e-30)
        for (i = 0; i < t->n; i++)
          CHECKF(fabs(x[i] - t->xmin[i]) <= 1e-6 * (fabs(t->xmin[i]) + 1e-6) ||
                     fabs(x[i] - t->xmin[i]) < 1e-4 * fabs(t->xmin[i]),
                 "MGH %s: x[%d] = %.10g, expected %.10g", t->name, i, x[i],
                 t->xmin[i]);
      for (i = 0; i < t->n; i++) CHECK(x[i] - x[i] == 0.0);
    }
  }
}

/* ---- fixed variables, reusable solver, checker --------------------------- */

/* Anchor: r = w (x - target[0..2]), 3 variables; target in user. */
static int anchor_eval(const double *x, double *r, double *J, void *user) {
  const double *t = (const double *)user;
  int k;
  for (k = 0; k < 3; k++) r[k] = x[k] - t[k];
  if (J) {
    memset(J, 0, 9 * sizeof(double));
    J[0] = J[4] = J[8] = 1;
  }
  return 0;
}
/* Spring of rest length 1 between two points (3 + 3 variables). */
static int spring_eval(const double *x, double *r, double *J, void *user) {
  double d[3], L;
  int k;
  (void)user;
  sub3(d, x, x + 3);
  L = norm3(d);
  if (!(L > 0)) return 1;
  r[0] = L - 1;
  if (J)
    for (k = 0; k < 3; k++) {
      J[k] = d[k] / L;
      J[3 + k] = -d[k] / L;
    }
  return 0;
}

/* A chain of 6 points, springs between neighbours, point 0 fixed, an
 * anchor pulling point 5 to `target`. */
typedef struct chain {
  int vars_spring[5][6], vars_anchor[3];
  double target[3];
  unsigned char fixed[18];
  wg_lm_block blocks[6];
  wg_lm_problem p;
} chain;

static void chain_init(chain *c) {
  int s, k;
  memset(c, 0, sizeof *c);
  for (s = 0; s < 5; s++) {
    for (k = 0; k < 6; k++) c->vars_spring[s][k] = 3 * s + k;
    wgt_lm_block(&c->blocks[s], 1, 6, c->vars_spring[s], spring_eval, NULL, 1);
  }
  for (k = 0; k < 3; k++) c->vars_anchor[k] = 15 + k;
  c->target[0] = 3;
  c->target[1] = 2;
  c->target[2] = 1;
  wgt_lm_block(&c->blocks[5], 3, 3, c->vars_anchor, anchor_eval, c->target, 1);
  c->fixed[0] = c->fixed[1] = c->fixed[2] = 1;
  problem_init(&c->p, 18, 6, c->blocks);
  c->p.fixed = c->fixed;
  c->p.var_block_size = 3;
}
static void chain_start(double *x) {
  int k;
  for (k = 0; k < 6; k++) {
    x[3 * k] = 0.9 * k;
    x[3 * k + 1] = 0.1 * (k % 2);
    x[3 * k + 2] = 0;
  }
}

static void test_solver_reuse(void) {
  chain c;
  wgt_counting cnt;
  wg_lm_options o;
  wg_lm_solver *s = NULL;
  wg_lm_report rep, rep2;
  double x[18], y[18], len;
  long calls;
  int k;
  chain_init(&c);
  memset(&o, 0, sizeof o);
  o.allocator = wgt_counting_allocator(&cnt, 0);
  CHECK_STATUS(wg_lm_solver_create(&c.p, &o, &s, NULL), WG_OK);
  chain_start(x);
  calls = cnt.calls;
  CHECK_STATUS(wg_lm_solver_run(s, x, &rep, NULL), WG_OK);
  CHECKF(cnt.calls == calls, "a run allocated %ld times", cnt.calls - calls);
  /* target (3,2,1) lies within reach (|t| = 3.74 < 5): cost 0 */
  CHECK(rep.final_cost < 1e-20);
  CHECK(x[0] == 0 && x[1] == 0 && x[2] == 0);
  CHECK_NEAR(x[15], 3, 1e-9);
  CHECK_NEAR(x[16], 2, 1e-9);
  CHECK_NEAR(x[17], 1, 1e-9);
  for (k = 0; k < 5; k++) {
    double d[3];
    sub3(d, x + 3 * k, x + 3 * k + 3);
    CHECK_NEAR(norm3(d), 1.0, 1e-9);
  }
  /* move the target out of reach (user data changes between runs): the
   * chain straightens towards it; the answer equals a fresh solve's */
  c.target[0] = 8;
  c.target[1] = 0;
  c.target[2] = 0;
  wg_lm_solver_free(s);
  CHECK(cnt.live == 0);
  tight_options(&o);
  o.allocator = wgt_counting_allocator(&cnt, 0);
  CHECK_STATUS(wg_lm_solver_create(&c.p, &o, &s, NULL), WG_OK);
  calls = cnt.calls;
  CHECK_STATUS(wg_lm_solver_run(s, x, &rep, NULL), WG_OK);
  CHECK(cnt.calls == calls);
  chain_start(y);
  memset(&o, 0, sizeof o);
  tight_options(&o);
  {
    double xr[18];
    chain_start(xr);
    CHECK_STATUS(wg_lm_solver_run(s, xr, &rep, NULL), WG_OK);
    CHECK_STATUS(wg_lm_solve(&c.p, y, &o, &rep2, NULL), WG_OK);
    for (k = 0; k < 18; k++) CHECK_NEAR(xr[k], y[k], 1e-8);
    CHECK_NEAR(rep.final_cost, rep2.final_cost, 1e-12);
  }
  /* straight chain: end at 5 + 3/(1+5)... check stationarity instead:
   * points on the x axis, equal stretch */
  len = x[15];
  CHECK(len > 5 && len < 8);
  for (k = 0; k < 6; k++)
    CHECKF(fabs(x[3 * k + 1]) < 1e-6 && fabs(x[3 * k + 2]) < 1e-6,
           "point %d: %g %g %g (cost %g, stop %d)", k, x[3 * k], x[3 * k + 1],
           x[3 * k + 2], rep.final_cost, (int)rep.stop);
  wg_lm_solver_free(s);
  CHECK(cnt.live == 0);
  wg_lm_solver_free(NULL);
}

static int wrong_jacobian_eval(const double *x, double *r, double *J, void *u) {
  (void)u;
  r[0] = x[0] * x[0];
  if (J) J[0] = 3 * x[0]; /* should be 2 x */
  return 0;
}

static void test_check_jacobian(void) {
  chain c;
  wg_lm_block bad;
  wg_lm_block blocks[7];
  wg_lm_problem p;
  static const int v0[1] = {4};
  double x[18], e;
  int worst;
  chain_init(&c);
  chain_start(x);
  CHECK_STATUS(wg_lm_check_jacobian(&c.p, x, &e, &worst, NULL), WG_OK);
  CHECKF(e < 1e-7, "chain: Jacobian error %g", e);
  CHECK(worst >= 0 && worst < 6);
  memcpy(blocks, c.blocks, sizeof c.blocks);
  wgt_lm_block(&bad, 1, 1, v0, wrong_jacobian_eval, NULL, 1);
  blocks[6] = bad;
  p = c.p;
  p.blocks = blocks;
  p.num_blocks = 7;
  CHECK_STATUS(wg_lm_check_jacobian(&p, x, &e, &worst, NULL), WG_OK);
  CHECK(worst == 6);
  CHECK(e > 0.1);
  /* no analytic block: worst -1, error 0 */
  blocks[0].has_jacobian = 0;
  p.blocks = blocks;
  p.num_blocks = 1;
  CHECK_STATUS(wg_lm_check_jacobian(&p, x, &e, &worst, NULL), WG_OK);
  CHECK(worst == -1 && e == 0);
  CHECK_STATUS(wg_lm_check_jacobian(NULL, x, &e, &worst, NULL), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_lm_check_jacobian(&c.p, NULL, &e, &worst, NULL), WG_ERR_INVALID_ARG);
}

/* ---- steps that cannot be evaluated, singular problems ----------------- */

/* r = x^2 - 4; fails (returns 1) for x > 2.5, or gives NaN there when
 * user is non-NULL. From 0.5 the Gauss-Newton step lands at 4.25. */
static int domain_eval(const double *x, double *r, double *J, void *user) {
  if (x[0] > 2.5) {
    if (!user) return 1;
    r[0] = sqrt(-1.0 - x[0]);
    if (J) J[0] = 0;
    return 0;
  }
  r[0] = x[0] * x[0] - 4;
  if (J) J[0] = 2 * x[0];
  return 0;
}

static void test_nonfinite_steps(void) {
  static const int v[1] = {0};
  int nan_mode;
  for (nan_mode = 0; nan_mode < 2; nan_mode++) {
    wg_lm_block b;
    wg_lm_problem p;
    wg_lm_options o;
    wg_lm_report rep;
    double x = 0.5;
    wgt_lm_block(&b, 1, 1, v, domain_eval, nan_mode ? &x : NULL, 1);
    problem_init(&p, 1, 1, &b);
    memset(&o, 0, sizeof o);
    o.initial_lambda = 1e-9; /* make the first step the full GN step */
    CHECK_STATUS(wg_lm_solve(&p, &x, &o, &rep, NULL), WG_OK);
    CHECK_NEAR(x, 2.0, 1e-9);
    CHECK(rep.accepted_iterations < rep.iterations); /* some were rejected */
    CHECK(rep.final_cost < 1e-18);
  }
}

/* r = 1 + sin(x) - 1.5 (root asin(0.5)), no Jacobian: near x = 0 the
 * residual's O(1) part swamps a step relative to a tiny x. */
static int offset_sin_eval(const double *x, double *r, double *J, void *u) {
  (void)u;
  (void)J;
  r[0] = 1.0 + sin(x[0]) - 1.5;
  return 0;
}

/* fd_typical (Dennis & Schnabel's typx): from x = 1e-20 the relative step
 * 6e-26 leaves 1 + sin(x) unchanged, so the FD Jacobian is 0 and the
 * solve cannot move; with fd_typical = 1 the step is 6e-6 and it
 * converges. Bad values are rejected. */
static void test_fd_typical(void) {
  static const int v[1] = {0};
  wg_lm_block b;
  wg_lm_problem p;
  wg_lm_options o;
  wg_lm_report rep;
  double x = 1e-20;
  wgt_lm_block(&b, 1, 1, v, offset_sin_eval, NULL, 0);
  problem_init(&p, 1, 1, &b);
  memset(&o, 0, sizeof o);
  CHECK_STATUS(wg_lm_solve(&p, &x, &o, &rep, NULL), WG_OK);
  CHECKF(fabs(x - asin(0.5)) > 0.1, "relative step: x %g", x);
  x = 1e-20;
  o.fd_typical = 1.0;
  CHECK_STATUS(wg_lm_solve(&p, &x, &o, &rep, NULL), WG_OK);
  CHECKF(fabs(x - asin(0.5)) < 1e-9, "fd_typical 1: x %.17g", x);
  o.fd_typical = -1.0;
  CHECK_STATUS(wg_lm_solve(&p, &x, &o, &rep, NULL), WG_ERR_INVALID_ARG);
  o.fd_typical = strtod("nan", NULL);
  CHECK_STATUS(wg_lm_solve(&p, &x, &o, &rep, NULL), WG_ERR_INVALID_ARG);
  o.fd_typical = strtod("inf", NULL);
  CHECK_STATUS(wg_lm_solve(&p, &x, &o, &rep, NULL), WG_ERR_INVALID_ARG);
}

static int sum_eval(const double *x, double *r, double *J, void *u) {
  (void)u;
  r[0] = x[0] + x[1] - 1;
  if (J) J[0] = J[1] = 1;
  return 0;
}
static int progress_count_posdef(const wg_lm_iteration *it, void *user) {
  int *c = (int *)user;
  if (it->step_norm == 0) c[0]++;
  c[1]++;
  return 0;
}

static void test_singular(void) {
  /* rank-deficient: one residual, two unknowns, and a third variable no
   * block reads. LM still converges (damping regularises), x finite. */
  static const int v[2] = {0, 1};
  wg_lm_block b;
  wg_lm_problem p;
  wg_lm_options o;
  wg_lm_report rep;
  double x[3] = {3, 4, 7};
  int counts[2] = {0, 0};
  wgt_lm_block(&b, 1, 2, v, sum_eval, NULL, 1);
  problem_init(&p, 3, 1, &b);
  memset(&o, 0, sizeof o);
  CHECK_STATUS(wg_lm_solve(&p, x, &o, &rep, NULL), WG_OK);
  CHECK_NEAR(x[0] + x[1], 1.0, 1e-10);
  CHECK_NEAR(x[0] - x[1], -1.0, 1e-9); /* damped steps keep x0 - x1 */
  CHECK(x[2] == 7);
  CHECK(rep.final_cost < 1e-20);
  /* with no damping at all the singular matrix is not positive definite:
   * the solver raises lambda and goes on (not an error) */
  x[0] = 3;
  x[1] = 4;
  o.initial_lambda = 1e-300;
  o.min_diagonal = 1e-300;
  o.progress = progress_count_posdef;
  o.progress_user = counts;
  CHECK_STATUS(wg_lm_solve(&p, x, &o, &rep, NULL), WG_OK);
  CHECK(counts[0] >= 1);
  CHECK(counts[1] == rep.iterations);
  CHECK_NEAR(x[0] + x[1], 1.0, 1e-10);
  CHECK(x[0] - x[0] == 0 && x[1] - x[1] == 0);
}

/* ---- stopping rules and the callback ------------------------------------ */

static int stop_at_3(const wg_lm_iteration *it, void *user) {
  int *seen = (int *)user;
  CHECK(it->iteration == *seen + 1);
  CHECK(it->cost >= 0 && it->lambda > 0 && it->seconds >= 0);
  *seen = it->iteration;
  return it->iteration == 3;
}

typedef struct trace_costs {
  double cost[600];
  int n;
} trace_costs;
static int record_cost(const wg_lm_iteration *it, void *user) {
  trace_costs *t = (trace_costs *)user;
  if (t->n < 600) t->cost[t->n++] = it->cost;
  return 0;
}

static void test_stopping(void) {
  static const int v[2] = {0, 1};
  wg_lm_block b;
  wg_lm_problem p;
  wg_lm_options o;
  wg_lm_report rep;
  double x[2];
  int seen = 0;
  wgt_lm_block(&b, 2, 2, v, mgh_rosenbrock, NULL, 1);
  problem_init(&p, 2, 1, &b);
  memset(&o, 0, sizeof o);
  o.progress = stop_at_3;
  o.progress_user = &seen;
  x[0] = -1.2;
  x[1] = 1;
  CHECK_STATUS(wg_lm_solve(&p, x, &o, &rep, NULL), WG_OK);
  CHECK(rep.stop == WG_LM_STOP_CALLBACK);
  CHECK(rep.iterations == 3 && seen == 3);
  memset(&o, 0, sizeof o);
  o.max_iterations = 2;
  x[0] = -1.2;
  x[1] = 1;
  CHECK_STATUS(wg_lm_solve(&p, x, &o, &rep, NULL), WG_OK);
  CHECK(rep.stop == WG_LM_STOP_MAX_ITERATIONS && rep.iterations == 2);
  CHECK_NEAR(rep.initial_cost, 0.5 * (4.4 * 4.4 * 0 + 24.2), 1e-12);
  memset(&o, 0, sizeof o);
  x[0] = -1.2;
  x[1] = 1;
  CHECK_STATUS(wg_lm_solve(&p, x, &o, &rep, NULL), WG_OK);
  CHECK(rep.stop == WG_LM_STOP_GRADIENT || rep.stop == WG_LM_STOP_STEP ||
        rep.stop == WG_LM_STOP_COST);
  CHECK_NEAR(x[0], 1, 1e-5);
  /* already at the minimum: stops on the gradient before any step */
  x[0] = 1;
  x[1] = 1;
  CHECK_STATUS(wg_lm_solve(&p, x, &o, &rep, NULL), WG_OK);
  CHECK(rep.stop == WG_LM_STOP_GRADIENT && rep.iterations == 0);
  /* everything fixed: nothing to do */
  {
    unsigned char fx[2] = {1, 1};
    p.fixed = fx;
    x[0] = -1.2;
    x[1] = 1;
    CHECK_STATUS(wg_lm_solve(&p, x, &o, &rep, NULL), WG_OK);
    CHECK(rep.iterations == 0 && rep.num_unknowns == 0);
    CHECK(x[0] == -1.2 && x[1] == 1);
    CHECK_NEAR(rep.final_cost, 12.1, 1e-12);
  }
  /* a negative step_tol switches the step test off (it used to fire
     whenever |h| <= 1 - |x|: Rosenbrock stopped at |x| = 0.27); with every
     test off only the iteration cap or the damping limit ends the run */
  p.fixed = NULL;
  memset(&o, 0, sizeof o);
  o.step_tol = -1;
  o.max_iterations = 500;
  x[0] = -1.2;
  x[1] = 1;
  CHECK_STATUS(wg_lm_solve(&p, x, &o, &rep, NULL), WG_OK);
  CHECKF(rep.stop != WG_LM_STOP_STEP && fabs(x[0] - 1) < 1e-8 &&
             fabs(x[1] - 1) < 1e-8,
         "step_tol -1: stop %s at x = %g %g", wg_lm_stop_string(rep.stop),
         x[0], x[1]);
  o.gradient_tol = o.cost_tol = -1;
  o.max_iterations = 60;
  x[0] = -1.2;
  x[1] = 1;
  CHECK_STATUS(wg_lm_solve(&p, x, &o, &rep, NULL), WG_OK);
  CHECKF(rep.stop == WG_LM_STOP_MAX_ITERATIONS ||
             rep.stop == WG_LM_STOP_LAMBDA,
         "all tests off: stop %s", wg_lm_stop_string(rep.stop));
  CHECK(strcmp(wg_lm_stop_string(WG_LM_STOP_MAX_ITERATIONS),
               "max_iterations") == 0 &&
        strcmp(wg_lm_stop_string(WG_LM_STOP_GRADIENT), "gradient") == 0 &&
        strcmp(wg_lm_stop_string((wg_lm_stop)99), "unknown") == 0);
  CHECK(wg_lm_stop_converged(WG_LM_STOP_COST) &&
        !wg_lm_stop_converged(WG_LM_STOP_MAX_ITERATIONS) &&
        !wg_lm_stop_converged(WG_LM_STOP_LAMBDA));
  /* the resolved defaults, as documented */
  {
    wg_lm_options d, in;
    CHECK_STATUS(wg_lm_resolve_options(NULL, &d, NULL), WG_OK);
    CHECK(d.max_iterations == 100 && d.gradient_tol == 1e-10 &&
          d.step_tol == 1e-12 && d.cost_tol == 1e-12 &&
          d.initial_lambda == 1e-3 && d.damping == WG_LM_DAMPING_NIELSEN &&
          d.scaling == WG_LM_SCALING_IDENTITY &&
          d.geodesic == WG_LM_GEODESIC_OFF && d.accept_ratio == 1e-4 &&
          d.allocator.alloc != NULL && d.allocator.free != NULL);
    memset(&in, 0, sizeof in);
    in.step_tol = -1;
    in.max_iterations = 7;
    CHECK_STATUS(wg_lm_resolve_options(&in, &d, NULL), WG_OK);
    CHECK(d.step_tol == -1 && d.max_iterations == 7 && d.cost_tol == 1e-12);
    /* a resolved copy resolves to itself (accept_ratio < 0, any
       decrease, used to resolve to 0 and then to 1e-4) */
    {
      wg_lm_options d2;
      in.accept_ratio = -0.5;
      in.plateau_window = 4;
      CHECK_STATUS(wg_lm_resolve_options(&in, &d, NULL), WG_OK);
      CHECK_STATUS(wg_lm_resolve_options(&d, &d2, NULL), WG_OK);
      CHECK(d.accept_ratio < 0 && memcmp(&d, &d2, sizeof d) == 0);
      in.accept_ratio = 0;
      in.plateau_window = 0;
    }
    /* portable_kernels: off by default, any nonzero flag resolves to 1 */
    {
      wg_lm_options d2;
      CHECK_STATUS(wg_lm_resolve_options(NULL, &d2, NULL), WG_OK);
      CHECK(d2.portable_kernels == 0);
      in.portable_kernels = 7;
      CHECK_STATUS(wg_lm_resolve_options(&in, &d2, NULL), WG_OK);
      CHECK(d2.portable_kernels == 1);
      in.portable_kernels = 0;
    }
    in.max_iterations = -1;
    CHECK_STATUS(wg_lm_resolve_options(&in, &d, NULL), WG_ERR_INVALID_ARG);
    CHECK_STATUS(wg_lm_resolve_options(NULL, NULL, NULL), WG_ERR_INVALID_ARG);
  }
  /* the plateau test: the run stops (as the cost test) at the first trial
     step k > W whose cost is within tol of the cost W steps before, as
     recomputed here from the costs the progress callback saw */
  {
    wg_lm_options d, in;
    trace_costs tc;
    int k, first = 0;
    memset(&in, 0, sizeof in);
    in.plateau_window = 5;
    CHECK_STATUS(wg_lm_resolve_options(&in, &d, NULL), WG_OK);
    CHECK(d.plateau_window == 5 && d.plateau_tol == 3e-3);
    CHECK_STATUS(wg_lm_resolve_options(NULL, &d, NULL), WG_OK);
    CHECK(d.plateau_window == 0 && d.plateau_tol == 0);
    in.plateau_window = -1;
    CHECK_STATUS(wg_lm_resolve_options(&in, &d, NULL), WG_ERR_INVALID_ARG);
    in.plateau_window = 65;
    CHECK_STATUS(wg_lm_resolve_options(&in, &d, NULL), WG_ERR_INVALID_ARG);
    in.plateau_window = 2;
    in.plateau_tol = -1e-3;
    CHECK_STATUS(wg_lm_resolve_options(&in, &d, NULL), WG_ERR_INVALID_ARG);
    in.plateau_tol = strtod("nan", NULL);
    CHECK_STATUS(wg_lm_resolve_options(&in, &d, NULL), WG_ERR_INVALID_ARG);
    /* Rosenbrock's valley from x0 falls by less than half over 3 steps
       somewhere along the way; the cost and gradient tests would go on */
    memset(&o, 0, sizeof o);
    memset(&tc, 0, sizeof tc);
    o.progress = record_cost;
    o.progress_user = &tc;
    o.plateau_window = 3;
    o.plateau_tol = 0.5;
    x[0] = -1.2;
    x[1] = 1;
    CHECK_STATUS(wg_lm_solve(&p, x, &o, &rep, NULL), WG_OK);
    for (k = 4; k <= tc.n && !first; k++)
      if (tc.cost[k - 4] - tc.cost[k - 1] <= 0.5 * tc.cost[k - 4]) first = k;
    CHECKF(first > 0 && rep.stop == WG_LM_STOP_COST &&
               rep.iterations == first && tc.n == first,
           "plateau: stop %s after %d steps, expected at %d",
           wg_lm_stop_string(rep.stop), rep.iterations, first);
    CHECKF(fabs(x[0] - 1) > 1e-3, "plateau: stopped at x = %g %g", x[0],
           x[1]);
  }
  /* the step strategies all reach the minimum of Rosenbrock */
  {
    int g, d;
    p.fixed = NULL;
    for (g = 1; g <= 2; g++)
      for (d = 1; d <= 2; d++) {
        memset(&o, 0, sizeof o);
        o.geodesic = (wg_lm_geodesic)g;
        o.damping = (wg_lm_damping)d;
        o.backtrack = 2;
        o.extrapolate = 2;
        o.max_iterations = 500;
        x[0] = -1.2;
        x[1] = 1;
        CHECK_STATUS(wg_lm_solve(&p, x, &o, &rep, NULL), WG_OK);
        CHECKF(fabs(x[0] - 1) < 1e-5 && fabs(x[1] - 1) < 1e-5,
               "geodesic %d damping %d: x = %g %g", g, d, x[0], x[1]);
      }
  }
}

/* Anderson acceleration (options.anderson): out-of-range depths are
 * rejected; from the MGH starts of test_mgh every instance still reaches
 * its certified minimum with depth 3, the cost never rises (a mixed point
 * is taken only when lower, up to the LM's own steps within rounding),
 * and on the large-residual Jennrich-Sampson and Brown-Dennis instances
 * mixed points are taken (measured: 1 and 13; Brown-Dennis then needs 78
 * iterations instead of 98); a solver run twice from the same start
 * gives the same bits (the history is per run). */
static void test_anderson(void) {
  static const int vars[4] = {0, 1, 2, 3};
  wg_lm_options in, d;
  size_t k;
  memset(&in, 0, sizeof in);
  CHECK_STATUS(wg_lm_resolve_options(&in, &d, NULL), WG_OK);
  CHECK(d.anderson == 0);
  in.anderson = 8;
  CHECK_STATUS(wg_lm_resolve_options(&in, &d, NULL), WG_OK);
  CHECK(d.anderson == 8);
  in.anderson = 9;
  CHECK_STATUS(wg_lm_resolve_options(&in, &d, NULL), WG_ERR_INVALID_ARG);
  in.anderson = -1;
  CHECK_STATUS(wg_lm_resolve_options(&in, &d, NULL), WG_ERR_INVALID_ARG);
  for (k = 0; k < sizeof mgh_problems / sizeof mgh_problems[0]; k++) {
    const mgh *t = &mgh_problems[k];
    wg_lm_block blk;
    wg_lm_problem p;
    wg_lm_options o;
    wg_lm_report rep, rep2;
    wg_lm_solver *s = NULL;
    trace_costs tc;
    double x[4], y[4];
    int i, rises = 0, large = t->fmin > 100;
    wgt_lm_block(&blk, t->m, t->n, vars, t->f, NULL, 1);
    problem_init(&p, t->n, 1, &blk);
    tight_options(&o);
    o.anderson = 3;
    memset(&tc, 0, sizeof tc);
    o.progress = record_cost;
    o.progress_user = &tc;
    memcpy(x, t->start, sizeof x);
    CHECK_STATUS(wg_lm_solver_create(&p, &o, &s, NULL), WG_OK);
    if (!s) continue;
    CHECK_STATUS(wg_lm_solver_run(s, x, &rep, NULL), WG_OK);
    for (i = 1; i < tc.n; i++) /* the LM takes steps within rounding of the cost */
      rises += tc.cost[i] > tc.cost[i - 1] * (1 + 1e-12);
    printf("mgh %-20s anderson 3: f = %.6g after %d iterations (%d mixed "
           "points taken)\n", t->name, 2 * rep.final_cost, rep.iterations,
           rep.anderson_accepted);
    CHECKF(mgh_reached(t, 2 * rep.final_cost) && rises == 0 &&
               (!large || rep.anderson_accepted > 0),
           "MGH %s with anderson 3: f = %.10g (expected %g), %d rises, %d "
           "mixed points", t->name, 2 * rep.final_cost, t->fmin, rises,
           rep.anderson_accepted);
    memcpy(y, t->start, sizeof y);
    tc.n = 0;
    CHECK_STATUS(wg_lm_solver_run(s, y, &rep2, NULL), WG_OK);
    CHECKF(!memcmp(x, y, sizeof x) && rep2.iterations == rep.iterations &&
               rep2.anderson_accepted == rep.anderson_accepted,
           "MGH %s with anderson 3, run again: %d against %d iterations",
           t->name, rep2.iterations, rep.iterations);
    wg_lm_solver_free(s);
  }
}

/* ---- bad arguments --------------------------------------------------------- */

static int fail_eval(const double *x, double *r, double *J, void *u) {
  (void)x;
  (void)r;
  (void)J;
  (void)u;
  return 1;
}
static int nan_eval(const double *x, double *r, double *J, void *u) {
  (void)u;
  r[0] = x[0] * (0.0 * HUGE_VAL);
  if (J) J[0] = 1;
  return 0;
}

static void test_bad_arguments(void) {
  static const int v[2] = {0, 1}, vbad[2] = {0, 2}, vneg[1] = {-1},
                   vdup[2] = {1, 1};
  wg_lm_block b, b2;
  wg_lm_problem p;
  wg_lm_options o;
  wg_lm_report rep;
  wg_lm_solver *s = NULL;
  wg_error err;
  double x[2] = {-1.2, 1}, x0[2];
  wgt_lm_block(&b, 2, 2, v, mgh_rosenbrock, NULL, 1);
  problem_init(&p, 2, 1, &b);
  CHECK_STATUS(wg_lm_solve(NULL, x, NULL, NULL, &err), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_lm_solve(&p, NULL, NULL, NULL, &err), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_lm_solver_create(&p, NULL, NULL, &err), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_lm_solver_run(NULL, x, NULL, &err), WG_ERR_INVALID_ARG);
  /* negative counts */
  p.num_vars = -1;
  CHECK_STATUS(wg_lm_solve(&p, x, NULL, NULL, &err), WG_ERR_INVALID_ARG);
  p.num_vars = 2;
  p.num_blocks = -1;
  CHECK_STATUS(wg_lm_solve(&p, x, NULL, NULL, &err), WG_ERR_INVALID_ARG);
  p.num_blocks = 1;
  p.blocks = NULL;
  CHECK_STATUS(wg_lm_solve(&p, x, NULL, NULL, &err), WG_ERR_INVALID_ARG);
  p.blocks = &b;
  b.num_residuals = -2;
  CHECK_STATUS(wg_lm_solve(&p, x, NULL, NULL, &err), WG_ERR_INVALID_ARG);
  CHECK(err.index == 0);
  b.num_residuals = 2;
  b.num_vars = -1;
  CHECK_STATUS(wg_lm_solve(&p, x, NULL, NULL, &err), WG_ERR_INVALID_ARG);
  b.num_vars = 2;
  b.eval = NULL;
  CHECK_STATUS(wg_lm_solve(&p, x, NULL, NULL, &err), WG_ERR_INVALID_ARG);
  b.eval = mgh_rosenbrock;
  b.vars = NULL;
  CHECK_STATUS(wg_lm_solve(&p, x, NULL, NULL, &err), WG_ERR_INVALID_ARG);
  /* variable index out of range (block 1), negative, repeated */
  b.vars = v;
  wgt_lm_block(&b2, 2, 2, vbad, mgh_rosenbrock, NULL, 1);
  {
    wg_lm_block two[2];
    two[0] = b;
    two[1] = b2;
    p.blocks = two;
    p.num_blocks = 2;
    CHECK_STATUS(wg_lm_solve(&p, x, NULL, NULL, &err), WG_ERR_INDEX_RANGE);
    CHECK(err.index == 1);
    two[1].vars = vneg;
    two[1].num_vars = 1;
    CHECK_STATUS(wg_lm_solve(&p, x, NULL, NULL, &err), WG_ERR_INDEX_RANGE);
    two[1].vars = vdup;
    two[1].num_vars = 2;
    CHECK_STATUS(wg_lm_solve(&p, x, NULL, NULL, &err), WG_ERR_INVALID_ARG);
    CHECK(err.index == 1);
    two[1].vars = vbad;
    CHECK_STATUS(wg_lm_check_jacobian(&p, x, x0, &b2.num_vars, &err),
                 WG_ERR_INDEX_RANGE);
    CHECK(err.index == 1);
  }
  p.blocks = &b;
  p.num_blocks = 1;
  /* bad options */
  memset(&o, 0, sizeof o);
  o.max_iterations = -1;
  CHECK_STATUS(wg_lm_solve(&p, x, &o, NULL, &err), WG_ERR_INVALID_ARG);
  memset(&o, 0, sizeof o);
  o.gradient_tol = 0.0 * HUGE_VAL;
  CHECK_STATUS(wg_lm_solve(&p, x, &o, NULL, &err), WG_ERR_INVALID_ARG);
  memset(&o, 0, sizeof o);
  o.initial_lambda = -1;
  CHECK_STATUS(wg_lm_solve(&p, x, &o, NULL, &err), WG_ERR_INVALID_ARG);
  memset(&o, 0, sizeof o);
  o.geodesic = (wg_lm_geodesic)7;
  CHECK_STATUS(wg_lm_solve(&p, x, &o, NULL, &err), WG_ERR_INVALID_ARG);
  memset(&o, 0, sizeof o);
  o.backtrack = -1;
  CHECK_STATUS(wg_lm_solve(&p, x, &o, NULL, &err), WG_ERR_INVALID_ARG);
  memset(&o, 0, sizeof o);
  o.allocator.alloc = wgt_count_alloc; /* partly filled */
  CHECK_STATUS(wg_lm_solve(&p, x, &o, NULL, &err), WG_ERR_INVALID_ARG);
  /* non-finite start: invalid argument, x unchanged */
  x[0] = 0.0 * HUGE_VAL;
  x[1] = 1;
  memcpy(x0, x, sizeof x);
  CHECK_STATUS(wg_lm_solve(&p, x, NULL, &rep, &err), WG_ERR_INVALID_ARG);
  CHECK(x[1] == 1 && x[0] != x[0]);
  x[0] = HUGE_VAL;
  CHECK_STATUS(wg_lm_solve(&p, x, NULL, &rep, &err), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_lm_solver_create(&p, NULL, &s, &err), WG_OK);
  CHECK_STATUS(wg_lm_solver_run(s, x, &rep, &err), WG_ERR_INVALID_ARG);
  wg_lm_solver_free(s);
  /* residuals that cannot be evaluated at the start: WG_ERR_NONFINITE with
   * the block */
  x[0] = 1;
  x[1] = 2;
  b.eval = fail_eval;
  CHECK_STATUS(wg_lm_solve(&p, x, NULL, &rep, &err), WG_ERR_NONFINITE);
  CHECK(err.index == 0);
  CHECK(x[0] == 1 && x[1] == 2);
  b.eval = nan_eval;
  b.num_residuals = 1;
  b.num_vars = 1;
  CHECK_STATUS(wg_lm_solve(&p, x, NULL, &rep, &err), WG_ERR_NONFINITE);
  b.has_jacobian = 0;
  CHECK_STATUS(wg_lm_solve(&p, x, NULL, &rep, &err), WG_ERR_NONFINITE);
  CHECK(x[0] == 1 && x[1] == 2);
  CHECK_STATUS(wg_lm_check_jacobian(&p, x, x0, &b2.num_vars, &err), WG_OK);
  b.has_jacobian = 1;
  CHECK_STATUS(wg_lm_check_jacobian(&p, x, x0, &b2.num_vars, &err),
               WG_ERR_NONFINITE);
  /* no blocks: nothing to minimise, cost 0 */
  p.num_blocks = 0;
  CHECK_STATUS(wg_lm_solve(&p, x, NULL, &rep, &err), WG_OK);
  CHECK(rep.final_cost == 0 && rep.iterations == 0);
}

/* ---- out of memory at every allocation --------------------------------- */

static void test_out_of_memory(void) {
  chain c;
  long k;
  int done = 0;
  chain_init(&c);
  for (k = 1; k < 1000 && !done; k++) {
    wgt_counting cnt;
    wg_lm_options o;
    wg_lm_report rep;
    wg_error err;
    double x[18];
    wg_status st;
    chain_start(x);
    memset(&o, 0, sizeof o);
    o.anderson = 2; /* its history allocated too */
    o.allocator = wgt_counting_allocator(&cnt, k);
    st = wg_lm_solve(&c.p, x, &o, &rep, &err);
    if (st == WG_OK) {
      done = 1;
      CHECK(cnt.failures == 0);
      CHECK(rep.final_cost < 1e-20);
    } else {
      CHECKF(st == WG_ERR_NOMEM, "allocation %ld: status %d", k, (int)st);
      CHECKF(err.status == WG_ERR_NOMEM, "allocation %ld: err.status", k);
    }
    CHECKF(cnt.live == 0, "allocation %ld: %ld blocks leaked", k, cnt.live);
  }
  CHECK(done);
  CHECKF(k > 10, "only %ld allocations", k);
}

int main(void) {
  test_linear_vs_dense();
  test_nonlinear_vs_dense();
  test_mgh();
  test_solver_reuse();
  test_check_jacobian();
  test_nonfinite_steps();
  test_fd_typical();
  test_singular();
  test_stopping();
  test_anderson();
  test_bad_arguments();
  test_out_of_memory();
  return wgt_summary();
}
