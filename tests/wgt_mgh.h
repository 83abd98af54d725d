/* wgt_mgh.h - the Moré-Garbow-Hillstrom least-squares test set (C99 and
 * C++), for the lm section's tests and benchmarks.
 *
 * J. J. Moré, B. S. Garbow, K. E. Hillstrom, "Testing unconstrained
 * optimization software", ACM TOMS 7(1), 1981, 17-41, section 3: 35
 * problems, each a set of m residuals f_i(x) of n variables. Written here
 * from the paper's formulas (residuals, analytic Jacobians, the standard
 * starts x0), as 46 instances: problems 1-19 at their fixed sizes, the
 * variable-size problems 20-35 at the sizes listed in wgt_mgh_table below.
 *
 * THE PAPER'S f IS sum_i f_i(x)^2. The lm section minimises
 * cost = 1/2 sum_i r_i^2, so f = 2 * cost; every f* here (fstar) is the
 * paper's f, not the library's cost.
 *
 * Choices where the paper leaves one:
 * - Gulf R&D (11): the paper allows n <= m <= 100; m = 99 here, the
 *   largest m whose residuals are all smooth at the minimiser (at i = 100,
 *   t = 1 and y = 25 = x2*, so |y - x2|^x3 has an infinite log term in its
 *   x3-derivative there). The paper's "|y_i m i x_2|" is a typesetting slip
 *   for |y_i - x_2|: only that reading gives f = 0 at (50, 25, 1.5), which
 *   the tests check.
 * - Jennrich-Sampson (6) m = 10, Brown-Dennis (16) m = 20, Biggs EXP6 (18)
 *   m = 13: the sizes at which the paper quotes f*; Box 3-D (12) m = 10
 *   (f = 0 at any m).
 * - Scaled starts (wgt_mgh_start): s * x0; where x0 = 0 (Watson) the start
 *   s * (1, ..., 1) for s != 1, as MINPACK's test drivers do.
 *
 * Each instance lists its minimum values f*: the paper's, plus (flagged in
 * fstar_extra) strict local minima not in the paper, found and checked
 * here: the trigonometric function n = 10 at 2.79506e-5 and 4.21863e-5,
 * Chebyquad n = 10 at 4.77271e-3 (below the paper's 6.50395e-3). Box 3-D's
 * 0.0755... (x2 -> inf) is not listed: it is not a minimum (see problem
 * 12). wgt_mgh_reference gives a point for every listed value: in closed
 * form where one is known (or a one-dimensional reduction solved by
 * bisection), else the digits of a minimiser found by a long solve, or,
 * for the two values approached only as some |x_j| -> infinity (Bard
 * 17.4286, Kowalik-Osborne 1.02734e-3; flagged in fstar_inf), a point far
 * out on that ray. tests/test_lm_mgh.c checks every one: f there against
 * f*, and that the point is stationary.
 *
 * Usage: wgt_mgh_table[k] for k < WGT_MGH_COUNT; wgt_mgh_start(inst, s, x);
 * inst->eval(inst, x, r, J) with J (m x n, row-major) or NULL; and
 * wgt_mgh_problem() to wrap an instance as a wg_lm_problem of one dense
 * block. */
#ifndef WGT_MGH_H
#define WGT_MGH_H

#include <math.h>
#include <string.h>

#include "../weingarten.h"

#if defined(__GNUC__) || defined(__clang__)
#define WGT_MGH_FN static __attribute__((unused))
#else
#define WGT_MGH_FN static
#endif

#define WGT_MGH_MAXN 12 /* Watson n = 12 */
#define WGT_MGH_MAXM 99 /* Gulf m = 99 */
#define WGT_MGH_COUNT 46
#define WGT_MGH_PI 3.14159265358979323846

typedef struct wgt_mgh_instance wgt_mgh_instance;
/* Residuals r (m) and, if J is not NULL, the Jacobian J[i n + j] =
 * d r_i / d x_j. Returns 0, or 1 where the residuals are not defined (a
 * zero denominator). */
typedef int (*wgt_mgh_eval_fn)(const wgt_mgh_instance *p, const double *x,
                               double *r, double *J);

struct wgt_mgh_instance {
  const char *name;
  int problem; /* the paper's number, 1..35 */
  int n, m;
  void (*start)(int n, double *x0); /* the standard start x0 */
  wgt_mgh_eval_fn eval;
  int nfstar;
  double fstar[4];      /* f = sum r_i^2 at minimisers (the paper's f) */
  unsigned fstar_inf;   /* bit k: fstar[k] is only approached as |x| -> inf */
  unsigned fstar_extra; /* bit k: fstar[k] is not in the paper: a strict
                           local minimum found and checked here */
};

/* ---- helpers ------------------------------------------------------------- */

static void wgt_mgh__zero(const wgt_mgh_instance *p, double *r, double *J) {
  memset(r, 0, sizeof(double) * (size_t)p->m);
  if (J) memset(J, 0, sizeof(double) * (size_t)p->m * (size_t)p->n);
}
#define WGT_MGH_J(i, j) J[(size_t)(i) * (size_t)p->n + (size_t)(j)]

/* ---- 1. Rosenbrock (n = 2, m = 2) -------------------------------------------
 * f1 = 10 (x2 - x1^2), f2 = 1 - x1; x0 = (-1.2, 1); f = 0 at (1, 1). */
static void wgt_mgh_x0_rosenbrock(int n, double *x) {
  (void)n;
  x[0] = -1.2;
  x[1] = 1;
}
static int wgt_mgh_rosenbrock(const wgt_mgh_instance *p, const double *x,
                              double *r, double *J) {
  wgt_mgh__zero(p, r, J);
  r[0] = 10 * (x[1] - x[0] * x[0]);
  r[1] = 1 - x[0];
  if (J) {
    WGT_MGH_J(0, 0) = -20 * x[0];
    WGT_MGH_J(0, 1) = 10;
    WGT_MGH_J(1, 0) = -1;
  }
  return 0;
}

/* ---- 2. Freudenstein and Roth (n = 2, m = 2) --------------------------------
 * f1 = -13 + x1 + ((5 - x2) x2 - 2) x2, f2 = -29 + x1 + ((x2 + 1) x2 - 14) x2;
 * x0 = (0.5, -2); f = 0 at (5, 4), f = 48.9842... at (11.41..., -0.8968...). */
static void wgt_mgh_x0_froth(int n, double *x) {
  (void)n;
  x[0] = 0.5;
  x[1] = -2;
}
static int wgt_mgh_froth(const wgt_mgh_instance *p, const double *x, double *r,
                         double *J) {
  double y = x[1];
  wgt_mgh__zero(p, r, J);
  r[0] = -13 + x[0] + ((5 - y) * y - 2) * y;
  r[1] = -29 + x[0] + ((y + 1) * y - 14) * y;
  if (J) {
    WGT_MGH_J(0, 0) = 1;
    WGT_MGH_J(0, 1) = (10 - 3 * y) * y - 2;
    WGT_MGH_J(1, 0) = 1;
    WGT_MGH_J(1, 1) = (3 * y + 2) * y - 14;
  }
  return 0;
}

/* ---- 3. Powell badly scaled (n = 2, m = 2) ----------------------------------
 * f1 = 1e4 x1 x2 - 1, f2 = exp(-x1) + exp(-x2) - 1.0001; x0 = (0, 1);
 * f = 0 at (1.098...e-5, 9.106...). */
static void wgt_mgh_x0_powell_bs(int n, double *x) {
  (void)n;
  x[0] = 0;
  x[1] = 1;
}
static int wgt_mgh_powell_bs(const wgt_mgh_instance *p, const double *x,
                             double *r, double *J) {
  double e0 = exp(-x[0]), e1 = exp(-x[1]);
  wgt_mgh__zero(p, r, J);
  r[0] = 1e4 * x[0] * x[1] - 1;
  r[1] = e0 + e1 - 1.0001;
  if (J) {
    WGT_MGH_J(0, 0) = 1e4 * x[1];
    WGT_MGH_J(0, 1) = 1e4 * x[0];
    WGT_MGH_J(1, 0) = -e0;
    WGT_MGH_J(1, 1) = -e1;
  }
  return 0;
}

/* ---- 4. Brown badly scaled (n = 2, m = 3) -----------------------------------
 * f1 = x1 - 1e6, f2 = x2 - 2e-6, f3 = x1 x2 - 2; x0 = (1, 1);
 * f = 0 at (1e6, 2e-6). */
static void wgt_mgh_x0_brown_bs(int n, double *x) {
  (void)n;
  x[0] = 1;
  x[1] = 1;
}
static int wgt_mgh_brown_bs(const wgt_mgh_instance *p, const double *x,
                            double *r, double *J) {
  wgt_mgh__zero(p, r, J);
  r[0] = x[0] - 1e6;
  r[1] = x[1] - 2e-6;
  r[2] = x[0] * x[1] - 2;
  if (J) {
    WGT_MGH_J(0, 0) = 1;
    WGT_MGH_J(1, 1) = 1;
    WGT_MGH_J(2, 0) = x[1];
    WGT_MGH_J(2, 1) = x[0];
  }
  return 0;
}

/* ---- 5. Beale (n = 2, m = 3) ------------------------------------------------
 * f_i = y_i - x1 (1 - x2^i), y = (1.5, 2.25, 2.625); x0 = (1, 1);
 * f = 0 at (3, 0.5). */
static void wgt_mgh_x0_beale(int n, double *x) {
  (void)n;
  x[0] = 1;
  x[1] = 1;
}
static int wgt_mgh_beale(const wgt_mgh_instance *p, const double *x, double *r,
                         double *J) {
  static const double y[3] = {1.5, 2.25, 2.625};
  int i;
  double pw = 1; /* x2^(i-1) */
  wgt_mgh__zero(p, r, J);
  for (i = 0; i < 3; i++) {
    double pi1 = pw * x[1]; /* x2^i */
    r[i] = y[i] - x[0] * (1 - pi1);
    if (J) {
      WGT_MGH_J(i, 0) = -(1 - pi1);
      WGT_MGH_J(i, 1) = x[0] * (i + 1) * pw;
    }
    pw = pi1;
  }
  return 0;
}

