/* Tests of the lm section's conjugate-gradient steps (WG_LM_LINEAR_PCG)
 * and of the paneling joint fit on them:
 * - a linear least-squares problem of groups coupled in a chain and to a
 *   few global variables (more than one preconditioner block): the LM on
 *   CG steps reaches the minimiser of the normal equations, solved dense
 *   here, with tight and with default CG tolerances;
 * - a separable problem whose normal matrix is block diagonal in groups
 *   of 3: the block-Jacobi preconditioner is its exact inverse when the
 *   blocks are the groups, so one CG iteration per step gives the
 *   Cholesky path (same iterates to rounding); any other partition does
 *   not;
 * - a nonlinear chain: the same minimiser as the Cholesky steps;
 * - options resolved and rejected, allocation failure at every call;
 * - the joint fit of wg_panel_solve on CG steps: a Table-1 row and cost
 *   close to the exact steps' on a small mesh, and the automatic choice
 *   below WG_PANEL_PCG_PANELS the exact steps, bit for bit. */
#include "wgtest.h"

/* The minimiser of a linear problem from its normal equations, dense. */
static int linear_minimiser(const wg_lm_problem *p, double *x) {
  int n = p->num_vars, b, i, j, k;
  double *A = (double *)calloc((size_t)(n * n), sizeof(double));
  int ok;
  if (!A) return 0;
  for (j = 0; j < n; j++) x[j] = 0;
  for (b = 0; b < p->num_blocks; b++) {
    const wgt_linblock *L = (const wgt_linblock *)p->blocks[b].user;
    const int *v = p->blocks[b].vars;
    for (i = 0; i < L->nres; i++)
      for (j = 0; j < L->nvars; j++) {
        x[v[j]] += L->M[i * L->nvars + j] * L->c[i];
        for (k = 0; k < L->nvars; k++)
          A[v[j] * n + v[k]] += L->M[i * L->nvars + j] * L->M[i * L->nvars + k];
      }
  }
  ok = wgt_spd_solve(A, x, n);
  free(A);
  return ok;
}

static double max_diff(const double *a, const double *b, int n) {
  double m = 0;
  int k;
  for (k = 0; k < n; k++)
    if (fabs(a[k] - b[k]) > m) m = fabs(a[k] - b[k]);
  return m;
}

/* G groups of 3 variables and 4 global ones (after them): per group an
 * anchor on its 3 and the globals (3 residuals, 7 variables), per pair
 * of neighbouring groups a coupling (3 residuals, 6 variables). */
enum { CG_G = 12, CG_NV = 3 * CG_G + 4, CG_NB = 2 * CG_G - 1 };
typedef struct chainp {
  int vars[CG_NB][10];
  wgt_linblock L[CG_NB];
  wg_lm_block blocks[CG_NB];
  wg_lm_problem p;
} chainp;

static void chainp_init(chainp *c, unsigned seed) {
  wg_rng rng;
  int g, k, b = 0;
  wg_rng_seed(&rng, seed);
  for (g = 0; g < CG_G; g++, b++) {
    for (k = 0; k < 3; k++) c->vars[b][k] = 3 * g + k;
    for (k = 0; k < 4; k++) c->vars[b][3 + k] = 3 * CG_G + k;
    c->L[b].nres = 3;
    c->L[b].nvars = 7;
    for (k = 0; k < 21; k++) c->L[b].M[k] = wg_rng_normal(&rng);
    for (k = 0; k < 3; k++) c->L[b].c[k] = wg_rng_normal(&rng);
  }
  for (g = 0; g + 1 < CG_G; g++, b++) {
    for (k = 0; k < 6; k++) c->vars[b][k] = 3 * g + k;
    c->L[b].nres = 3;
    c->L[b].nvars = 6;
    for (k = 0; k < 18; k++) c->L[b].M[k] = 2 * wg_rng_normal(&rng);
    for (k = 0; k < 3; k++) c->L[b].c[k] = wg_rng_normal(&rng);
  }
  for (b = 0; b < CG_NB; b++) {
    wgt_lm_block(&c->blocks[b], c->L[b].nres, c->L[b].nvars, c->vars[b],
                 wgt_linblock_eval, &c->L[b], 1);
  }
  memset(&c->p, 0, sizeof c->p);
  c->p.num_vars = CG_NV;
  c->p.num_blocks = CG_NB;
  c->p.blocks = c->blocks;
}

