/* The Moré-Garbow-Hillstrom least-squares test set (tests/wgt_mgh.h: the
 * 35 problems of MGH 1981 as 46 instances) against the lm section.
 *
 * (a) Every analytic Jacobian against central differences at x0 and
 *     10 x0, two ways: a dense check written here (per entry Richardson-
 *     extrapolated central differences at the step, of 1e-1 .. 1e-8 times
 *     max(|x_j|, 1), with the smallest error estimate; error beyond that
 *     estimate <= 1e-6 relative), and wg_lm_check_jacobian (<= 1e-6, plus
 *     the rounding bound of its fixed-step differences, which only matters
 *     for Chebyquad n >= 7 at 10 x0, residuals 1e11-1e13). A sign flipped
 *     in any one column must be caught by both, and in any one entry by
 *     the dense check unless the entry is below its resolution.
 * (b) Every listed f* (the paper's f = sum r^2 = 2 * the library's cost) at
 *     its reference point (wgt_mgh_reference: closed form, one-dimensional
 *     reduction, digits of a long solve, or far out on the ray for values
 *     approached at infinity) to the published digits, and that the point
 *     is stationary; the local minima that are not in the paper have a
 *     positive definite Hessian there, and the paper's Biggs EXP6 value
 *     5.65565e-3 is a saddle.
 * (c) wg_lm_solve with default options except max_iterations = 1000, from
 *     x0, 10 x0, 100 x0, with analytic and with finite-difference Jacobians;
 *     "reaches f*" as wgt_mgh_reached defines it. The counts are checked
 *     against the bars of the issue: at least 45 / 42 / 38 of 46 from x0 /
 *     10 x0 / 100 x0, for analytic and FD Jacobians alike, each bar a
 *     named case (mgh_analytic_x0 ... mgh_fd_100x0); the ones the current
 *     solver misses are listed in WGT_EXPECTED_FAILURES below.
 *     max_iterations = 1000 (default 100): the library counts trial steps
 *     (one residual evaluation each); MINPACK's lmder, against which these
 *     problems are usually reported, allows 100 (n + 1) evaluations
 *     (300-1300 here), and the slow runs (Meyer from 10 x0) need several
 *     hundred. Every other option is left zero, i.e. the header's
 *     defaults, whatever they are at the time.
 *
 * WG_MGH_VERBOSE=1 prints one line per run (and the figures of (a), (b)).
 * tests/bench/bench_mgh.c prints the table of docs/lm.md. */
#include <float.h>
#include <time.h>

/* No expected failures: every bar is met in every build variant
 * (measured 2026-12-20: analytic 46 / 45 / 38 of 46, FD 46 / 45 / 39-40
 * from x0 / 10 x0 / 100 x0; per run: tests/bench/bench_mgh.c). The six
 * bars are named checks. */
#include "wgtest.h"
#include "wgt_mgh.h"

static int verbose = 0;

#define MAXJ (WGT_MGH_MAXM * WGT_MGH_MAXN)

/* ---- (a) Jacobians ------------------------------------------------------- */

/* The finite-difference reference of a dense check, per entry: central
 * differences D(h), h = 10^-l max(|x_j|, 1), l = 1..8, Richardson's
 * d = (4 D(h/2) - D(h))/3 at the step with the smallest error estimate
 * est = |D(h/2) - D(h)| + 1e3 eps max |r_i| / h (truncation of D(h) plus
 * rounding; 1e3: residuals are differences of larger terms). */
typedef struct fd_ref {
  double d[MAXJ], est[MAXJ];
} fd_ref;