/* ---- 6. Jennrich and Sampson (n = 2, m = 10) --------------------------------
 * f_i = 2 + 2i - (exp(i x1) + exp(i x2)); x0 = (0.3, 0.4);
 * f = 124.362... at x1 = x2 = 0.2578... (m = 10). */
static void wgt_mgh_x0_jennrich(int n, double *x) {
  (void)n;
  x[0] = 0.3;
  x[1] = 0.4;
}
static int wgt_mgh_jennrich(const wgt_mgh_instance *p, const double *x,
                            double *r, double *J) {
  int i;
  wgt_mgh__zero(p, r, J);
  for (i = 0; i < p->m; i++) {
    double t = i + 1, a = exp(t * x[0]), b = exp(t * x[1]);
    r[i] = 2 + 2 * t - (a + b);
    if (J) {
      WGT_MGH_J(i, 0) = -t * a;
      WGT_MGH_J(i, 1) = -t * b;
    }
  }
  return 0;
}

/* ---- 7. Helical valley (n = 3, m = 3) ---------------------------------------
 * f1 = 10 (x3 - 10 theta), f2 = 10 (sqrt(x1^2 + x2^2) - 1), f3 = x3, with
 * 2 pi theta = arctan(x2/x1) for x1 > 0 and arctan(x2/x1) + pi for x1 < 0
 * (at x1 = 0 the limit from x1 > 0, theta = sign(x2)/4);
 * x0 = (-1, 0, 0); f = 0 at (1, 0, 0). */
static void wgt_mgh_x0_helical(int n, double *x) {
  (void)n;
  x[0] = -1;
  x[1] = 0;
  x[2] = 0;
}
static int wgt_mgh_helical(const wgt_mgh_instance *p, const double *x,
                           double *r, double *J) {
  double th, rr = x[0] * x[0] + x[1] * x[1], rho = sqrt(rr);
  wgt_mgh__zero(p, r, J);
  if (rr == 0) return 1;
  if (x[0] > 0)
    th = atan(x[1] / x[0]) / (2 * WGT_MGH_PI);
  else if (x[0] < 0)
    th = atan(x[1] / x[0]) / (2 * WGT_MGH_PI) + 0.5;
  else
    th = x[1] > 0 ? 0.25 : -0.25;
  r[0] = 10 * (x[2] - 10 * th);
  r[1] = 10 * (rho - 1);
  r[2] = x[2];
  if (J) {
    WGT_MGH_J(0, 0) = 100 * x[1] / (2 * WGT_MGH_PI * rr);
    WGT_MGH_J(0, 1) = -100 * x[0] / (2 * WGT_MGH_PI * rr);
    WGT_MGH_J(0, 2) = 10;
    WGT_MGH_J(1, 0) = 10 * x[0] / rho;
    WGT_MGH_J(1, 1) = 10 * x[1] / rho;
    WGT_MGH_J(2, 2) = 1;
  }
  return 0;
}

/* ---- 8. Bard (n = 3, m = 15) ------------------------------------------------
 * f_i = y_i - (x1 + u_i / (v_i x2 + w_i x3)), u_i = i, v_i = 16 - i,
 * w_i = min(u_i, v_i); x0 = (1, 1, 1); f = 8.21487...e-3, and
 * f = 17.4286... at (0.8406..., -inf, -inf). */
static void wgt_mgh_x0_bard(int n, double *x) {
  (void)n;
  x[0] = 1;
  x[1] = 1;
  x[2] = 1;
}
static const double wgt_mgh_bard_y[15] = {0.14, 0.18, 0.22, 0.25, 0.29,
                                          0.32, 0.35, 0.39, 0.37, 0.58,
                                          0.73, 0.96, 1.34, 2.10, 4.39};
static int wgt_mgh_bard(const wgt_mgh_instance *p, const double *x, double *r,
                        double *J) {
  int i;
  wgt_mgh__zero(p, r, J);
  for (i = 0; i < 15; i++) {
    double u = i + 1, v = 15 - i, w = u < v ? u : v;
    double d = v * x[1] + w * x[2];
    if (d == 0) return 1;
    r[i] = wgt_mgh_bard_y[i] - (x[0] + u / d);
    if (J) {
      WGT_MGH_J(i, 0) = -1;
      WGT_MGH_J(i, 1) = u * v / (d * d);
      WGT_MGH_J(i, 2) = u * w / (d * d);
    }
  }
  return 0;
}

/* ---- 9. Gaussian (n = 3, m = 15) --------------------------------------------
 * f_i = x1 exp(-x2 (t_i - x3)^2 / 2) - y_i, t_i = (8 - i)/2;
 * x0 = (0.4, 1, 0); f = 1.12793...e-8. */
static void wgt_mgh_x0_gaussian(int n, double *x) {
  (void)n;
  x[0] = 0.4;
  x[1] = 1;
  x[2] = 0;
}
static const double wgt_mgh_gauss_y[15] = {
    0.0009, 0.0044, 0.0175, 0.0540, 0.1295, 0.2420, 0.3521, 0.3989,
    0.3521, 0.2420, 0.1295, 0.0540, 0.0175, 0.0044, 0.0009};
static int wgt_mgh_gaussian(const wgt_mgh_instance *p, const double *x,
                            double *r, double *J) {
  int i;
  wgt_mgh__zero(p, r, J);
  for (i = 0; i < 15; i++) {
    double t = (8.0 - (i + 1)) / 2, d = t - x[2];
    double e = exp(-x[1] * d * d / 2);
    r[i] = x[0] * e - wgt_mgh_gauss_y[i];
    if (J) {
      WGT_MGH_J(i, 0) = e;
      WGT_MGH_J(i, 1) = -x[0] * e * d * d / 2;
      WGT_MGH_J(i, 2) = x[0] * e * x[1] * d;
    }
  }
  return 0;
}

/* ---- 10. Meyer (n = 3, m = 16) ----------------------------------------------
 * f_i = x1 exp(x2 / (t_i + x3)) - y_i, t_i = 45 + 5i;
 * x0 = (0.02, 4000, 250); f = 87.9458... */
static void wgt_mgh_x0_meyer(int n, double *x) {
  (void)n;
  x[0] = 0.02;
  x[1] = 4000;
  x[2] = 250;
}
static const double wgt_mgh_meyer_y[16] = {
    34780, 28610, 23650, 19630, 16370, 13720, 11540, 9744,
    8261,  7030,  6005,  5147,  4427,  3820,  3307,  2872};
static int wgt_mgh_meyer(const wgt_mgh_instance *p, const double *x, double *r,
                         double *J) {
  int i;
  wgt_mgh__zero(p, r, J);
  for (i = 0; i < 16; i++) {
    double t = 45 + 5 * (i + 1), d = t + x[2], e;
    if (d == 0) return 1;
    e = exp(x[1] / d);
    r[i] = x[0] * e - wgt_mgh_meyer_y[i];
    if (J) {
      WGT_MGH_J(i, 0) = e;
      WGT_MGH_J(i, 1) = x[0] * e / d;
      WGT_MGH_J(i, 2) = -x[0] * e * x[1] / (d * d);
    }
  }
  return 0;
}

/* ---- 11. Gulf research and development (n = 3, m = 99 here) ----------------
 * f_i = exp(-|y_i - x2|^x3 / x1) - t_i, t_i = i/100,
 * y_i = 25 + (-50 ln t_i)^(2/3); x0 = (5, 2.5, 0.15); f = 0 at (50, 25, 1.5).
 * (10 x0 is that minimiser.) */
static void wgt_mgh_x0_gulf(int n, double *x) {
  (void)n;
  x[0] = 5;
  x[1] = 2.5;
  x[2] = 0.15;
}
static int wgt_mgh_gulf(const wgt_mgh_instance *p, const double *x, double *r,
                        double *J) {
  int i;
  wgt_mgh__zero(p, r, J);
  if (x[0] == 0) return 1;
  for (i = 0; i < p->m; i++) {
    double t = (i + 1) / 100.0;
    double y = 25 + pow(-50 * log(t), 2.0 / 3.0);
    double a = y - x[1], aa = fabs(a), b, e;
    if (aa == 0) {
      if (J) return 1; /* the x3-derivative has log 0 */
      b = x[2] > 0 ? 0 : (x[2] == 0 ? 1 : HUGE_VAL);
    } else {
      b = pow(aa, x[2]);
    }
    e = exp(-b / x[0]);
    r[i] = e - t;
    if (J) {
      WGT_MGH_J(i, 0) = e * b / (x[0] * x[0]);
      WGT_MGH_J(i, 1) = e * x[2] * (b / aa) * (a > 0 ? 1 : -1) / x[0];
      WGT_MGH_J(i, 2) = -e * b * log(aa) / x[0];
    }
  }
  return 0;
}

/* ---- 12. Box three-dimensional (n = 3, m = 10 here) -------------------------
 * f_i = exp(-t_i x1) - exp(-t_i x2) - x3 (exp(-t_i) - exp(-10 t_i)),
 * t_i = 0.1 i; x0 = (0, 10, 20); f = 0 at (1, 10, 1), (10, 1, -1) and
 * wherever x1 = x2, x3 = 0. Not a minimum: f -> 0.0755887407550 as
 * x2 -> +inf with (x1, x3) = (0.613600, 1.319955) (or x1 -> +inf, x3 -> -x3),
 * but the minimum over (x1, x3) at fixed x2 rises towards that value
 * (0.0270 at x2 = 20, 0.0705 at 45, 0.07557 at 101), so it is a plateau
 * where exp(-t x2) underflows the gradient, not a valley; not listed. */
static void wgt_mgh_x0_box(int n, double *x) {
  (void)n;
  x[0] = 0;
  x[1] = 10;
  x[2] = 20;
}
static int wgt_mgh_box(const wgt_mgh_instance *p, const double *x, double *r,
                       double *J) {
  int i;
  wgt_mgh__zero(p, r, J);
  for (i = 0; i < p->m; i++) {
    double t = 0.1 * (i + 1), a = exp(-t * x[0]), b = exp(-t * x[1]);
    double c = exp(-t) - exp(-10 * t);
    r[i] = a - b - x[2] * c;
    if (J) {
      WGT_MGH_J(i, 0) = -t * a;
      WGT_MGH_J(i, 1) = t * b;
      WGT_MGH_J(i, 2) = -c;
    }
  }
  return 0;
}