static void pcg_options(wg_lm_options *o, double tol) {
  memset(o, 0, sizeof *o);
  o->linear_solver = WG_LM_LINEAR_PCG;
  o->pcg_tol = tol;
  o->max_iterations = 2000;
  o->gradient_tol = -1;
  o->cost_tol = -1;
  o->step_tol = 1e-15;
}

static void test_linear_vs_dense(void) {
  static chainp c;
  double x[CG_NV], xd[CG_NV], d;
  wg_lm_options o;
  wg_lm_report rep;
  int k, t;
  static const double tols[2] = {1e-12, 0}; /* tight, and the default */
  chainp_init(&c, 11);
  CHECK(linear_minimiser(&c.p, xd));
  for (t = 0; t < 2; t++) {
    for (k = 0; k < CG_NV; k++) x[k] = 0.3 * (k % 5) - 0.5;
    pcg_options(&o, tols[t]);
    CHECK_STATUS(wg_lm_solve(&c.p, x, &o, &rep, NULL), WG_OK);
    d = max_diff(x, xd, CG_NV);
    CHECKF(d < 1e-9, "pcg_tol %g: max |x - x_dense| = %g (%d iterations, "
           "%ld CG)", tols[t], d, rep.iterations, rep.pcg_iterations);
    CHECK(rep.factor_nnz == 0);
    CHECKF(rep.pcg_iterations >= rep.accepted_iterations,
           "pcg_tol %g: %ld CG iterations for %d steps", tols[t],
           rep.pcg_iterations, rep.accepted_iterations);
    /* CG ends in at most n iterations in exact arithmetic; 1.25 n for
       rounding (measured: 36 per step of 40 unknowns at 1e-12) */
    CHECKF(rep.pcg_iterations <= (long)(1.25 * CG_NV) * rep.iterations,
           "pcg_tol %g: %ld CG iterations in %d steps of %d unknowns",
           tols[t], rep.pcg_iterations, rep.iterations, CG_NV);
    printf("info: CG steps, pcg_tol %g: %d LM iterations, %ld CG, |x - "
           "x_dense| %.2g\n", tols[t], rep.iterations, rep.pcg_iterations, d);
  }
  /* the exact steps' own count: no CG */
  for (k = 0; k < CG_NV; k++) x[k] = 0.3 * (k % 5) - 0.5;
  pcg_options(&o, 0);
  o.linear_solver = WG_LM_LINEAR_CHOLESKY;
  CHECK_STATUS(wg_lm_solve(&c.p, x, &o, &rep, NULL), WG_OK);
  CHECK(rep.pcg_iterations == 0 && rep.factor_nnz > 0);
}

/* Separable: per group of 3 one block of 3 residuals on its 3 variables;
 * J^T J + lambda D is block diagonal in the groups. */