static void fd_reference(const wgt_mgh_instance *p, const double *x,
                         fd_ref *f) {
  double rp[WGT_MGH_MAXM], rm[WGT_MGH_MAXM], rp2[WGT_MGH_MAXM],
      rm2[WGT_MGH_MAXM], xx[WGT_MGH_MAXN];
  int i, j, l, n = p->n, m = p->m;
  for (i = 0; i < m * n; i++) {
    f->est[i] = HUGE_VAL;
    f->d[i] = HUGE_VAL;
  }
  for (j = 0; j < n; j++)
    for (l = 1; l <= 8; l++) {
      double h = pow(10.0, -l) * (fabs(x[j]) > 1 ? fabs(x[j]) : 1), h1, h2;
      int bad = 0;
      memcpy(xx, x, sizeof(double) * (size_t)n);
      xx[j] = x[j] + h;
      bad |= p->eval(p, xx, rp, NULL);
      h1 = xx[j];
      xx[j] = x[j] - h;
      bad |= p->eval(p, xx, rm, NULL);
      h1 -= xx[j];
      xx[j] = x[j] + h / 2;
      bad |= p->eval(p, xx, rp2, NULL);
      h2 = xx[j];
      xx[j] = x[j] - h / 2;
      bad |= p->eval(p, xx, rm2, NULL);
      h2 -= xx[j];
      if (bad) continue;
      for (i = 0; i < m; i++) {
        double d1 = (rp[i] - rm[i]) / h1, d2 = (rp2[i] - rm2[i]) / h2;
        double rmax = fabs(rp[i]), est;
        if (fabs(rm[i]) > rmax) rmax = fabs(rm[i]);
        if (fabs(rp2[i]) > rmax) rmax = fabs(rp2[i]);
        if (fabs(rm2[i]) > rmax) rmax = fabs(rm2[i]);
        est = fabs(d2 - d1) + 1e3 * DBL_EPSILON * rmax / h2;
        if (est < f->est[i * n + j]) {
          f->est[i * n + j] = est;
          f->d[i * n + j] = (4 * d2 - d1) / 3;
        }
      }
    }
}

/* The error of entry (i, j) = a of J against the reference:
 * max(0, |a - d| - est) / s, s = max(|a|, 1e-8 max_k |J0_ik|, 1e-300), with
 * the row maximum of J0 (the analytic Jacobian; J may differ from it in
 * that entry). */
static double entry_error(const wgt_mgh_instance *p, const double *J0,
                          const fd_ref *f, int i, int j, double a) {
  double rmax = 0, s = fabs(a), e;
  int q, n = p->n;
  for (q = 0; q < n; q++)
    if (fabs(J0[i * n + q]) > rmax) rmax = fabs(J0[i * n + q]);
  if (1e-8 * rmax > s) s = 1e-8 * rmax;
  if (s < 1e-300) s = 1e-300;
  e = fabs(a - f->d[i * n + j]) - f->est[i * n + j];
  e = e > 0 ? e / s : 0;
  return e == e ? e : HUGE_VAL;
}

/* The worst entry error of J (row and column scales from J0). */
static double dense_jac_error(const wgt_mgh_instance *p, const double *J0,
                              const double *J, const fd_ref *f) {
  double worst = 0;
  int i, j;
  for (i = 0; i < p->m; i++)
    for (j = 0; j < p->n; j++) {
      double e = entry_error(p, J0, f, i, j, J[i * p->n + j]);
      if (e > worst) worst = e;
    }
  return worst;
}

/* The rounding bound of wg_lm_check_jacobian's own central differences
 * (step 6.06e-6 |x_j|, 6.06e-6 at 0; error |J - J_fd| / max(1, |J|)): the
 * largest 10 eps |r_i| / (h_j max(1, |J_ij|)). */
static double lib_fd_noise(const wgt_mgh_instance *p, const double *x,
                           const double *r, const double *J) {
  double nu = 0;
  int i, j;
  for (j = 0; j < p->n; j++) {
    double h = 6.0554544523933395e-06 * (x[j] != 0 ? fabs(x[j]) : 1);
    for (i = 0; i < p->m; i++) {
      double a = fabs(J[i * p->n + j]);
      double v = 10 * DBL_EPSILON * fabs(r[i]) / (h * (a > 1 ? a : 1));
      if (v > nu) nu = v;
    }
  }
  return nu;
}