/* ---- 13. Powell singular (n = 4, m = 4) and
 * ---- 22. extended Powell singular (n multiple of 4, m = n) ------------------
 * f_{4i-3} = x_{4i-3} + 10 x_{4i-2}, f_{4i-2} = sqrt(5) (x_{4i-1} - x_{4i}),
 * f_{4i-1} = (x_{4i-2} - 2 x_{4i-1})^2, f_{4i} = sqrt(10) (x_{4i-3} -
 * x_{4i})^2; x0 = (3, -1, 0, 1, 3, -1, 0, 1, ...); f = 0 at the origin. */
static void wgt_mgh_x0_powell_sing(int n, double *x) {
  int i;
  for (i = 0; i + 3 < n; i += 4) {
    x[i] = 3;
    x[i + 1] = -1;
    x[i + 2] = 0;
    x[i + 3] = 1;
  }
}
static int wgt_mgh_powell_sing(const wgt_mgh_instance *p, const double *x,
                               double *r, double *J) {
  const double s5 = sqrt(5.0), s10 = sqrt(10.0);
  int i;
  wgt_mgh__zero(p, r, J);
  for (i = 0; i + 3 < p->n; i += 4) {
    double a = x[i + 1] - 2 * x[i + 2], b = x[i] - x[i + 3];
    r[i] = x[i] + 10 * x[i + 1];
    r[i + 1] = s5 * (x[i + 2] - x[i + 3]);
    r[i + 2] = a * a;
    r[i + 3] = s10 * b * b;
    if (J) {
      WGT_MGH_J(i, i) = 1;
      WGT_MGH_J(i, i + 1) = 10;
      WGT_MGH_J(i + 1, i + 2) = s5;
      WGT_MGH_J(i + 1, i + 3) = -s5;
      WGT_MGH_J(i + 2, i + 1) = 2 * a;
      WGT_MGH_J(i + 2, i + 2) = -4 * a;
      WGT_MGH_J(i + 3, i) = 2 * s10 * b;
      WGT_MGH_J(i + 3, i + 3) = -2 * s10 * b;
    }
  }
  return 0;
}

/* ---- 14. Wood (n = 4, m = 6) ------------------------------------------------
 * f1 = 10 (x2 - x1^2), f2 = 1 - x1, f3 = sqrt(90) (x4 - x3^2), f4 = 1 - x3,
 * f5 = sqrt(10) (x2 + x4 - 2), f6 = (x2 - x4)/sqrt(10);
 * x0 = (-3, -1, -3, -1); f = 0 at (1, 1, 1, 1). */
static void wgt_mgh_x0_wood(int n, double *x) {
  (void)n;
  x[0] = -3;
  x[1] = -1;
  x[2] = -3;
  x[3] = -1;
}
static int wgt_mgh_wood(const wgt_mgh_instance *p, const double *x, double *r,
                        double *J) {
  const double s90 = sqrt(90.0), s10 = sqrt(10.0);
  wgt_mgh__zero(p, r, J);
  r[0] = 10 * (x[1] - x[0] * x[0]);
  r[1] = 1 - x[0];
  r[2] = s90 * (x[3] - x[2] * x[2]);
  r[3] = 1 - x[2];
  r[4] = s10 * (x[1] + x[3] - 2);
  r[5] = (x[1] - x[3]) / s10;
  if (J) {
    WGT_MGH_J(0, 0) = -20 * x[0];
    WGT_MGH_J(0, 1) = 10;
    WGT_MGH_J(1, 0) = -1;
    WGT_MGH_J(2, 2) = -2 * s90 * x[2];
    WGT_MGH_J(2, 3) = s90;
    WGT_MGH_J(3, 2) = -1;
    WGT_MGH_J(4, 1) = s10;
    WGT_MGH_J(4, 3) = s10;
    WGT_MGH_J(5, 1) = 1 / s10;
    WGT_MGH_J(5, 3) = -1 / s10;
  }
  return 0;
}

/* ---- 15. Kowalik and Osborne (n = 4, m = 11) --------------------------------
 * f_i = y_i - x1 (u_i^2 + u_i x2) / (u_i^2 + u_i x3 + x4);
 * x0 = (0.25, 0.39, 0.415, 0.39); f = 3.07505...e-4, and
 * f = 1.02734...e-3 at (+inf, -14.07..., -inf, -inf). */
static void wgt_mgh_x0_kowalik(int n, double *x) {
  (void)n;
  x[0] = 0.25;
  x[1] = 0.39;
  x[2] = 0.415;
  x[3] = 0.39;
}
static const double wgt_mgh_kow_y[11] = {0.1957, 0.1947, 0.1735, 0.1600,
                                         0.0844, 0.0627, 0.0456, 0.0342,
                                         0.0323, 0.0235, 0.0246};
static const double wgt_mgh_kow_u[11] = {
    4, 2, 1, 0.5, 0.25, 0.167, 0.125, 0.1, 0.0833, 0.0714, 0.0625};
static int wgt_mgh_kowalik(const wgt_mgh_instance *p, const double *x,
                           double *r, double *J) {
  int i;
  wgt_mgh__zero(p, r, J);
  for (i = 0; i < 11; i++) {
    double u = wgt_mgh_kow_u[i], a = u * u + u * x[1];
    double d = u * u + u * x[2] + x[3];
    if (d == 0) return 1;
    r[i] = wgt_mgh_kow_y[i] - x[0] * a / d;
    if (J) {
      WGT_MGH_J(i, 0) = -a / d;
      WGT_MGH_J(i, 1) = -x[0] * u / d;
      WGT_MGH_J(i, 2) = x[0] * a * u / (d * d);
      WGT_MGH_J(i, 3) = x[0] * a / (d * d);
    }
  }
  return 0;
}

/* ---- 16. Brown and Dennis (n = 4, m = 20 here) ------------------------------
 * f_i = (x1 + t_i x2 - exp(t_i))^2 + (x3 + x4 sin t_i - cos t_i)^2,
 * t_i = i/5; x0 = (25, 5, -5, -1); f = 85822.2... (m = 20). */
static void wgt_mgh_x0_brown_dennis(int n, double *x) {
  (void)n;
  x[0] = 25;
  x[1] = 5;
  x[2] = -5;
  x[3] = -1;
}
static int wgt_mgh_brown_dennis(const wgt_mgh_instance *p, const double *x,
                                double *r, double *J) {
  int i;
  wgt_mgh__zero(p, r, J);
  for (i = 0; i < p->m; i++) {
    double t = (i + 1) / 5.0, s = sin(t);
    double a = x[0] + t * x[1] - exp(t), b = x[2] + x[3] * s - cos(t);
    r[i] = a * a + b * b;
    if (J) {
      WGT_MGH_J(i, 0) = 2 * a;
      WGT_MGH_J(i, 1) = 2 * a * t;
      WGT_MGH_J(i, 2) = 2 * b;
      WGT_MGH_J(i, 3) = 2 * b * s;
    }
  }
  return 0;
}

/* ---- 17. Osborne 1 (n = 5, m = 33) ------------------------------------------
 * f_i = y_i - (x1 + x2 exp(-t_i x4) + x3 exp(-t_i x5)), t_i = 10 (i - 1);
 * x0 = (0.5, 1.5, -1, 0.01, 0.02); f = 5.46489...e-5. */
static void wgt_mgh_x0_osborne1(int n, double *x) {
  (void)n;
  x[0] = 0.5;
  x[1] = 1.5;
  x[2] = -1;
  x[3] = 0.01;
  x[4] = 0.02;
}
static const double wgt_mgh_osb1_y[33] = {
    0.844, 0.908, 0.932, 0.936, 0.925, 0.908, 0.881, 0.850, 0.818,
    0.784, 0.751, 0.718, 0.685, 0.658, 0.628, 0.603, 0.580, 0.558,
    0.538, 0.522, 0.506, 0.490, 0.478, 0.467, 0.457, 0.448, 0.438,
    0.431, 0.424, 0.420, 0.414, 0.411, 0.406};
static int wgt_mgh_osborne1(const wgt_mgh_instance *p, const double *x,
                            double *r, double *J) {
  int i;
  wgt_mgh__zero(p, r, J);
  for (i = 0; i < 33; i++) {
    double t = 10.0 * i, e4 = exp(-t * x[3]), e5 = exp(-t * x[4]);
    r[i] = wgt_mgh_osb1_y[i] - (x[0] + x[1] * e4 + x[2] * e5);
    if (J) {
      WGT_MGH_J(i, 0) = -1;
      WGT_MGH_J(i, 1) = -e4;
      WGT_MGH_J(i, 2) = -e5;
      WGT_MGH_J(i, 3) = t * x[1] * e4;
      WGT_MGH_J(i, 4) = t * x[2] * e5;
    }
  }
  return 0;
}

/* ---- 18. Biggs EXP6 (n = 6, m = 13 here) ------------------------------------
 * f_i = x3 exp(-t_i x1) - x4 exp(-t_i x2) + x6 exp(-t_i x5) - y_i,
 * t_i = 0.1 i, y_i = exp(-t_i) - 5 exp(-10 t_i) + 3 exp(-4 t_i);
 * x0 = (1, 2, 1, 1, 1, 1); f = 5.65565...e-3 (m = 13), f = 0 at
 * (1, 10, 1, 5, 4, 3). The 5.65565e-3 point (x1 = x5, x3 = x6) is a
 * stationary point but a saddle in 6 dimensions (Hessian eigenvalue
 * -9.8e-3 across the symmetric subspace x1 = x5, x3 = x6, which contains
 * x0); the paper lists it, so it stays. */