static void test_blocks_exact(void) {
  enum { G = 9, NV = 3 * G };
  static int vars[G][3];
  static wgt_linblock L[G];
  wg_lm_block blocks[G];
  wg_lm_problem p;
  wg_lm_options o;
  wg_lm_report rc, rp;
  double xc[NV], xp[NV], d;
  wg_rng rng;
  int g, k;
  wg_rng_seed(&rng, 5);
  for (g = 0; g < G; g++) {
    for (k = 0; k < 3; k++) vars[g][k] = 3 * g + k;
    L[g].nres = 3;
    L[g].nvars = 3;
    for (k = 0; k < 9; k++) L[g].M[k] = wg_rng_normal(&rng) + (k % 4 == 0 ? 2 : 0);
    for (k = 0; k < 3; k++) L[g].c[k] = wg_rng_normal(&rng);
    wgt_lm_block(&blocks[g], 3, 3, vars[g], wgt_linblock_eval, &L[g], 1);
  }
  memset(&p, 0, sizeof p);
  p.num_vars = NV;
  p.num_blocks = G;
  p.blocks = blocks;
  for (k = 0; k < NV; k++) xc[k] = xp[k] = 1.0 - 0.1 * k;
  memset(&o, 0, sizeof o);
  o.max_iterations = 3; /* damped steps: the path, not only the end */
  o.initial_lambda = 0.5;
  CHECK_STATUS(wg_lm_solve(&p, xc, &o, &rc, NULL), WG_OK);
  o.linear_solver = WG_LM_LINEAR_PCG;
  o.pcg_tol = -1;            /* the residual test off: */
  o.pcg_max_iterations = 1;  /* exactly one CG iteration per step */
  CHECK_STATUS(wg_lm_solve(&p, xp, &o, &rp, NULL), WG_OK);
  d = max_diff(xc, xp, NV);
  CHECKF(d < 1e-12, "one CG iteration on the exact preconditioner: max "
         "|x_pcg - x_cholesky| = %g after 3 steps", d);
  CHECK(rp.iterations == 3 && rp.pcg_iterations == 3);
  CHECK_NEAR(rp.final_cost, rc.final_cost, 1e-12 * rc.final_cost);
  /* the residual test off: every solve runs its pcg_max_iterations
     (4 < the 27 unknowns; the residual is not yet exactly 0) */
  o.pcg_max_iterations = 4;
  for (k = 0; k < NV; k++) xp[k] = 1.0 - 0.1 * k;
  CHECK_STATUS(wg_lm_solve(&p, xp, &o, &rp, NULL), WG_OK);
  CHECKF(rp.pcg_iterations == 4L * rp.iterations,
         "pcg_tol -1: %ld CG iterations in %d steps of at most 4",
         rp.pcg_iterations, rp.iterations);
}

/* A nonlinear chain of 2-D points: springs between neighbours whose rest
 * lengths are those of a known bent chain P, and anchors to P; the
 * minimiser is P (cost 0). Cholesky and CG steps reach it. */
typedef struct spring {
  double rest;
} spring;
static int spring2_eval(const double *x, double *r, double *J, void *user) {
  double dx = x[2] - x[0], dy = x[3] - x[1], l = sqrt(dx * dx + dy * dy);
  r[0] = l - ((const spring *)user)->rest;
  if (J) {
    J[0] = -dx / l;
    J[1] = -dy / l;
    J[2] = dx / l;
    J[3] = dy / l;
  }
  return 0;
}