/* A block that evaluates an instance with one Jacobian column negated. */
typedef struct flipped {
  const wgt_mgh_instance *p;
  int col;
} flipped;
static int flipped_eval(const double *x, double *r, double *J, void *user) {
  const flipped *f = (const flipped *)user;
  int i, st = f->p->eval(f->p, x, r, J);
  if (J)
    for (i = 0; i < f->p->m; i++) J[i * f->p->n + f->col] *= -1;
  return st;
}

static void test_jacobians(void) {
  static fd_ref ref;
  int k, pt, lib_flips = 0, lib_caught = 0, own_flips = 0, own_caught = 0;
  int noisy = 0, entries = 0, entries_caught = 0, entries_unresolved = 0;
  double worst_lib = 0, worst_own = 0;
  for (k = 0; k < WGT_MGH_COUNT; k++) {
    const wgt_mgh_instance *p = &wgt_mgh_table[k];
    for (pt = 0; pt < 2; pt++) {
      double x[WGT_MGH_MAXN], r[WGT_MGH_MAXM], J[MAXJ], Jf[MAXJ];
      double lib = -1, own, nu;
      int blk = -2, j, i, st;
      wgt_mgh_lm L;
      wg_error err;
      wg_status s;
      wgt_mgh_start(p, pt ? 10 : 1, x);
      st = p->eval(p, x, r, J);
      CHECKF(st == 0, "%s at %s x0: eval failed", p->name, pt ? "10" : "1");
      if (st) continue;
      wgt_mgh_problem(p, 1, &L);
      s = wg_lm_check_jacobian(&L.problem, x, &lib, &blk, &err);
      nu = lib_fd_noise(p, x, r, J);
      CHECKF(s == WG_OK && blk == 0 && lib <= 1e-6 + nu,
             "%s at %s x0: wg_lm_check_jacobian status %d, error %.3g "
             "(its rounding bound %.3g)",
             p->name, pt ? "10" : "1", (int)s, lib, nu);
      if (nu > 1e-6) noisy++;
      fd_reference(p, x, &ref);
      own = dense_jac_error(p, J, J, &ref);
      CHECKF(own >= 0 && own <= 1e-6, "%s at %s x0: dense check error %.3g",
             p->name, pt ? "10" : "1", own);
      if (lib > worst_lib) worst_lib = lib;
      if (own > worst_own) worst_own = own;
      if (verbose)
        printf("jacobian %-22s at %3s x0: wg_lm_check_jacobian %.2e (rounding "
               "bound %.1e), dense %.2e\n",
               p->name, pt ? "10" : "1", lib, nu, own);
      /* every nonzero entry's sign flipped alone: caught unless the entry
       * is below the differences' resolution (2 |a| <= est: entries of
       * 1e-27 next to residuals of 1e-3, Gaussian at 10 x0) */
      {
        int i2, j2;
        for (i2 = 0; i2 < p->m; i2++)
          for (j2 = 0; j2 < p->n; j2++) {
            double a = J[i2 * p->n + j2];
            int caught;
            if (a == 0) continue;
            caught = entry_error(p, J, &ref, i2, j2, -a) > 1e-6;
            entries++;
            entries_caught += caught;
            if (!caught && 2 * fabs(a) <= ref.est[i2 * p->n + j2])
              entries_unresolved++;
            CHECKF(caught || 2 * fabs(a) <= ref.est[i2 * p->n + j2],
                   "%s at %s x0: entry (%d, %d) = %.3g negated not caught",
                   p->name, pt ? "10" : "1", i2, j2, a);
          }
      }
      /* one column's sign flipped must be caught */
      for (j = 0; j < p->n; j++) {
        double cmax = 0, e;
        flipped fl;
        for (i = 0; i < p->m; i++)
          if (fabs(J[i * p->n + j]) > cmax) cmax = fabs(J[i * p->n + j]);
        if (cmax == 0) continue; /* a zero column (problem 34, the start) */
        memcpy(Jf, J, sizeof(double) * (size_t)(p->m * p->n));
        for (i = 0; i < p->m; i++) Jf[i * p->n + j] *= -1;
        e = dense_jac_error(p, J, Jf, &ref);
        own_flips++;
        own_caught += e > 1e-6;
        CHECKF(e > 1e-6, "%s at %s x0: column %d negated not caught (%.3g)",
               p->name, pt ? "10" : "1", j, e);
        fl.p = p;
        fl.col = j;
        L.block.eval = flipped_eval;
        L.block.user = &fl;
        s = wg_lm_check_jacobian(&L.problem, x, &e, &blk, &err);
        lib_flips++;
        lib_caught += s == WG_OK && e > 1e-6;
        /* its error is absolute below |J| = 1: only columns whose largest
         * entry is above 1e-6 can show */
        if (cmax > 1e-6)
          CHECKF(s == WG_OK && e > 1e-6,
                 "%s at %s x0: column %d negated not caught by "
                 "wg_lm_check_jacobian (%.3g)",
                 p->name, pt ? "10" : "1", j, e);
      }
    }
  }
  printf("mgh jacobians: worst dense %.2e, worst wg_lm_check_jacobian %.2e "
         "(%d points where its rounding bound is above 1e-6); a negated "
         "column caught %d of %d (dense), %d of %d (wg_lm_check_jacobian); "
         "a negated nonzero entry caught %d of %d (%d below the differences' "
         "resolution)\n",
         worst_own, worst_lib, noisy, own_caught, own_flips, lib_caught,
         lib_flips, entries_caught, entries, entries_unresolved);
}