static void wgt_mgh_x0_biggs(int n, double *x) {
  (void)n;
  x[0] = 1;
  x[1] = 2;
  x[2] = 1;
  x[3] = 1;
  x[4] = 1;
  x[5] = 1;
}
static int wgt_mgh_biggs(const wgt_mgh_instance *p, const double *x, double *r,
                         double *J) {
  int i;
  wgt_mgh__zero(p, r, J);
  for (i = 0; i < p->m; i++) {
    double t = 0.1 * (i + 1);
    double y = exp(-t) - 5 * exp(-10 * t) + 3 * exp(-4 * t);
    double a = exp(-t * x[0]), b = exp(-t * x[1]), c = exp(-t * x[4]);
    r[i] = x[2] * a - x[3] * b + x[5] * c - y;
    if (J) {
      WGT_MGH_J(i, 0) = -t * x[2] * a;
      WGT_MGH_J(i, 1) = t * x[3] * b;
      WGT_MGH_J(i, 2) = a;
      WGT_MGH_J(i, 3) = -b;
      WGT_MGH_J(i, 4) = -t * x[5] * c;
      WGT_MGH_J(i, 5) = c;
    }
  }
  return 0;
}

/* ---- 19. Osborne 2 (n = 11, m = 65) -----------------------------------------
 * f_i = y_i - (x1 exp(-t_i x5) + x2 exp(-(t_i - x9)^2 x6)
 *              + x3 exp(-(t_i - x10)^2 x7) + x4 exp(-(t_i - x11)^2 x8)),
 * t_i = (i - 1)/10; x0 = (1.3, 0.65, 0.65, 0.7, 0.6, 3, 5, 7, 2, 4.5, 5.5);
 * f = 4.01377...e-2. */
static void wgt_mgh_x0_osborne2(int n, double *x) {
  static const double s[11] = {1.3, 0.65, 0.65, 0.7, 0.6, 3, 5, 7, 2, 4.5, 5.5};
  (void)n;
  memcpy(x, s, sizeof s);
}
static const double wgt_mgh_osb2_y[65] = {
    1.366, 1.191, 1.112, 1.013, 0.991, 0.885, 0.831, 0.847, 0.786, 0.725, 0.746,
    0.679, 0.608, 0.655, 0.616, 0.606, 0.602, 0.626, 0.651, 0.724, 0.649, 0.649,
    0.694, 0.644, 0.624, 0.661, 0.612, 0.558, 0.533, 0.495, 0.500, 0.423, 0.395,
    0.375, 0.372, 0.391, 0.396, 0.405, 0.428, 0.429, 0.523, 0.562, 0.607, 0.653,
    0.672, 0.708, 0.633, 0.668, 0.645, 0.632, 0.591, 0.559, 0.597, 0.625, 0.739,
    0.710, 0.729, 0.720, 0.636, 0.581, 0.428, 0.292, 0.162, 0.098, 0.054};
static int wgt_mgh_osborne2(const wgt_mgh_instance *p, const double *x,
                            double *r, double *J) {
  int i, k;
  wgt_mgh__zero(p, r, J);
  for (i = 0; i < 65; i++) {
    double t = i / 10.0, e1 = exp(-t * x[4]), model = x[0] * e1;
    if (J) {
      WGT_MGH_J(i, 0) = -e1;
      WGT_MGH_J(i, 4) = t * x[0] * e1;
    }
    for (k = 0; k < 3; k++) { /* the Gaussians x2..x4, x6..x8, x9..x11 */
      double d = t - x[8 + k], e = exp(-d * d * x[5 + k]);
      model += x[1 + k] * e;
      if (J) {
        WGT_MGH_J(i, 1 + k) = -e;
        WGT_MGH_J(i, 5 + k) = x[1 + k] * e * d * d;
        WGT_MGH_J(i, 8 + k) = -2 * x[1 + k] * e * d * x[5 + k];
      }
    }
    r[i] = wgt_mgh_osb2_y[i] - model;
  }
  return 0;
}

/* ---- 20. Watson (2 <= n <= 31, m = 31) --------------------------------------
 * f_i = sum_{j=2..n} (j-1) x_j t_i^(j-2) - (sum_{j=1..n} x_j t_i^(j-1))^2 - 1,
 * t_i = i/29 for 1 <= i <= 29; f30 = x1, f31 = x2 - x1^2 - 1; x0 = 0;
 * f = 2.28767...e-3 (n = 6), 1.39976...e-6 (n = 9), 4.72238...e-10
 * (n = 12). */
static void wgt_mgh_x0_zero(int n, double *x) {
  memset(x, 0, sizeof(double) * (size_t)n);
}
static int wgt_mgh_watson(const wgt_mgh_instance *p, const double *x, double *r,
                          double *J) {
  int i, j, n = p->n;
  wgt_mgh__zero(p, r, J);
  for (i = 0; i < 29; i++) {
    double t = (i + 1) / 29.0, s1 = 0, s2 = 0, tp = 1;
    for (j = 1; j < n; j++) { /* s1 = sum (j-1) x_j t^(j-2), 1-based j */
      s1 += j * x[j] * tp;
      tp *= t;
    }
    tp = 1;
    for (j = 0; j < n; j++) {
      s2 += x[j] * tp;
      tp *= t;
    }
    r[i] = s1 - s2 * s2 - 1;
    if (J) {
      double tj = 1, tjm1 = 0; /* t^j and j t^(j-1), 0-based j */
      for (j = 0; j < n; j++) {
        WGT_MGH_J(i, j) = tjm1 - 2 * s2 * tj;
        tjm1 = (j + 1) * tj;
        tj *= t;
      }
    }
  }
  r[29] = x[0];
  r[30] = x[1] - x[0] * x[0] - 1;
  if (J) {
    WGT_MGH_J(29, 0) = 1;
    WGT_MGH_J(30, 0) = -2 * x[0];
    WGT_MGH_J(30, 1) = 1;
  }
  return 0;
}

/* ---- 21. Extended Rosenbrock (n even, m = n) --------------------------------
 * f_{2i-1} = 10 (x_{2i} - x_{2i-1}^2), f_{2i} = 1 - x_{2i-1};
 * x0 = (-1.2, 1, -1.2, 1, ...); f = 0 at (1, ..., 1). */
static void wgt_mgh_x0_ext_rosenbrock(int n, double *x) {
  int i;
  for (i = 0; i + 1 < n; i += 2) {
    x[i] = -1.2;
    x[i + 1] = 1;
  }
}
static int wgt_mgh_ext_rosenbrock(const wgt_mgh_instance *p, const double *x,
                                  double *r, double *J) {
  int i;
  wgt_mgh__zero(p, r, J);
  for (i = 0; i + 1 < p->n; i += 2) {
    r[i] = 10 * (x[i + 1] - x[i] * x[i]);
    r[i + 1] = 1 - x[i];
    if (J) {
      WGT_MGH_J(i, i) = -20 * x[i];
      WGT_MGH_J(i, i + 1) = 10;
      WGT_MGH_J(i + 1, i) = -1;
    }
  }
  return 0;
}

/* ---- 23. Penalty I (n variable, m = n + 1) ----------------------------------
 * f_i = sqrt(a) (x_i - 1) for i <= n, f_{n+1} = (sum x_j^2) - 1/4, a = 1e-5;
 * x0 = (1, 2, ..., n); f = 2.24997...e-5 (n = 4), 7.08765...e-5 (n = 10). */
static void wgt_mgh_x0_iota(int n, double *x) {
  int j;
  for (j = 0; j < n; j++) x[j] = j + 1;
}
static int wgt_mgh_penalty1(const wgt_mgh_instance *p, const double *x,
                            double *r, double *J) {
  const double sa = sqrt(1e-5);
  int j, n = p->n;
  double s = 0;
  wgt_mgh__zero(p, r, J);
  for (j = 0; j < n; j++) {
    r[j] = sa * (x[j] - 1);
    s += x[j] * x[j];
    if (J) {
      WGT_MGH_J(j, j) = sa;
      WGT_MGH_J(n, j) = 2 * x[j];
    }
  }
  r[n] = s - 0.25;
  return 0;
}

/* ---- 24. Penalty II (n variable, m = 2n) ------------------------------------
 * f1 = x1 - 0.2; f_i = sqrt(a) (exp(x_i/10) + exp(x_{i-1}/10) - y_i) for
 * 2 <= i <= n; f_i = sqrt(a) (exp(x_{i-n+1}/10) - exp(-1/10)) for
 * n < i < 2n; f_2n = (sum_j (n - j + 1) x_j^2) - 1; a = 1e-5,
 * y_i = exp(i/10) + exp((i-1)/10); x0 = (1/2, ..., 1/2);
 * f = 9.37629...e-6 (n = 4), 2.93660...e-4 (n = 10). */
static void wgt_mgh_x0_half(int n, double *x) {
  int j;
  for (j = 0; j < n; j++) x[j] = 0.5;
}
static int wgt_mgh_penalty2(const wgt_mgh_instance *p, const double *x,
                            double *r, double *J) {
  const double sa = sqrt(1e-5), em = exp(-0.1);
  int i, j, n = p->n;
  double s = 0;
  wgt_mgh__zero(p, r, J);
  r[0] = x[0] - 0.2;
  if (J) WGT_MGH_J(0, 0) = 1;
  for (i = 2; i <= n; i++) { /* 1-based i: x_i = x[i-1] */
    double y = exp(i / 10.0) + exp((i - 1) / 10.0);
    double a = exp(x[i - 1] / 10), b = exp(x[i - 2] / 10);
    r[i - 1] = sa * (a + b - y);
    if (J) {
      WGT_MGH_J(i - 1, i - 1) = sa * a / 10;
      WGT_MGH_J(i - 1, i - 2) = sa * b / 10;
    }
  }
  for (i = n + 1; i < 2 * n; i++) { /* x_{i-n+1} = x[i-n] */
    double a = exp(x[i - n] / 10);
    r[i - 1] = sa * (a - em);
    if (J) WGT_MGH_J(i - 1, i - n) = sa * a / 10;
  }
  for (j = 0; j < n; j++) {
    s += (n - j) * x[j] * x[j];
    if (J) WGT_MGH_J(2 * n - 1, j) = 2 * (n - j) * x[j];
  }
  r[2 * n - 1] = s - 1;
  return 0;
}