static void test_nonlinear_chain(void) {
  enum { NP = 40, NV = 2 * NP, NB = NP - 1 + NP };
  static int vars[NB][4];
  static spring sp[NP];
  static wgt_linblock an[NP];
  wg_lm_block blocks[NB];
  wg_lm_problem p;
  wg_lm_options o;
  wg_lm_report rc, rp;
  double P[NV], xc[NV], xp[NV], dc, dp;
  int k, b = 0;
  P[0] = P[1] = 0;
  for (k = 0; k + 1 < NP; k++) {
    double th = 0.6 * sin(0.5 * k);
    sp[k].rest = 1.0 + 0.2 * sin(k);
    P[2 * k + 2] = P[2 * k] + sp[k].rest * cos(th);
    P[2 * k + 3] = P[2 * k + 1] + sp[k].rest * sin(th);
  }
  for (k = 0; k + 1 < NP; k++, b++) {
    int i;
    for (i = 0; i < 4; i++) vars[b][i] = 2 * k + i;
    wgt_lm_block(&blocks[b], 1, 4, vars[b], spring2_eval, &sp[k], 1);
  }
  for (k = 0; k < NP; k++, b++) {
    vars[b][0] = 2 * k;
    vars[b][1] = 2 * k + 1;
    an[k].nres = 2;
    an[k].nvars = 2;
    memset(an[k].M, 0, sizeof an[k].M);
    an[k].M[0] = an[k].M[3] = 0.1;
    an[k].c[0] = 0.1 * P[2 * k];
    an[k].c[1] = 0.1 * P[2 * k + 1];
    wgt_lm_block(&blocks[b], 2, 2, vars[b], wgt_linblock_eval, &an[k], 1);
  }
  memset(&p, 0, sizeof p);
  p.num_vars = NV;
  p.num_blocks = NB;
  p.blocks = blocks;
  for (k = 0; k < NV; k++) xc[k] = xp[k] = P[k] + 0.3 * sin(3.0 * k);
  pcg_options(&o, 0);
  o.linear_solver = WG_LM_LINEAR_CHOLESKY;
  CHECK_STATUS(wg_lm_solve(&p, xc, &o, &rc, NULL), WG_OK);
  pcg_options(&o, 0);
  CHECK_STATUS(wg_lm_solve(&p, xp, &o, &rp, NULL), WG_OK);
  dc = max_diff(xc, P, NV);
  dp = max_diff(xp, P, NV);
  CHECKF(dc < 1e-10 && dp < 1e-10, "nonlinear chain: max |x - P| Cholesky "
         "%g, CG %g", dc, dp);
  CHECK(rp.final_cost < 1e-20);
  CHECK(rp.pcg_iterations > 0 && rp.factor_nnz == 0);
  printf("info: nonlinear chain: Cholesky %d iterations, CG %d (%ld CG), "
         "|x - P| %.2g and %.2g\n", rc.iterations, rp.iterations,
         rp.pcg_iterations, dc, dp);
}

static void test_options(void) {
  static chainp c;
  wg_lm_options o, r;
  double x[CG_NV];
  wg_error err;
  int k, bad;
  CHECK_STATUS(wg_lm_resolve_options(NULL, &r, NULL), WG_OK);
  CHECK(r.linear_solver == WG_LM_LINEAR_CHOLESKY && r.pcg_tol == 0.1 &&
        r.pcg_max_iterations == 1000);
  memset(&o, 0, sizeof o);
  o.pcg_tol = -1;
  CHECK_STATUS(wg_lm_resolve_options(&o, &r, NULL), WG_OK);
  CHECK(r.pcg_tol == -1); /* off, kept */
  chainp_init(&c, 3);
  for (bad = 0; bad < 5; bad++) {
    memset(&o, 0, sizeof o);
    o.linear_solver = WG_LM_LINEAR_PCG;
    if (bad == 0) o.linear_solver = (wg_lm_linear)3;
    if (bad == 1) o.pcg_tol = NAN;
    if (bad == 2) o.pcg_tol = 1.0;
    if (bad == 3) o.pcg_max_iterations = -1;
    if (bad == 4) o.linear_solver = (wg_lm_linear)-1;
    for (k = 0; k < CG_NV; k++) x[k] = 0;
    CHECKF(wg_lm_solve(&c.p, x, &o, NULL, &err) == WG_ERR_INVALID_ARG,
           "bad option %d accepted", bad);
  }
}

static void test_out_of_memory(void) {
  static chainp c;
  long k;
  int done = 0;
  chainp_init(&c, 9);
  for (k = 1; k < 1000 && !done; k++) {
    wgt_counting cnt;
    wg_lm_options o;
    wg_lm_report rep;
    wg_error err;
    double x[CG_NV];
    wg_status st;
    int j;
    for (j = 0; j < CG_NV; j++) x[j] = 0;
    pcg_options(&o, 0);
    o.max_iterations = 20;
    o.allocator = wgt_counting_allocator(&cnt, k);
    st = wg_lm_solve(&c.p, x, &o, &rep, &err);
    if (st == WG_OK) {
      done = 1;
      CHECK(cnt.failures == 0 && rep.pcg_iterations > 0);
    } else {
      CHECKF(st == WG_ERR_NOMEM && err.status == WG_ERR_NOMEM,
             "allocation %ld: status %d", k, (int)st);
    }
    CHECKF(cnt.live == 0, "allocation %ld: %ld blocks leaked", k, cnt.live);
  }
  CHECK(done);
}