/* ---- (b) the listed f* at their reference points ------------------------- */

/* f's Hessian by central differences of its analytic gradient 2 J^T r, and
 * whether it is positive definite (Cholesky). */
static void gradient(const wgt_mgh_instance *p, const double *x, double *g) {
  double r[WGT_MGH_MAXM], J[MAXJ];
  int i, j;
  p->eval(p, x, r, J);
  for (j = 0; j < p->n; j++) {
    g[j] = 0;
    for (i = 0; i < p->m; i++) g[j] += 2 * J[i * p->n + j] * r[i];
  }
}
static int hessian_posdef(const wgt_mgh_instance *p, const double *x) {
  double H[WGT_MGH_MAXN * WGT_MGH_MAXN], xx[WGT_MGH_MAXN], gp[WGT_MGH_MAXN],
      gm[WGT_MGH_MAXN];
  int i, j, k, n = p->n;
  for (j = 0; j < n; j++) {
    double h = 1e-5 * (fabs(x[j]) > 1 ? fabs(x[j]) : 1);
    memcpy(xx, x, sizeof(double) * (size_t)n);
    xx[j] = x[j] + h;
    gradient(p, xx, gp);
    xx[j] = x[j] - h;
    gradient(p, xx, gm);
    for (i = 0; i < n; i++) H[i * n + j] = (gp[i] - gm[i]) / (2 * h);
  }
  for (i = 0; i < n; i++)
    for (j = 0; j < i; j++)
      H[i * n + j] = H[j * n + i] = 0.5 * (H[i * n + j] + H[j * n + i]);
  for (j = 0; j < n; j++) { /* in place, lower triangle */
    double d = H[j * n + j];
    for (k = 0; k < j; k++) d -= H[j * n + k] * H[j * n + k];
    if (!(d > 0)) return 0;
    d = sqrt(d);
    H[j * n + j] = d;
    for (i = j + 1; i < n; i++) {
      double s = H[i * n + j];
      for (k = 0; k < j; k++) s -= H[i * n + k] * H[j * n + k];
      H[i * n + j] = s / d;
    }
  }
  return 1;
}

/* max over the columns j in mask of |J_j . r| / (|J_j| |r|): 0 at a
 * stationary point. */