/* ---- 25. Variably dimensioned (n variable, m = n + 2) -----------------------
 * f_i = x_i - 1 for i <= n, f_{n+1} = sum_j j (x_j - 1),
 * f_{n+2} = (sum_j j (x_j - 1))^2; x0_j = 1 - j/n; f = 0 at (1, ..., 1). */
static void wgt_mgh_x0_vardim(int n, double *x) {
  int j;
  for (j = 0; j < n; j++) x[j] = 1 - (double)(j + 1) / n;
}
static int wgt_mgh_vardim(const wgt_mgh_instance *p, const double *x, double *r,
                          double *J) {
  int j, n = p->n;
  double s = 0;
  wgt_mgh__zero(p, r, J);
  for (j = 0; j < n; j++) {
    r[j] = x[j] - 1;
    s += (j + 1) * (x[j] - 1);
  }
  r[n] = s;
  r[n + 1] = s * s;
  if (J)
    for (j = 0; j < n; j++) {
      WGT_MGH_J(j, j) = 1;
      WGT_MGH_J(n, j) = j + 1;
      WGT_MGH_J(n + 1, j) = 2 * s * (j + 1);
    }
  return 0;
}

/* ---- 26. Trigonometric (n variable, m = n) ----------------------------------
 * f_i = n - sum_j cos x_j + i (1 - cos x_i) - sin x_i; x0 = (1/n, ..., 1/n);
 * f = 0 (the paper; x = 0 is one such point). Not in the paper, found
 * here for n = 10 and checked (gradient 0, Hessian positive definite):
 * local minima f = 2.79506...e-5 (where solvers end from x0) and
 * f = 4.21863...e-5. */
static void wgt_mgh_x0_trig(int n, double *x) {
  int j;
  for (j = 0; j < n; j++) x[j] = 1.0 / n;
}
static int wgt_mgh_trig(const wgt_mgh_instance *p, const double *x, double *r,
                        double *J) {
  int i, j, n = p->n;
  double sc = 0;
  wgt_mgh__zero(p, r, J);
  for (j = 0; j < n; j++) sc += cos(x[j]);
  for (i = 0; i < n; i++) {
    r[i] = n - sc + (i + 1) * (1 - cos(x[i])) - sin(x[i]);
    if (J) {
      for (j = 0; j < n; j++) WGT_MGH_J(i, j) = sin(x[j]);
      WGT_MGH_J(i, i) += (i + 1) * sin(x[i]) - cos(x[i]);
    }
  }
  return 0;
}

/* ---- 27. Brown almost-linear (n variable, m = n) ----------------------------
 * f_i = x_i + sum_j x_j - (n + 1) for i < n, f_n = (prod_j x_j) - 1;
 * x0 = (1/2, ..., 1/2); f = 0 at (a, ..., a, a^(1-n)) where
 * n a^n - (n+1) a^(n-1) + 1 = 0 (a = 1 among them), f = 1 at
 * (0, ..., 0, n + 1). */
static int wgt_mgh_brown_al(const wgt_mgh_instance *p, const double *x,
                            double *r, double *J) {
  int i, j, n = p->n;
  double s = 0, prod = 1;
  wgt_mgh__zero(p, r, J);
  for (j = 0; j < n; j++) {
    s += x[j];
    prod *= x[j];
  }
  for (i = 0; i + 1 < n; i++) {
    r[i] = x[i] + s - (n + 1);
    if (J) {
      for (j = 0; j < n; j++) WGT_MGH_J(i, j) = 1;
      WGT_MGH_J(i, i) = 2;
    }
  }
  r[n - 1] = prod - 1;
  if (J)
    for (j = 0; j < n; j++) { /* prod over k != j, without dividing */
      double q = 1;
      int k;
      for (k = 0; k < n; k++)
        if (k != j) q *= x[k];
      WGT_MGH_J(n - 1, j) = q;
    }
  return 0;
}

/* ---- 28. Discrete boundary value (n variable, m = n) ------------------------
 * f_i = 2 x_i - x_{i-1} - x_{i+1} + h^2 (x_i + t_i + 1)^3 / 2, h = 1/(n+1),
 * t_i = i h, x_0 = x_{n+1} = 0; x0_j = t_j (t_j - 1); f = 0. */
static void wgt_mgh_x0_tt1(int n, double *x) {
  int j;
  double h = 1.0 / (n + 1);
  for (j = 0; j < n; j++) {
    double t = (j + 1) * h;
    x[j] = t * (t - 1);
  }
}
static int wgt_mgh_dbv(const wgt_mgh_instance *p, const double *x, double *r,
                       double *J) {
  int i, n = p->n;
  double h = 1.0 / (n + 1);
  wgt_mgh__zero(p, r, J);
  for (i = 0; i < n; i++) {
    double t = (i + 1) * h, u = x[i] + t + 1;
    double lo = i > 0 ? x[i - 1] : 0, hi = i + 1 < n ? x[i + 1] : 0;
    r[i] = 2 * x[i] - lo - hi + h * h * u * u * u / 2;
    if (J) {
      WGT_MGH_J(i, i) = 2 + 1.5 * h * h * u * u;
      if (i > 0) WGT_MGH_J(i, i - 1) = -1;
      if (i + 1 < n) WGT_MGH_J(i, i + 1) = -1;
    }
  }
  return 0;
}

/* ---- 29. Discrete integral equation (n variable, m = n) ---------------------
 * f_i = x_i + h [(1 - t_i) sum_{j<=i} t_j (x_j + t_j + 1)^3
 *               + t_i sum_{j>i} (1 - t_j) (x_j + t_j + 1)^3] / 2,
 * h = 1/(n+1), t_i = i h; x0_j = t_j (t_j - 1); f = 0. */
static int wgt_mgh_die(const wgt_mgh_instance *p, const double *x, double *r,
                       double *J) {
  int i, j, n = p->n;
  double h = 1.0 / (n + 1);
  wgt_mgh__zero(p, r, J);
  for (i = 0; i < n; i++) {
    double ti = (i + 1) * h, s = 0;
    for (j = 0; j < n; j++) {
      double tj = (j + 1) * h, u = x[j] + tj + 1;
      double w = j <= i ? (1 - ti) * tj : ti * (1 - tj);
      s += w * u * u * u;
      if (J) WGT_MGH_J(i, j) = h * w * 1.5 * u * u;
    }
    r[i] = x[i] + h * s / 2;
    if (J) WGT_MGH_J(i, i) += 1;
  }
  return 0;
}

/* ---- 30. Broyden tridiagonal (n variable, m = n) ----------------------------
 * f_i = (3 - 2 x_i) x_i - x_{i-1} - 2 x_{i+1} + 1, x_0 = x_{n+1} = 0;
 * x0 = (-1, ..., -1); f = 0. */
static void wgt_mgh_x0_minus1(int n, double *x) {
  int j;
  for (j = 0; j < n; j++) x[j] = -1;
}
static int wgt_mgh_broyden_tri(const wgt_mgh_instance *p, const double *x,
                               double *r, double *J) {
  int i, n = p->n;
  wgt_mgh__zero(p, r, J);
  for (i = 0; i < n; i++) {
    double lo = i > 0 ? x[i - 1] : 0, hi = i + 1 < n ? x[i + 1] : 0;
    r[i] = (3 - 2 * x[i]) * x[i] - lo - 2 * hi + 1;
    if (J) {
      WGT_MGH_J(i, i) = 3 - 4 * x[i];
      if (i > 0) WGT_MGH_J(i, i - 1) = -1;
      if (i + 1 < n) WGT_MGH_J(i, i + 1) = -2;
    }
  }
  return 0;
}

/* ---- 31. Broyden banded (n variable, m = n) ---------------------------------
 * f_i = x_i (2 + 5 x_i^2) + 1 - sum_{j in J_i} x_j (1 + x_j),
 * J_i = {j != i : max(1, i - 5) <= j <= min(n, i + 1)};
 * x0 = (-1, ..., -1); f = 0. */
static int wgt_mgh_broyden_band(const wgt_mgh_instance *p, const double *x,
                                double *r, double *J) {
  int i, j, n = p->n;
  wgt_mgh__zero(p, r, J);
  for (i = 0; i < n; i++) {
    int lo = i - 5 > 0 ? i - 5 : 0, hi = i + 1 < n - 1 ? i + 1 : n - 1;
    double s = 0;
    for (j = lo; j <= hi; j++) {
      if (j == i) continue;
      s += x[j] * (1 + x[j]);
      if (J) WGT_MGH_J(i, j) = -(1 + 2 * x[j]);
    }
    r[i] = x[i] * (2 + 5 * x[i] * x[i]) + 1 - s;
    if (J) WGT_MGH_J(i, i) = 2 + 15 * x[i] * x[i];
  }
  return 0;
}

/* ---- 32. Linear function, full rank (n variable, m >= n) --------------------
 * f_i = x_i - (2/m) (sum_j x_j) - 1 for i <= n,
 * f_i = -(2/m) (sum_j x_j) - 1 for i > n; x0 = (1, ..., 1);
 * f = m - n at (-1, ..., -1). */
static void wgt_mgh_x0_ones(int n, double *x) {
  int j;
  for (j = 0; j < n; j++) x[j] = 1;
}
static int wgt_mgh_lin_full(const wgt_mgh_instance *p, const double *x,
                            double *r, double *J) {
  int i, j, n = p->n, m = p->m;
  double s = 0;
  wgt_mgh__zero(p, r, J);
  for (j = 0; j < n; j++) s += x[j];
  for (i = 0; i < m; i++) {
    r[i] = (i < n ? x[i] : 0) - 2.0 * s / m - 1;
    if (J) {
      for (j = 0; j < n; j++) WGT_MGH_J(i, j) = -2.0 / m;
      if (i < n) WGT_MGH_J(i, i) += 1;
    }
  }
  return 0;
}

/* ---- 33. Linear function, rank 1 (n variable, m >= n) -----------------------
 * f_i = i (sum_j j x_j) - 1; x0 = (1, ..., 1);
 * f = m (m - 1) / (2 (2m + 1)) where sum_j j x_j = 3 / (2m + 1). */