/* The joint fit on CG steps: a doubly curved patch of 16 x 12 panels. */
static void dome(double u, double v, void *user, double o[3]) {
  (void)user;
  o[0] = u;
  o[1] = v;
  o[2] = 0.08 * u * u - 0.05 * v * v + 0.02 * u * v + 0.3 * sin(0.4 * u);
}

static void test_panel(void) {
  wg_mesh *m = wgt_grid(dome, NULL, 17, 13, -4, 4, -3, 3, 0, 0);
  wg_panel_options o;
  wg_panel_result *rc = NULL, *rp = NULL, *ra = NULL;
  int k, same = 1;
  if (!m) {
    CHECK(m != NULL);
    return;
  }
  memset(&o, 0, sizeof o);
  o.linear_solver = WG_LM_LINEAR_CHOLESKY;
  CHECK_STATUS(wg_panel_solve(m, &o, &rc, NULL), WG_OK);
  o.linear_solver = WG_LM_LINEAR_PCG;
  CHECK_STATUS(wg_panel_solve(m, &o, &rp, NULL), WG_OK);
  o.linear_solver = WG_LM_LINEAR_DEFAULT; /* 192 panels: exact steps */
  CHECK_STATUS(wg_panel_solve(m, &o, &ra, NULL), WG_OK);
  if (rc && rp && ra) {
    const wg_seam_report *a = &rc->report, *b = &rp->report;
    printf("info: joint fit, 192 panels: Cholesky %d iterations cost %.6g "
           "gap %.4g/%.4g kink %.4g/%.4g; CG %d iterations cost %.6g gap "
           "%.4g/%.4g kink %.4g/%.4g\n", rc->lm_iterations, a->cost,
           a->gap_median, a->gap_max, a->kink_median_deg, a->kink_max_deg,
           rp->lm_iterations, b->cost, b->gap_median, b->gap_max,
           b->kink_median_deg, b->kink_max_deg);
    /* measured: cost 81.1517 against 81.173, largest gap and kink within
       0.2 % */
    CHECKF(b->cost <= 1.01 * a->cost && b->cost >= 0.99 * a->cost,
           "CG joint fit cost %g against %g", b->cost, a->cost);
    CHECKF(b->gap_max <= 1.05 * a->gap_max && b->kink_max_deg <= 1.05 *
           a->kink_max_deg, "CG row gap %g kink %g against %g %g",
           b->gap_max, b->kink_max_deg, a->gap_max, a->kink_max_deg);
    CHECKF(rp->baseline.cost <= 1.01 * rc->baseline.cost,
           "CG baseline cost %g against %g", rp->baseline.cost,
           rc->baseline.cost);
    CHECK(rp->report.cost < rp->initial.cost);
    for (k = 0; k < rc->num_seam_samples; k++)
      if (rc->seam_gap[k] != ra->seam_gap[k] ||
          rc->seam_kink[k] != ra->seam_kink[k])
        same = 0;
    CHECKF(same && rc->lm_iterations == ra->lm_iterations,
           "the automatic choice at 192 panels is not the exact steps");
  }
  o.linear_solver = (wg_lm_linear)7;
  {
    wg_panel_result *bad = NULL;
    CHECK_STATUS(wg_panel_solve(m, &o, &bad, NULL), WG_ERR_INVALID_ARG);
    CHECK(bad == NULL);
  }
  wg_panel_result_free(rc);
  wg_panel_result_free(rp);
  wg_panel_result_free(ra);
  wg_mesh_free(m);
}

int main(void) {
  test_linear_vs_dense();
  test_blocks_exact();
  test_nonlinear_chain();
  test_options();
  test_out_of_memory();
  test_panel();
  return wgt_summary();
}