static double stationarity(const wgt_mgh_instance *p, const double *x,
                           unsigned mask) {
  double r[WGT_MGH_MAXM], J[MAXJ], rn = 0, worst = 0;
  int i, j;
  if (p->eval(p, x, r, J)) return HUGE_VAL;
  for (i = 0; i < p->m; i++) rn += r[i] * r[i];
  rn = sqrt(rn);
  if (rn == 0) return 0;
  for (j = 0; j < p->n; j++) {
    double dot = 0, cn = 0, c;
    if (!(mask >> j & 1u)) continue;
    for (i = 0; i < p->m; i++) {
      dot += J[i * p->n + j] * r[i];
      cn += J[i * p->n + j] * J[i * p->n + j];
    }
    if (cn == 0) continue;
    c = fabs(dot) / (sqrt(cn) * rn);
    if (c > worst) worst = c;
  }
  return worst;
}

static void test_references(void) {
  int k, q, nref = 0;
  for (k = 0; k < WGT_MGH_COUNT; k++) {
    const wgt_mgh_instance *p = &wgt_mgh_table[k];
    for (q = 0; q < p->nfstar; q++) {
      double x[WGT_MGH_MAXN], f, fs = p->fstar[q], st;
      unsigned mask = ~0u;
      int kind = wgt_mgh_reference(p, q, 1e10, x);
      CHECKF(kind != WGT_MGH_REF_NONE, "%s: no reference point for f* = %g",
             p->name, fs);
      if (kind == WGT_MGH_REF_NONE) continue;
      nref++;
      f = wgt_mgh_f(p, x);
      if (fs == 0)
        CHECKF(f >= 0 && f <= 1e-20, "%s: f = %.6g at the zero (kind %d)",
               p->name, f, kind);
      else /* the published 6 digits, truncated or rounded */
        CHECKF(fabs(f - fs) <= 1e-5 * fs,
               "%s: f = %.10g at the reference point, published %.6g", p->name,
               f, fs);
      CHECK((kind == WGT_MGH_REF_LIMIT) == ((p->fstar_inf >> q & 1u) != 0));
      if (kind == WGT_MGH_REF_LIMIT) {
        /* approached from above along the ray; stationary in the finite
         * coordinates (Bard x1, Kowalik-Osborne x2) */
        double xn[WGT_MGH_MAXN];
        wgt_mgh_reference(p, q, 1e5, xn);
        CHECKF(wgt_mgh_f(p, xn) > f, "%s: f not falling towards %g", p->name,
               fs);
        mask = p->problem == 8 ? 1u : 2u;
      }
      /* a zero of a sum of squares needs no stationarity test */
      st = fs > 0 ? stationarity(p, x, mask) : 0;
      CHECKF(st <= 1e-6, "%s: not stationary at f* = %g (%.3g)", p->name, fs,
             st);
      if (p->fstar_extra >> q & 1u)
        CHECKF(hessian_posdef(p, x),
               "%s: f = %g (not in the paper) is not a strict local minimum",
               p->name, fs);
      if (verbose)
        printf("reference %-22s f* %-12.6g kind %d: f = %.12g, "
               "stationarity %.1e%s\n",
               p->name, fs, kind, f, st,
               (p->fstar_extra >> q & 1u) ? " (not in the paper)" : "");
    }
  }
  /* Biggs EXP6's 5.65565e-3 (the paper's) is a saddle */
  {
    double x[WGT_MGH_MAXN];
    const wgt_mgh_instance *b = &wgt_mgh_table[17];
    CHECK(b->problem == 18 && b->fstar[0] == 5.65565e-3);
    CHECK(wgt_mgh_reference(b, 0, 1e10, x) == WGT_MGH_REF_SOLVED);
    CHECK(!hessian_posdef(b, x));
  }
  printf("mgh references: %d f* values checked at their points\n", nref);
}

/* ---- (c) the solver --------------------------------------------------------
 */