static int wgt_mgh_lin_rank1(const wgt_mgh_instance *p, const double *x,
                             double *r, double *J) {
  int i, j, n = p->n, m = p->m;
  double s = 0;
  wgt_mgh__zero(p, r, J);
  for (j = 0; j < n; j++) s += (j + 1) * x[j];
  for (i = 0; i < m; i++) {
    r[i] = (i + 1) * s - 1;
    if (J)
      for (j = 0; j < n; j++) WGT_MGH_J(i, j) = (double)(i + 1) * (j + 1);
  }
  return 0;
}

/* ---- 34. Linear function, rank 1 with zero columns and rows -----------------
 * f_1 = -1, f_i = (i - 1) (sum_{j=2..n-1} j x_j) - 1 for 2 <= i <= m - 1,
 * f_m = -1; x0 = (1, ..., 1); f = (m^2 + 3m - 6) / (2 (2m - 3)) where
 * sum_{j=2..n-1} j x_j = 3 / (2m - 3). */
static int wgt_mgh_lin_rank1z(const wgt_mgh_instance *p, const double *x,
                              double *r, double *J) {
  int i, j, n = p->n, m = p->m;
  double s = 0;
  wgt_mgh__zero(p, r, J);
  for (j = 1; j < n - 1; j++) s += (j + 1) * x[j];
  r[0] = -1;
  r[m - 1] = -1;
  for (i = 1; i < m - 1; i++) {
    r[i] = i * s - 1;
    if (J)
      for (j = 1; j < n - 1; j++) WGT_MGH_J(i, j) = (double)i * (j + 1);
  }
  return 0;
}

/* ---- 35. Chebyquad (n variable, m >= n; m = n here) -------------------------
 * f_i = (1/n) sum_j T_i(x_j) - integral_0^1 T_i, T_i the Chebyshev
 * polynomial shifted to [0, 1] (T_i(2x - 1)); the integral is 0 for odd i
 * and -1/(i^2 - 1) for even i; x0_j = j/(n + 1); f = 0 for n = m = 6, 7, 9,
 * f = 3.51687...e-3 (n = m = 8), 6.50395...e-3 (n = m = 10). Not in the
 * paper, found here for n = 10 and checked (gradient 0, Hessian positive
 * definite): a lower local minimum f = 4.77271...e-3 (the lowest of 2000
 * random starts in [0, 1]^10). */
static void wgt_mgh_x0_chebyquad(int n, double *x) {
  int j;
  for (j = 0; j < n; j++) x[j] = (double)(j + 1) / (n + 1);
}
static int wgt_mgh_chebyquad(const wgt_mgh_instance *p, const double *x,
                             double *r, double *J) {
  int i, j, n = p->n, m = p->m;
  wgt_mgh__zero(p, r, J);
  for (j = 0; j < n; j++) {
    /* T_k(y), T'_k(y) by the three-term recurrence, y = 2x - 1 */
    double y = 2 * x[j] - 1, t0 = 1, t1 = y, d0 = 0, d1 = 1;
    for (i = 0; i < m; i++) { /* row i is T_{i+1} */
      r[i] += t1 / n;
      if (J) WGT_MGH_J(i, j) = 2 * d1 / n;
      {
        double t2 = 2 * y * t1 - t0, d2 = 2 * t1 + 2 * y * d1 - d0;
        t0 = t1;
        t1 = t2;
        d0 = d1;
        d1 = d2;
      }
    }
  }
  for (i = 0; i < m; i++) {
    int k = i + 1;
    if (k % 2 == 0) r[i] += 1.0 / ((double)k * k - 1);
  }
  return 0;
}

#undef WGT_MGH_J

/* ---- the 46 instances ---------------------------------------------------- */

/* name, problem, n, m, x0, eval, nfstar, fstar, fstar_inf, fstar_extra.
 * Problems 32-34: f* = m - n, m (m - 1) / (2 (2m + 1)),
 * (m^2 + 3m - 6) / (2 (2m - 3)). */
/* clang-format off */
static const wgt_mgh_instance wgt_mgh_table[WGT_MGH_COUNT] = {
  {"rosenbrock", 1, 2, 2, wgt_mgh_x0_rosenbrock, wgt_mgh_rosenbrock,
   1, {0}, 0, 0},
  {"freudenstein_roth", 2, 2, 2, wgt_mgh_x0_froth, wgt_mgh_froth,
   2, {0, 48.9842}, 0, 0},
  {"powell_badly_scaled", 3, 2, 2, wgt_mgh_x0_powell_bs, wgt_mgh_powell_bs,
   1, {0}, 0, 0},
  {"brown_badly_scaled", 4, 2, 3, wgt_mgh_x0_brown_bs, wgt_mgh_brown_bs,
   1, {0}, 0, 0},
  {"beale", 5, 2, 3, wgt_mgh_x0_beale, wgt_mgh_beale, 1, {0}, 0, 0},
  {"jennrich_sampson", 6, 2, 10, wgt_mgh_x0_jennrich, wgt_mgh_jennrich,
   1, {124.362}, 0, 0},
  {"helical_valley", 7, 3, 3, wgt_mgh_x0_helical, wgt_mgh_helical,
   1, {0}, 0, 0},
  {"bard", 8, 3, 15, wgt_mgh_x0_bard, wgt_mgh_bard,
   2, {8.21487e-3, 17.4286}, 2u, 0},
  {"gaussian", 9, 3, 15, wgt_mgh_x0_gaussian, wgt_mgh_gaussian,
   1, {1.12793e-8}, 0, 0},
  {"meyer", 10, 3, 16, wgt_mgh_x0_meyer, wgt_mgh_meyer, 1, {87.9458}, 0, 0},
  {"gulf", 11, 3, 99, wgt_mgh_x0_gulf, wgt_mgh_gulf, 1, {0}, 0, 0},
  {"box3d", 12, 3, 10, wgt_mgh_x0_box, wgt_mgh_box, 1, {0}, 0, 0},
  {"powell_singular", 13, 4, 4, wgt_mgh_x0_powell_sing, wgt_mgh_powell_sing,
   1, {0}, 0, 0},
  {"wood", 14, 4, 6, wgt_mgh_x0_wood, wgt_mgh_wood, 1, {0}, 0, 0},
  {"kowalik_osborne", 15, 4, 11, wgt_mgh_x0_kowalik, wgt_mgh_kowalik,
   2, {3.07505e-4, 1.02734e-3}, 2u, 0},
  {"brown_dennis", 16, 4, 20, wgt_mgh_x0_brown_dennis, wgt_mgh_brown_dennis,
   1, {85822.2}, 0, 0},
  {"osborne1", 17, 5, 33, wgt_mgh_x0_osborne1, wgt_mgh_osborne1,
   1, {5.46489e-5}, 0, 0},
  {"biggs_exp6", 18, 6, 13, wgt_mgh_x0_biggs, wgt_mgh_biggs,
   2, {5.65565e-3, 0}, 0, 0},
  {"osborne2", 19, 11, 65, wgt_mgh_x0_osborne2, wgt_mgh_osborne2,
   1, {4.01377e-2}, 0, 0},
  {"watson6", 20, 6, 31, wgt_mgh_x0_zero, wgt_mgh_watson,
   1, {2.28767e-3}, 0, 0},
  {"watson9", 20, 9, 31, wgt_mgh_x0_zero, wgt_mgh_watson,
   1, {1.39976e-6}, 0, 0},
  {"watson12", 20, 12, 31, wgt_mgh_x0_zero, wgt_mgh_watson,
   1, {4.72238e-10}, 0, 0},
  {"ext_rosenbrock10", 21, 10, 10, wgt_mgh_x0_ext_rosenbrock,
   wgt_mgh_ext_rosenbrock,
   1, {0}, 0, 0},
  {"ext_powell12", 22, 12, 12, wgt_mgh_x0_powell_sing, wgt_mgh_powell_sing,
   1, {0}, 0, 0},
  {"penalty1_4", 23, 4, 5, wgt_mgh_x0_iota, wgt_mgh_penalty1,
   1, {2.24997e-5}, 0, 0},
  {"penalty1_10", 23, 10, 11, wgt_mgh_x0_iota, wgt_mgh_penalty1,
   1, {7.08765e-5}, 0, 0},
  {"penalty2_4", 24, 4, 8, wgt_mgh_x0_half, wgt_mgh_penalty2,
   1, {9.37629e-6}, 0, 0},
  {"penalty2_10", 24, 10, 20, wgt_mgh_x0_half, wgt_mgh_penalty2,
   1, {2.93660e-4}, 0, 0},
  {"vardim10", 25, 10, 12, wgt_mgh_x0_vardim, wgt_mgh_vardim, 1, {0}, 0, 0},
  {"trig10", 26, 10, 10, wgt_mgh_x0_trig, wgt_mgh_trig,
   3, {0, 2.79506e-5, 4.21863e-5}, 0, 6u},
  {"brown_almost_linear10", 27, 10, 10, wgt_mgh_x0_half, wgt_mgh_brown_al,
   2, {0, 1}, 0, 0},
  {"discrete_bv10", 28, 10, 10, wgt_mgh_x0_tt1, wgt_mgh_dbv, 1, {0}, 0, 0},
  {"discrete_ie10", 29, 10, 10, wgt_mgh_x0_tt1, wgt_mgh_die, 1, {0}, 0, 0},
  {"broyden_tri10", 30, 10, 10, wgt_mgh_x0_minus1, wgt_mgh_broyden_tri,
   1, {0}, 0, 0},
  {"broyden_band10", 31, 10, 10, wgt_mgh_x0_minus1, wgt_mgh_broyden_band,
   1, {0}, 0, 0},
  {"linear_full5_10", 32, 5, 10, wgt_mgh_x0_ones, wgt_mgh_lin_full,
   1, {5}, 0, 0},
  {"linear_full5_50", 32, 5, 50, wgt_mgh_x0_ones, wgt_mgh_lin_full,
   1, {45}, 0, 0},
  {"linear_rank1_5_10", 33, 5, 10, wgt_mgh_x0_ones, wgt_mgh_lin_rank1,
   1, {90.0 / 42}, 0, 0},
  {"linear_rank1_5_50", 33, 5, 50, wgt_mgh_x0_ones, wgt_mgh_lin_rank1,
   1, {2450.0 / 202}, 0, 0},
  {"linear_rank1z_5_10", 34, 5, 10, wgt_mgh_x0_ones, wgt_mgh_lin_rank1z,
   1, {124.0 / 34}, 0, 0},
  {"linear_rank1z_5_50", 34, 5, 50, wgt_mgh_x0_ones, wgt_mgh_lin_rank1z,
   1, {2644.0 / 194}, 0, 0},
  {"chebyquad6", 35, 6, 6, wgt_mgh_x0_chebyquad, wgt_mgh_chebyquad,
   1, {0}, 0, 0},
  {"chebyquad7", 35, 7, 7, wgt_mgh_x0_chebyquad, wgt_mgh_chebyquad,
   1, {0}, 0, 0},
  {"chebyquad8", 35, 8, 8, wgt_mgh_x0_chebyquad, wgt_mgh_chebyquad,
   1, {3.51687e-3}, 0, 0},
  {"chebyquad9", 35, 9, 9, wgt_mgh_x0_chebyquad, wgt_mgh_chebyquad,
   1, {0}, 0, 0},
  {"chebyquad10", 35, 10, 10, wgt_mgh_x0_chebyquad, wgt_mgh_chebyquad,
   2, {6.50395e-3, 4.77271e-3}, 0, 2u},
};
/* clang-format on */