#define MGH_MAX_ITERATIONS 1000

static void test_solver(void) {
  static const double scale[3] = {1, 10, 100};
  static const char *const sname[3] = {"x0", "10x0", "100x0"};
  static const int bar[3] = {45, 42, 38};
  int count[3][2], count_paper[3][2], s, a, k;
  clock_t t0 = clock();
  for (s = 0; s < 3; s++)
    for (a = 0; a < 2; a++) {
      count[s][a] = count_paper[s][a] = 0;
      for (k = 0; k < WGT_MGH_COUNT; k++) {
        const wgt_mgh_instance *p = &wgt_mgh_table[k];
        wgt_mgh_outcome o;
        double x[WGT_MGH_MAXN], xs[WGT_MGH_MAXN], f0;
        wgt_mgh_solve(p, scale[s], a == 0, MGH_MAX_ITERATIONS, &o, x);
        wgt_mgh_start(p, scale[s], xs);
        f0 = wgt_mgh_f(p, xs);
        count[s][a] += o.reached;
        count_paper[s][a] += o.reached && !(p->fstar_extra >> o.which & 1u);
        if (o.status == WG_OK) /* never worse than the start */
          CHECKF(o.f <= f0 || !(f0 == f0) || f0 > 1e300,
                 "%s from %s: f %.6g above the start's %.6g", p->name, sname[s],
                 o.f, f0);
        if (verbose) {
          if (o.status != WG_OK)
            printf("run %-22s %-5s %-8s status %s\n", p->name, sname[s],
                   a == 0 ? "analytic" : "fd", wg_status_string(o.status));
          else
            printf(
                "run %-22s %-5s %-8s it %4d f %-13.6e stop %-14s "
                "|g| %.1e reached %s\n",
                p->name, sname[s], a == 0 ? "analytic" : "fd", o.rep.iterations,
                o.f, wgt_mgh_stop_name(o.rep.stop), o.rep.gradient_norm,
                o.reached ? ((p->fstar_extra >> o.which & 1u) ? "yes*" : "yes")
                          : "no");
        }
      }
    }
  for (s = 0; s < 3; s++)
    printf("mgh solves from %-5s: analytic %d of %d, fd %d of %d reach f* "
           "(at a paper value: %d, %d); bar %d\n",
           sname[s], count[s][0], WGT_MGH_COUNT, count[s][1], WGT_MGH_COUNT,
           count_paper[s][0], count_paper[s][1], bar[s]);
  if (verbose)
    printf("mgh solves: %.2f s CPU\n", (double)(clock() - t0) / CLOCKS_PER_SEC);
  /* The bars, each a named case; which ones are expected to fail is the
   * fixed list WGT_EXPECTED_FAILURES at the top, not decided here. */
  CHECKF(count[0][0] >= bar[0], "mgh_analytic_x0: %d of 46 (bar 45)",
              count[0][0]);
  CHECKF(count[1][0] >= bar[1], "mgh_analytic_10x0: %d of 46 (bar 42)",
              count[1][0]);
  CHECK_NAMED(count[2][0] >= bar[2], "mgh_analytic_100x0", "%d of 46 (bar 38)",
              count[2][0]);
  CHECKF(count[0][1] >= bar[0], "mgh_fd_x0: %d of 46 (bar 45)",
              count[0][1]);
  CHECKF(count[1][1] >= bar[1], "mgh_fd_10x0: %d of 46 (bar 42)",
              count[1][1]);
  CHECKF(count[2][1] >= bar[2], "mgh_fd_100x0: %d of 46 (bar 38)",
              count[2][1]);
}

int main(void) {
  const char *v = getenv("WG_MGH_VERBOSE");
  verbose = v && *v && strcmp(v, "0");
  CHECK(sizeof wgt_mgh_table / sizeof wgt_mgh_table[0] == WGT_MGH_COUNT);
  test_jacobians();
  test_references();
  test_solver();
  return wgt_summary();
}