/* s * x0 (s * (1, ..., 1) where x0 = 0 and s != 1, as MINPACK does). */
WGT_MGH_FN void wgt_mgh_start(const wgt_mgh_instance *p, double s, double *x) {
  int j, zero = 1;
  p->start(p->n, x);
  for (j = 0; j < p->n; j++)
    if (x[j] != 0) zero = 0;
  for (j = 0; j < p->n; j++) x[j] = (zero && s != 1) ? s : s * x[j];
}

/* f = sum r_i^2 at x (the paper's f); returns -1 where eval fails. */
WGT_MGH_FN double wgt_mgh_f(const wgt_mgh_instance *p, const double *x) {
  double r[WGT_MGH_MAXM], f = 0;
  int i;
  if (p->eval(p, x, r, NULL)) return -1;
  for (i = 0; i < p->m; i++) f += r[i] * r[i];
  return f;
}

/* ---- as a wg_lm_problem -------------------------------------------------- */

typedef struct wgt_mgh_lm {
  wg_lm_block block;
  int vars[WGT_MGH_MAXN];
  wg_lm_problem problem;
} wgt_mgh_lm;

static int wgt_mgh__block_eval(const double *xb, double *r, double *J,
                               void *user) {
  const wgt_mgh_instance *p = (const wgt_mgh_instance *)user;
  return p->eval(p, xb, r, J);
}

/* One dense block of all m residuals over the n variables; analytic = 1:
 * the Jacobian above, 0: the library's finite differences. The problem
 * points into *out (keep it in place while solving). */
WGT_MGH_FN void wgt_mgh_problem(const wgt_mgh_instance *p, int analytic,
                                wgt_mgh_lm *out) {
  int j;
  memset(out, 0, sizeof *out);
  for (j = 0; j < p->n; j++) out->vars[j] = j;
  out->block.num_residuals = p->m;
  out->block.num_vars = p->n;
  out->block.vars = out->vars;
  out->block.eval = wgt_mgh__block_eval;
  out->block.user = (void *)p;
  out->block.has_jacobian = analytic ? 1 : 0;
  out->problem.num_vars = p->n;
  out->problem.num_blocks = 1;
  out->problem.blocks = &out->block;
}

/* ---- reference points ------------------------------------------------------
 * Minimisers not known in closed form: the digits of a long solve (the lm
 * section, analytic Jacobian, step test 1e-16 only, up to 2e5 iterations,
 * from x0 unless said; every one is checked in tests/test_lm_mgh.c). */
typedef struct wgt_mgh_ref {
  const char *name;
  int k; /* index into fstar */
  double x[WGT_MGH_MAXN];
} wgt_mgh_ref;

static const wgt_mgh_ref wgt_mgh_refs[] = {
    {"bard", 0, {0.082410559749788934, 1.1330360920297218, 2.3436951786425371}},
    {"gaussian", 0, {0.39895613783876283, 1.0000190844878665, 0}},
    {"meyer",
     0,
     {0.0056096364710816402, 6181.3463462784102, 345.22363462386858}},
    {"kowalik_osborne",
     0,
     {0.19280693457903789, 0.19128232873436712, 0.12305650692632092,
      0.13606233068379486}},
    {"brown_dennis",
     0,
     {-11.594439899463605, 13.203630049804413, -0.40343952740978883,
      0.23677876165319503}},
    {"osborne1",
     0,
     {0.37541005208137135, 1.9358469097221094, -1.4646871336038663,
      0.012867534633996749, 0.022122699673778761}},
    /* the saddle: from (1.7114, 17.6832, 1.16314, 5.18656, 1.7114, 1.16314) */
    {"biggs_exp6",
     0,
     {1.7114159947195877, 17.683198180949066, 1.1631436609188925,
      5.1865615519934547, 1.7114159947195877, 1.1631436609188925}},
    {"osborne2",
     0,
     {1.3099771546273007, 0.43155379460298898, 0.633661698960724,
      0.59943053478591635, 0.75418322632801138, 0.90428857985963373,
      1.3658118352370283, 4.8236988172271564, 2.3986848661317546,
      4.5688745976676719, 5.6753414705806415}},
    {"watson6",
     0,
     {-0.015725086401446223, 1.0124348693691112, -0.23299162595674835,
      1.2604300877997037, -1.5137289227224227, 0.99299643243121982}},
    {"watson9",
     0,
     {-1.5307036807779756e-05, 0.9997897039360053, 0.014763963510782109,
      0.14634233008216668, 1.0008210954282459, -2.6177311238557266,
      4.1044031446484537, -3.1436122664266675, 1.0526264050188792}},
    {"watson12",
     0,
     {-6.6380604631953446e-09, 1.0000016441178614, -0.00056393221020566891,
      0.34782054050082589, -0.15673150406426548, 1.05281517703587,
      -3.2472711529073632, 7.2884348968199211, -10.27184823988919,
      9.074113645947957, -4.541375466195297, 1.0120118884587457}},
    {"penalty2_4",
     0,
     {0.19999933335038078, 0.19131670677524754, 0.4801014797577583,
      0.51884540831073045}},
    {"penalty2_10",
     0,
     {0.19998360519734376, 0.010350648189222366, 0.019604933524237301,
      0.032089066164688866, 0.049932675666194616, 0.076513992353498636,
      0.11862406816981226, 0.19214486356632873, 0.34732056236387493,
      0.36916444557181338}},
    {"trig10",
     1,
     {0.055150904100958124, 0.056840616921677294, 0.058764001897810531,
      0.060990608802336116, 0.063626213855712016, 0.066843179634293703,
      0.20816151838647887, 0.16436309552136272, 0.085006896445698768,
      0.091431451931146601}},
    /* from 10 x0 */
    {"trig10",
     2,
     {0.053912924926419588, 0.055496590915025783, 0.057285880448874997,
      0.059336644939976556, 0.06173012662838713, 0.25788600469321782,
      0.068114181548540625, 0.07262293051292211, 0.078461598706463617,
      0.083753857442534579}},
    {"discrete_bv10",
     0,
     {-0.043164982518764883, -0.081577156535386913, -0.11448571438052932,
      -0.14097357686259671, -0.15990869618198317, -0.16987720231277495,
      -0.16908998378120838, -0.15524953522183185, -0.12535589167893502,
      -0.075416533685892101}},
    {"discrete_ie10",
     0,
     {-0.043164982518764876, -0.081577156535386885, -0.11448571438052925,
      -0.14097357686259668, -0.15990869618198311, -0.16987720231277495,
      -0.16908998378120835, -0.15524953522183182, -0.12535589167893496,
      -0.075416533685892018}},
    {"broyden_tri10",
     0,
     {-0.57072213201122479, -0.68180694998427505, -0.70221007601766006,
      -0.7055106298950804, -0.7049061557287436, -0.70149660702985117,
      -0.69188932235479828, -0.66579651440585375, -0.59603510902636569,
      -0.41641225752869332}},
    {"broyden_band10",
     0,
     {-0.42830286358725028, -0.47659642435629024, -0.5196524636468618,
      -0.55809932483218094, -0.5925061568294574, -0.62450368219946795,
      -0.62323947144059111, -0.62139384179657353, -0.62045359665908739,
      -0.58646927072043509}},
    {"chebyquad6",
     0,
     {0.066876590946089706, 0.36668229924164764, 0.28874067311944424,
      0.71125932688055571, 0.63331770075835236, 0.93312340905391022}},
    {"chebyquad7",
     0,
     {0.058069149620975473, 0.33804409474004621, 0.23517161235742159, 0.5,
      0.76482838764257843, 0.66195590525995385, 0.94193085037902446}},
    {"chebyquad8",
     0,
     {0.043152760180443811, 0.26632870688238752, 0.19309084041901528,
      0.5000000009854062, 0.49999999901459374, 0.80690915958098475,
      0.73367129311761248, 0.95684723981955599}},
    {"chebyquad9",
     0,
     {0.044205346135782767, 0.23561910847106007, 0.19949067230988093,
      0.41604690789259796, 0.50000000000000011, 0.58395309210740198,
      0.80050932769011895, 0.76438089152894007, 0.95579465386421725}},
    {"chebyquad10",
     0,
     {0.059619900535842631, 0.16670828183590899, 0.23917065894265188,
      0.39888429230365396, 0.39888429230847683, 0.60111570769152323,
      0.60111570769634604, 0.76082934105734812, 0.83329171816409109,
      0.94038009946415735}},
    /* from 10 x0 */
    {"chebyquad10",
     1,
     {0.074748166241297181, 0.17151817693801197, 0.35964645049974542,
      0.28643415271169992, 0.61673833937138312, 0.79981080156725559,
      0.47075052296960102, 0.61673833063289152, 0.96700662696481277,
      0.84485464214872474}},
};

/* Root of a continuous g on [a, b] with g(a) < 0 < g(b), by bisection to
 * the last bit. */
static double wgt_mgh__bisect(double (*g)(double, const void *), const void *u,
                              double a, double b) {
  int it;
  for (it = 0; it < 400; it++) {
    double c = 0.5 * (a + b);
    if (c <= a || c >= b) break;
    if (g(c, u) < 0)
      a = c;
    else
      b = c;
  }
  return 0.5 * (a + b);
}
/* Powell badly scaled on x1 x2 = 1e-4: exp(-x1) + exp(-1e-4/x1) - 1.0001 */
static double wgt_mgh__g_pbs(double x1, const void *u) {
  (void)u;
  return exp(-x1) + exp(-1e-4 / x1) - 1.0001;
}
/* Jennrich-Sampson on x1 = x2 = a: -(1/4) d/da of sum (2 + 2i - 2 e^(ia))^2 */
static double wgt_mgh__g_js(double a, const void *u) {
  const wgt_mgh_instance *p = (const wgt_mgh_instance *)u;
  double s = 0;
  int i;
  for (i = 1; i <= p->m; i++) s -= i * exp(i * a) * (1 + i - exp(i * a));
  return s;
}
/* Penalty I on x_j = c: (1/2n) d/dc of a n (c-1)^2 + (n c^2 - 1/4)^2 */
static double wgt_mgh__g_p1(double c, const void *u) {
  const wgt_mgh_instance *p = (const wgt_mgh_instance *)u;
  return 1e-5 * (c - 1) + 2 * c * (p->n * c * c - 0.25);
}

#define WGT_MGH_REF_NONE 0
#define WGT_MGH_REF_CLOSED 1 /* closed form, or a 1-D reduction bisected */
#define WGT_MGH_REF_SOLVED 2 /* digits of a long solve (wgt_mgh_refs) */
#define WGT_MGH_REF_LIMIT 3  /* on the ray to infinity, at scale `far` */

/* A point x where p attains fstar[k] (for fstar_inf values: a point at
 * scale `far`, e.g. 1e10, on the ray along which it is approached); the
 * kind, or WGT_MGH_REF_NONE. */
WGT_MGH_FN int wgt_mgh_reference(const wgt_mgh_instance *p, int k, double far,
                                 double *x) {
  int j, n = p->n, m = p->m;
  size_t q;
  for (j = 0; j < n; j++) x[j] = 0;
  for (q = 0; q < sizeof wgt_mgh_refs / sizeof wgt_mgh_refs[0]; q++)
    if (wgt_mgh_refs[q].k == k && !strcmp(wgt_mgh_refs[q].name, p->name)) {
      memcpy(x, wgt_mgh_refs[q].x, sizeof(double) * (size_t)n);
      return WGT_MGH_REF_SOLVED;
    }
  switch (p->problem) {
  case 1:
  case 14:
  case 21:
  case 25:
    for (j = 0; j < n; j++) x[j] = 1; /* (1, ..., 1) */
    return WGT_MGH_REF_CLOSED;
  case 2:
    if (k == 0) {
      x[0] = 5;
      x[1] = 4;
    } else { /* x1 = -(a + b)/2 leaves (a - b)^2/2, a - b = 16 + 12y + 4y^2
                - 2y^3, stationary at 3y^2 - 4y - 6 = 0 */
      double y = (2 - sqrt(22.0)) / 3;
      double a = -13 + ((5 - y) * y - 2) * y, b = -29 + ((y + 1) * y - 14) * y;
      x[0] = -(a + b) / 2;
      x[1] = y;
    }
    return WGT_MGH_REF_CLOSED;
  case 3:
    x[0] = wgt_mgh__bisect(wgt_mgh__g_pbs, p, 1e-6, 1e-4);
    x[1] = 1e-4 / x[0];
    return WGT_MGH_REF_CLOSED;
  case 4:
    x[0] = 1e6;
    x[1] = 2e-6;
    return WGT_MGH_REF_CLOSED;
  case 5:
    x[0] = 3;
    x[1] = 0.5;
    return WGT_MGH_REF_CLOSED;
  case 6:
    x[0] = x[1] = wgt_mgh__bisect(wgt_mgh__g_js, p, 0.2, 0.3);
    return WGT_MGH_REF_CLOSED;
  case 7: x[0] = 1; return WGT_MGH_REF_CLOSED;
  case 8: /* k = 1: u/(v x2 + w x3) -> 0, x1 = mean of y */
    if (k != 1) return WGT_MGH_REF_NONE;
    for (j = 0; j < 15; j++) x[0] += wgt_mgh_bard_y[j] / 15;
    x[1] = x[2] = -far;
    return WGT_MGH_REF_LIMIT;
  case 11:
    x[0] = 50;
    x[1] = 25;
    x[2] = 1.5;
    return WGT_MGH_REF_CLOSED;
  case 12:
    x[0] = 1;
    x[1] = 10;
    x[2] = 1;
    return WGT_MGH_REF_CLOSED;
  case 13:
  case 22: return WGT_MGH_REF_CLOSED; /* the origin */
  case 15: /* k = 1: x = (s, x2, s b, s c), s -> inf: the model tends to
              (u^2 + u x2) / (b u + c); (x2, b, c) from a long solve of that
              limit */
    if (k != 1) return WGT_MGH_REF_NONE;
    x[0] = far;
    x[1] = -14.075883400603308;
    x[2] = -45.257191739323012 * far;
    x[3] = -28.231496899087819 * far;
    return WGT_MGH_REF_LIMIT;
  case 18:
    if (k != 1) return WGT_MGH_REF_NONE;
    x[0] = 1;
    x[1] = 10;
    x[2] = 1;
    x[3] = 5;
    x[4] = 4;
    x[5] = 3;
    return WGT_MGH_REF_CLOSED;
  case 23: {
    double c = wgt_mgh__bisect(wgt_mgh__g_p1, p, 0, 1);
    for (j = 0; j < n; j++) x[j] = c;
    return WGT_MGH_REF_CLOSED;
  }
  case 26: return k == 0 ? WGT_MGH_REF_CLOSED : WGT_MGH_REF_NONE; /* x = 0 */
  case 27:
    for (j = 0; j < n; j++) x[j] = k == 0 ? 1 : 0;
    if (k == 1) x[n - 1] = n + 1;
    return WGT_MGH_REF_CLOSED;
  case 32:
    for (j = 0; j < n; j++) x[j] = -1;
    return WGT_MGH_REF_CLOSED;
  case 33:
    x[0] = 3.0 / (2 * m + 1); /* sum j x_j = 3/(2m + 1) */
    return WGT_MGH_REF_CLOSED;
  case 34:
    x[1] = 1.5 / (2 * m - 3); /* sum_{j=2..n-1} j x_j = 3/(2m - 3) */
    return WGT_MGH_REF_CLOSED;
  default: return WGT_MGH_REF_NONE;
  }
}

/* ---- one solve and the "reaches f*" criterion ------------------------------
 * A run reaches f* when its final f = 2 * final_cost (the paper's f) is
 *   f <= 1e-10                     for a listed f*_k = 0, or
 *   |f - f*_k| <= 1e-4 f*_k        for a listed f*_k > 0,
 * for some k (paper values and the fstar_extra local minima alike). The
 * 1e-4 is 10 times the rounding of the published 6 digits; 1e-10 is a
 * residual norm of 1e-5 on problems whose residuals are O(1) at x0 (Brown
 * badly scaled: 1e6). */
WGT_MGH_FN int wgt_mgh_reached(const wgt_mgh_instance *p, double f,
                               int *which) {
  int k;
  if (which) *which = -1;
  if (!(f >= 0)) return 0;
  for (k = 0; k < p->nfstar; k++) {
    double fs = p->fstar[k];
    if (fs == 0 ? f <= 1e-10 : fabs(f - fs) <= 1e-4 * fs) {
      if (which) *which = k;
      return 1;
    }
  }
  return 0;
}

typedef struct wgt_mgh_outcome {
  wg_status status; /* of wg_lm_solve */
  wg_lm_report rep;
  double f;    /* 2 * final_cost, or -1 when the solve failed */
  int reached; /* wgt_mgh_reached */
  int which;   /* the fstar reached, or -1 */
} wgt_mgh_outcome;

/* wg_lm_solve from scale * x0 (wgt_mgh_start), analytic or FD Jacobian,
 * default options except max_iterations. */
WGT_MGH_FN void wgt_mgh_solve(const wgt_mgh_instance *p, double scale,
                              int analytic, int max_iterations,
                              wgt_mgh_outcome *out, double *x_out) {
  wgt_mgh_lm L;
  wg_lm_options o;
  wg_error e;
  double x[WGT_MGH_MAXN];
  memset(out, 0, sizeof *out);
  memset(&o, 0, sizeof o);
  o.max_iterations = max_iterations;
  wgt_mgh_start(p, scale, x);
  wgt_mgh_problem(p, analytic, &L);
  out->status = wg_lm_solve(&L.problem, x, &o, &out->rep, &e);
  out->f = out->status == WG_OK ? 2 * out->rep.final_cost : -1;
  out->reached = wgt_mgh_reached(p, out->f, &out->which);
  if (x_out) memcpy(x_out, x, sizeof(double) * (size_t)p->n);
}

WGT_MGH_FN const char *wgt_mgh_stop_name(wg_lm_stop s) {
  switch (s) {
  case WG_LM_STOP_GRADIENT: return "GRADIENT";
  case WG_LM_STOP_STEP: return "STEP";
  case WG_LM_STOP_COST: return "COST";
  case WG_LM_STOP_MAX_ITERATIONS: return "MAX_ITERATIONS";
  case WG_LM_STOP_CALLBACK: return "CALLBACK";
  case WG_LM_STOP_LAMBDA: return "LAMBDA";
  default: return "NONE";
  }
}

#endif /* WGT_MGH_H */
