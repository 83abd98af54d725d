/* The 27 NIST StRD nonlinear regression problems (../shared/data/nist),
 * each from both of its starting points, solved by the lm section with
 * analytic Jacobians of the models exactly as NIST writes them.
 *
 * Score per run (NIST's "log relative error"): LRE = -log10(|b - c| / |c|)
 * for every parameter b against its certified value c and for the residual
 * sum of squares, capped at the number of certified digits; a run passes
 * when the smallest of them is >= 6. Each run is a named case
 * (nist_NAME_startK); a run that misses is a failure unless its name is in
 * the fixed list below, and a listed run that passes is a failure too.
 *
 * The models are evaluated in long double, the Lanczos ones in
 * double-double from the data's exact decimals, so that the residuals
 * handed to the solver are correct to double precision even where they
 * are tiny (Lanczos1: residuals near 1e-13 against data near 1); the
 * solver itself works in double. */
/* Expected failures: none. Every one of the 54 runs reaches LRE 6 with the
 * present solver in every build variant (measured: LRE 7.41-11.00, mean
 * 10.59). A run that falls short later is listed here by name, e.g.
 *   #define WGT_EXPECTED_FAILURES "nist_MGH10_start1",
 * with its figure in docs/PERFORMANCE.md. */
#define WGT_EXPECTED_FAILURES /* none */
#include "wgtest.h"

#define NIST_MAXP 9
#define NIST_MAXN 300

typedef struct nist_set {
  char name[32];
  int p, n, ncols;           /* parameters, observations, predictor columns */
  double start[2][NIST_MAXP];
  double cert[NIST_MAXP];
  int cert_digits[NIST_MAXP];
  double rss;
  int rss_digits;
  long double y[NIST_MAXN], x1[NIST_MAXN], x2[NIST_MAXN];
  double ydd[NIST_MAXN][2], xdd[NIST_MAXN][2]; /* exact to ~1e-32 */
} nist_set;

typedef struct nist_obs {
  int model;
  long double y, x1, x2;
  double ydd[2], xdd[2];
} nist_obs;

/* ---- double-double arithmetic (Dekker 1971; Knuth TAOCP 4.2.2), for the
 * Lanczos models, whose residuals (near 1e-13 in Lanczos1) need the model
 * to about 1e-20: y and x are read exactly from their decimals. ---- */
typedef struct dd {
  double hi, lo;
} dd;
static dd dd_quick(double a, double b) {
  dd r;
  r.hi = a + b;
  r.lo = b - (r.hi - a);
  return r;
}
static dd dd_add(dd a, dd b) {
  double s = a.hi + b.hi, bb = s - a.hi;
  double e = (a.hi - (s - bb)) + (b.hi - bb);
  return dd_quick(s, e + a.lo + b.lo);
}
static dd dd_mul(dd a, dd b) {
  double p = a.hi * b.hi, e = fma(a.hi, b.hi, -p);
  return dd_quick(p, e + a.hi * b.lo + a.lo * b.hi);
}
static dd dd_of(double a) {
  dd r;
  r.hi = a;
  r.lo = 0;
  return r;
}
/* a / n for a small integer n: quotient, exact remainder, correction */
static dd dd_div_int(dd a, int n) {
  double q = a.hi / n, rem = fma(-q, (double)n, a.hi);
  return dd_quick(q, (rem + a.lo) / n);
}
/* exp by reduction a = k ln2 + r, r / 2^10, Taylor to r^10, 10 squarings */
static dd dd_exp(dd a) {
  static const dd ln2 = {6.931471805599452862e-01, 2.319046813846299558e-17};
  double k = floor(a.hi / ln2.hi + 0.5);
  dd r = dd_add(a, dd_mul(dd_of(-k), ln2)), term, sum;
  int i;
  r.hi = ldexp(r.hi, -10);
  r.lo = ldexp(r.lo, -10);
  sum = dd_of(1.0);
  term = dd_of(1.0);
  for (i = 1; i <= 10; i++) {
    term = dd_div_int(dd_mul(term, r), i);
    sum = dd_add(sum, term);
  }
  for (i = 0; i < 10; i++) sum = dd_mul(sum, sum);
  sum.hi = ldexp(sum.hi, (int)k);
  sum.lo = ldexp(sum.lo, (int)k);
  return sum;
}
/* A decimal like 2.513400000000E+00 exactly as hi + lo: the digits form an
 * integer M < 2^53 and x = M / 10^e (or M 10^e) with 10^e exact. Returns 0
 * when the decimal does not fit (then the caller keeps long double). */
static int dd_from_decimal(const char *s, double out[2]) {
  double M = 0, p10 = 1, q, rem;
  int digits = 0, frac = 0, seen_dot = 0, e = 0, neg = 0, k;
  while (*s == ' ' || *s == '\t') s++;
  if (*s == '-' || *s == '+') neg = *s++ == '-';
  for (; (*s >= '0' && *s <= '9') || *s == '.'; s++) {
    if (*s == '.') { seen_dot = 1; continue; }
    M = M * 10 + (*s - '0');
    if (M > 0) digits++;
    if (seen_dot) frac++;
  }
  if (*s == 'E' || *s == 'e') e = atoi(s + 1);
  e -= frac;
  if (digits > 15 || e > 22 || e < -22) return 0;
  for (k = 0; k < (e < 0 ? -e : e); k++) p10 *= 10;
  if (e >= 0) {
    out[0] = M * p10; /* exact: both integers, product < 2^53 checked */
    out[1] = fma(M, p10, -out[0]);
  } else {
    q = M / p10;
    rem = fma(-q, p10, M); /* exact remainder */
    out[0] = q;
    out[1] = rem / p10;
  }
  if (neg) { out[0] = -out[0]; out[1] = -out[1]; }
  return 1;
}

enum {
  M_MISRA1A, M_CHWIRUT, M_LANCZOS, M_GAUSS, M_DANWOOD, M_MISRA1B, M_KIRBY2,
  M_CUBIC, M_NELSON, M_MGH17, M_MISRA1C, M_MISRA1D, M_ROSZMAN1, M_ENSO,
  M_MGH09, M_RAT42, M_MGH10, M_ECKERLE4, M_RAT43, M_BENNETT5
};

static const struct { const char *name; int model; } nist_files[] = {
    {"Misra1a", M_MISRA1A},  {"Chwirut2", M_CHWIRUT}, {"Chwirut1", M_CHWIRUT},
    {"Lanczos3", M_LANCZOS}, {"Gauss1", M_GAUSS},     {"Gauss2", M_GAUSS},
    {"DanWood", M_DANWOOD},  {"Misra1b", M_MISRA1B},  {"Kirby2", M_KIRBY2},
    {"Hahn1", M_CUBIC},      {"Nelson", M_NELSON},    {"MGH17", M_MGH17},
    {"Lanczos1", M_LANCZOS}, {"Lanczos2", M_LANCZOS}, {"Gauss3", M_GAUSS},
    {"Misra1c", M_MISRA1C},  {"Misra1d", M_MISRA1D},  {"Roszman1", M_ROSZMAN1},
    {"ENSO", M_ENSO},        {"MGH09", M_MGH09},      {"Thurber", M_CUBIC},
    {"BoxBOD", M_MISRA1A},   {"Rat42", M_RAT42},      {"MGH10", M_MGH10},
    {"Eckerle4", M_ECKERLE4}, {"Rat43", M_RAT43},     {"Bennett5", M_BENNETT5}};
#define NIST_NUM ((int)(sizeof nist_files / sizeof nist_files[0]))

/* Significant digits of a number written like 1.9280693458E-01. */
static int nist_digits(const char *tok) {
  int d = 0, started = 0;
  for (; *tok && *tok != 'E' && *tok != 'e' && *tok != ' '; tok++) {
    if (*tok >= '0' && *tok <= '9') {
      if (*tok != '0') started = 1;
      if (started) d++;
    }
  }
  return d;
}

static int nist_read(const char *path, nist_set *s) {
  FILE *f = fopen(path, "r");
  char line[512];
  int lineno = 0, d0 = 0, d1 = 0;
  if (!f) return 0;
  memset(s, 0, sizeof *s);
  while (fgets(line, sizeof line, f)) {
    int k;
    char t1[64], t2[64], t3[64];
    lineno++;
    if (strstr(line, "Data") && strstr(line, "(lines"))
      sscanf(strstr(line, "(lines"), "(lines %d to %d)", &d0, &d1);
    if (sscanf(line, " b%d = %63s %63s %63s", &k, t1, t2, t3) == 4 &&
        k >= 1 && k <= NIST_MAXP) {
      s->start[0][k - 1] = strtod(t1, NULL);
      s->start[1][k - 1] = strtod(t2, NULL);
      s->cert[k - 1] = strtod(t3, NULL);
      s->cert_digits[k - 1] = nist_digits(t3);
      if (k > s->p) s->p = k;
    }
    if (strncmp(line, "Residual Sum of Squares:", 24) == 0) {
      sscanf(line + 24, "%63s", t1);
      s->rss = strtod(t1, NULL);
      s->rss_digits = nist_digits(t1);
    }
    if (d0 > 0 && lineno >= d0 && lineno <= d1 && s->n < NIST_MAXN) {
      /* read as long double: the data's decimals are not doubles */
      long double a, b, c;
      char *p0 = line, *p1, *tok_a = line, *tok_b;
      int got = 0;
      a = strtold(p0, &p1);
      tok_b = p1;
      if (p1 != p0) {
        got++;
        b = strtold(p0 = p1, &p1);
        if (p1 != p0) {
          got++;
          c = strtold(p0 = p1, &p1);
          if (p1 != p0) got++;
        }
      }
      if (got >= 2) {
        if (!dd_from_decimal(tok_a, s->ydd[s->n])) {
          s->ydd[s->n][0] = (double)a;
          s->ydd[s->n][1] = (double)(a - (long double)s->ydd[s->n][0]);
        }
        if (!dd_from_decimal(tok_b, s->xdd[s->n])) {
          s->xdd[s->n][0] = (double)b;
          s->xdd[s->n][1] = (double)(b - (long double)s->xdd[s->n][0]);
        }
        s->y[s->n] = a;
        s->x1[s->n] = b;
        s->x2[s->n] = got == 3 ? c : 0;
        s->ncols = got - 1;
        s->n++;
      }
    }
  }
  fclose(f);
  return s->p > 0 && s->n > 0 && d1 - d0 + 1 == s->n;
}

static int nist_nparams(int m) {
  static const int p[] = {2, 3, 6, 8, 2, 2, 5, 7, 3, 5, 2, 2, 4, 9, 4, 3, 3, 3, 4, 3};
  return p[m];
}

/* Model value f and gradient df/db (long double), exactly as NIST writes
 * the models. Returns 0 where the model is undefined. */
static int nist_model(int m, const double *bd, long double x, long double x2,
                      long double *f, long double *df) {
  long double b[NIST_MAXP], e, e1, e2, u, N, Dn, q, t;
  const long double pi = 3.141592653589793238462643383279L;
  int k, p = nist_nparams(m);
  for (k = 0; k < NIST_MAXP; k++) b[k] = k < p ? (long double)bd[k] : 0;
  switch (m) {
    case M_MISRA1A: /* y = b1*(1-exp[-b2*x]) */
      e = expl(-b[1] * x);
      *f = b[0] * (1 - e);
      df[0] = 1 - e;
      df[1] = b[0] * x * e;
      break;
    case M_CHWIRUT: /* y = exp[-b1*x]/(b2+b3*x) */
      e = expl(-b[0] * x);
      Dn = b[1] + b[2] * x;
      *f = e / Dn;
      df[0] = -x * e / Dn;
      df[1] = -e / (Dn * Dn);
      df[2] = -x * e / (Dn * Dn);
      break;
    case M_LANCZOS: /* y = b1*exp(-b2*x) + b3*exp(-b4*x) + b5*exp(-b6*x) */
      *f = 0;
      for (k = 0; k < 6; k += 2) {
        e = expl(-b[k + 1] * x);
        *f += b[k] * e;
        df[k] = e;
        df[k + 1] = -b[k] * x * e;
      }
      break;
    case M_GAUSS: /* b1*exp(-b2*x) + b3*exp(-(x-b4)**2/b5**2)
                     + b6*exp(-(x-b7)**2/b8**2) */
      e = expl(-b[1] * x);
      e1 = expl(-(x - b[3]) * (x - b[3]) / (b[4] * b[4]));
      e2 = expl(-(x - b[6]) * (x - b[6]) / (b[7] * b[7]));
      *f = b[0] * e + b[2] * e1 + b[5] * e2;
      df[0] = e;
      df[1] = -b[0] * x * e;
      df[2] = e1;
      df[3] = b[2] * e1 * 2 * (x - b[3]) / (b[4] * b[4]);
      df[4] = b[2] * e1 * 2 * (x - b[3]) * (x - b[3]) / (b[4] * b[4] * b[4]);
      df[5] = e2;
      df[6] = b[5] * e2 * 2 * (x - b[6]) / (b[7] * b[7]);
      df[7] = b[5] * e2 * 2 * (x - b[6]) * (x - b[6]) / (b[7] * b[7] * b[7]);
      break;
    case M_DANWOOD: /* y = b1*x**b2 */
      u = powl(x, b[1]);
      *f = b[0] * u;
      df[0] = u;
      df[1] = b[0] * u * logl(x);
      break;
    case M_MISRA1B: /* y = b1 * (1-(1+b2*x/2)**(-2)) */
      u = 1 + b[1] * x / 2;
      *f = b[0] * (1 - 1 / (u * u));
      df[0] = 1 - 1 / (u * u);
      df[1] = b[0] * x / (u * u * u);
      break;
    case M_KIRBY2: /* (b1 + b2*x + b3*x**2) / (1 + b4*x + b5*x**2) */
      N = b[0] + b[1] * x + b[2] * x * x;
      Dn = 1 + b[3] * x + b[4] * x * x;
      *f = N / Dn;
      df[0] = 1 / Dn;
      df[1] = x / Dn;
      df[2] = x * x / Dn;
      df[3] = -N * x / (Dn * Dn);
      df[4] = -N * x * x / (Dn * Dn);
      break;
    case M_CUBIC: /* (b1+b2*x+b3*x**2+b4*x**3) / (1+b5*x+b6*x**2+b7*x**3) */
      N = b[0] + b[1] * x + b[2] * x * x + b[3] * x * x * x;
      Dn = 1 + b[4] * x + b[5] * x * x + b[6] * x * x * x;
      *f = N / Dn;
      df[0] = 1 / Dn;
      df[1] = x / Dn;
      df[2] = x * x / Dn;
      df[3] = x * x * x / Dn;
      df[4] = -N * x / (Dn * Dn);
      df[5] = -N * x * x / (Dn * Dn);
      df[6] = -N * x * x * x / (Dn * Dn);
      break;
    case M_NELSON: /* log[y] = b1 - b2*x1 * exp[-b3*x2] */
      e = expl(-b[2] * x2);
      *f = b[0] - b[1] * x * e;
      df[0] = 1;
      df[1] = -x * e;
      df[2] = b[1] * x * x2 * e;
      break;
    case M_MGH17: /* y = b1 + b2*exp[-x*b4] + b3*exp[-x*b5] */
      e1 = expl(-x * b[3]);
      e2 = expl(-x * b[4]);
      *f = b[0] + b[1] * e1 + b[2] * e2;
      df[0] = 1;
      df[1] = e1;
      df[2] = e2;
      df[3] = -b[1] * x * e1;
      df[4] = -b[2] * x * e2;
      break;
    case M_MISRA1C: /* y = b1 * (1-(1+2*b2*x)**(-.5)) */
      u = 1 + 2 * b[1] * x;
      if (!(u > 0)) return 0;
      *f = b[0] * (1 - 1 / sqrtl(u));
      df[0] = 1 - 1 / sqrtl(u);
      df[1] = b[0] * x / (u * sqrtl(u));
      break;
    case M_MISRA1D: /* y = b1*b2*x*((1+b2*x)**(-1)) */
      u = 1 + b[1] * x;
      *f = b[0] * b[1] * x / u;
      df[0] = b[1] * x / u;
      df[1] = b[0] * x / (u * u);
      break;
    case M_ROSZMAN1: /* y = b1 - b2*x - arctan[b3/(x-b4)]/pi */
      q = b[2] / (x - b[3]);
      *f = b[0] - b[1] * x - atanl(q) / pi;
      df[0] = 1;
      df[1] = -x;
      df[2] = -1 / (pi * (1 + q * q) * (x - b[3]));
      df[3] = -b[2] / (pi * (1 + q * q) * (x - b[3]) * (x - b[3]));
      break;
    case M_ENSO: /* b1 + b2*cos(2 pi x/12) + b3*sin(2 pi x/12)
                    + b5*cos(2 pi x/b4) + b6*sin(2 pi x/b4)
                    + b8*cos(2 pi x/b7) + b9*sin(2 pi x/b7) */
    {
      long double c1 = cosl(2 * pi * x / 12), s1 = sinl(2 * pi * x / 12);
      long double c4 = cosl(2 * pi * x / b[3]), s4 = sinl(2 * pi * x / b[3]);
      long double c7 = cosl(2 * pi * x / b[6]), s7 = sinl(2 * pi * x / b[6]);
      long double w4 = 2 * pi * x / (b[3] * b[3]), w7 = 2 * pi * x / (b[6] * b[6]);
      *f = b[0] + b[1] * c1 + b[2] * s1 + b[4] * c4 + b[5] * s4 + b[7] * c7 +
           b[8] * s7;
      df[0] = 1;
      df[1] = c1;
      df[2] = s1;
      df[3] = (b[4] * s4 - b[5] * c4) * w4;
      df[4] = c4;
      df[5] = s4;
      df[6] = (b[7] * s7 - b[8] * c7) * w7;
      df[7] = c7;
      df[8] = s7;
      break;
    }
    case M_MGH09: /* y = b1*(x**2+x*b2) / (x**2+x*b3+b4) */
      N = x * x + x * b[1];
      Dn = x * x + x * b[2] + b[3];
      *f = b[0] * N / Dn;
      df[0] = N / Dn;
      df[1] = b[0] * x / Dn;
      df[2] = -b[0] * N * x / (Dn * Dn);
      df[3] = -b[0] * N / (Dn * Dn);
      break;
    case M_RAT42: /* y = b1 / (1+exp[b2-b3*x]) */
      e = expl(b[1] - b[2] * x);
      *f = b[0] / (1 + e);
      df[0] = 1 / (1 + e);
      df[1] = -b[0] * e / ((1 + e) * (1 + e));
      df[2] = b[0] * x * e / ((1 + e) * (1 + e));
      break;
    case M_MGH10: /* y = b1 * exp[b2/(x+b3)] */
      e = expl(b[1] / (x + b[2]));
      *f = b[0] * e;
      df[0] = e;
      df[1] = b[0] * e / (x + b[2]);
      df[2] = -b[0] * e * b[1] / ((x + b[2]) * (x + b[2]));
      break;
    case M_ECKERLE4: /* y = (b1/b2) * exp[-0.5*((x-b3)/b2)**2] */
      t = (x - b[2]) / b[1];
      e = expl(-0.5L * t * t);
      *f = b[0] / b[1] * e;
      df[0] = e / b[1];
      df[1] = b[0] * e / (b[1] * b[1]) * (t * t - 1);
      df[2] = b[0] / b[1] * e * t / b[1];
      break;
    case M_RAT43: /* y = b1 / ((1+exp[b2-b3*x])**(1/b4)) */
      e = expl(b[1] - b[2] * x);
      u = 1 + e;
      q = powl(u, -1 / b[3]);
      *f = b[0] * q;
      df[0] = q;
      df[1] = -b[0] / b[3] * q / u * e;
      df[2] = b[0] / b[3] * q / u * x * e;
      df[3] = b[0] * q * logl(u) / (b[3] * b[3]);
      break;
    case M_BENNETT5: /* y = b1 * (b2+x)**(-1/b3) */
      u = b[1] + x;
      if (!(u > 0)) return 0;
      q = powl(u, -1 / b[2]);
      *f = b[0] * q;
      df[0] = q;
      df[1] = -b[0] / b[2] * q / u;
      df[2] = b[0] * q * logl(u) / (b[2] * b[2]);
      break;
    default:
      return 0;
  }
  return 1;
}


/* One observation: r = y - f (Nelson: log y - f), J = -df. */
static int nist_eval(const double *b, double *r, double *J, void *user) {
  const nist_obs *o = (const nist_obs *)user;
  long double f, df[NIST_MAXP], y;
  int k, p = nist_nparams(o->model);
  if (!nist_model(o->model, b, o->x1, o->x2, &f, df)) return 1;
  y = o->model == M_NELSON ? logl((long double)o->y) : (long double)o->y;
  r[0] = (double)(y - f);
  if (o->model == M_LANCZOS) { /* to ~1e-30: see dd above */
    dd x, acc;
    int k2;
    x.hi = o->xdd[0];
    x.lo = o->xdd[1];
    acc.hi = o->ydd[0];
    acc.lo = o->ydd[1];
    for (k2 = 0; k2 < 6; k2 += 2) {
      dd e = dd_exp(dd_mul(dd_of(-b[k2 + 1]), x));
      dd t = dd_mul(dd_of(-b[k2]), e);
      acc = dd_add(acc, t);
    }
    r[0] = acc.hi + acc.lo;
  }
  if (J)
    for (k = 0; k < p; k++) J[k] = (double)(-df[k]);
  return 0;
}

static double nist_lre(double x, double c, int digits) {
  double lre;
  if (x == c) return digits;
  lre = c != 0 ? -log10(fabs(x - c) / fabs(c)) : -log10(fabs(x));
  if (!(lre >= 0)) lre = 0;
  if (lre > digits) lre = digits;
  return lre;
}

typedef struct nist_totals {
  int runs, solved;
  double sum_lre;
  char failed_names[512]; /* the runs below LRE 6 (bench_lm) */
  int failed_names_len;
} nist_totals;

/* Solve one data set from one start; returns the run's LRE (min over the
 * parameters and the RSS). */
static double nist_run(const nist_set *s, int model, int start,
                       const wg_lm_options *base, int *iters) {
  static nist_obs obs[NIST_MAXN];
  static wg_lm_block blocks[NIST_MAXN];
  static const int vars[NIST_MAXP] = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  wg_lm_problem prob;
  wg_lm_options opt;
  wg_lm_report rep;
  wg_error err;
  double b[NIST_MAXP], lre;
  int i, k;
  for (i = 0; i < s->n; i++) {
    obs[i].model = model;
    obs[i].y = s->y[i];
    obs[i].ydd[0] = s->ydd[i][0];
    obs[i].ydd[1] = s->ydd[i][1];
    obs[i].xdd[0] = s->xdd[i][0];
    obs[i].xdd[1] = s->xdd[i][1];
    obs[i].x1 = s->x1[i];
    obs[i].x2 = s->x2[i];
    blocks[i].num_residuals = 1;
    blocks[i].num_vars = s->p;
    blocks[i].vars = vars;
    blocks[i].eval = nist_eval;
    blocks[i].user = &obs[i];
    blocks[i].has_jacobian = 1;
  }
  memset(&prob, 0, sizeof prob);
  prob.num_vars = s->p;
  prob.num_blocks = s->n;
  prob.blocks = blocks;
  opt = *base;
  for (k = 0; k < s->p; k++) b[k] = s->start[start][k];
  if (wg_lm_solve(&prob, b, &opt, &rep, &err) != WG_OK) {
    *iters = -1;
    return 0;
  }
  *iters = rep.iterations;
  lre = nist_lre(2 * rep.final_cost, s->rss, s->rss_digits);
  for (k = 0; k < s->p; k++) {
    double l = nist_lre(b[k], s->cert[k], s->cert_digits[k]);
    if (l < lre) lre = l;
  }
  return lre;
}

/* The options of the NIST runs: converge until rounding stops progress,
 * so only the step test and the damping limit end them. */
WGT_FN void nist_options(wg_lm_options *opt) {
  memset(opt, 0, sizeof *opt);
  opt->max_iterations = 20000; /* MGH10 from start 1: ~13000 */
  opt->gradient_tol = -1;
  opt->cost_tol = -1;
  opt->step_tol = 1e-15;
}

/* All 54 runs with the given options. check_runs: print each and check it
 * as the named case nist_NAME_startK (the test); 0: only count them and
 * name the misses in tot (tests/bench/bench_lm.c). */
static void nist_all(const wg_lm_options *base, int check_runs,
                     nist_totals *tot) {
  int d, start, present = 0;
  memset(tot, 0, sizeof *tot);
  for (d = 0; d < NIST_NUM; d++) {
    char rel[128], path[512];
    snprintf(rel, sizeof rel, "data/nist/%s.dat", nist_files[d].name);
    present += wgt_shared_path(rel, path, sizeof path);
  }
  if (!present) { /* one skip, not 27 */
    wgt_skip("NIST: no data/nist/*.dat in the shared folder (../shared or "
             "$WG_SHARED): the 54 runs not made");
    return;
  }
  for (d = 0; d < NIST_NUM; d++) {
    static nist_set s;
    char rel[128], path[512];
    snprintf(rel, sizeof rel, "data/nist/%s.dat", nist_files[d].name);
    if (!wgt_shared_path(rel, path, sizeof path)) {
      wgt_skip("NIST %s: %s not found (no ../shared)", nist_files[d].name, rel);
      continue;
    }
    if (!nist_read(path, &s)) {
      CHECKF(0, "NIST %s: cannot parse %s", nist_files[d].name, path);
      continue;
    }
    CHECKF(s.p == nist_nparams(nist_files[d].model), "NIST %s: %d parameters",
           nist_files[d].name, s.p);
    if (s.p != nist_nparams(nist_files[d].model)) continue;
    for (start = 0; start < 2; start++) {
      int iters;
      double lre = nist_run(&s, nist_files[d].model, start, base, &iters);
      char name[64];
      tot->runs++;
      tot->sum_lre += lre;
      if (lre >= 6) tot->solved++;
      if (!check_runs) {
        if (lre < 6 && tot->failed_names_len < (int)sizeof tot->failed_names - 24)
          tot->failed_names_len += snprintf(
              tot->failed_names + tot->failed_names_len,
              sizeof tot->failed_names - (size_t)tot->failed_names_len,
              " %s/%d", nist_files[d].name, start + 1);
        continue;
      }
      printf("nist %-9s start %d: LRE %5.2f (%d iterations)\n",
             nist_files[d].name, start + 1, lre, iters);
      snprintf(name, sizeof name, "nist_%s_start%d", nist_files[d].name,
               start + 1);
      CHECK_NAMED(lre >= 6, name, "LRE %.2f < 6 (%d iterations)", lre, iters);
    }
  }
}

int main(void) {
  nist_totals def;
  wg_lm_options opt;
  nist_options(&opt);
  nist_all(&opt, 1, &def);
  if (def.runs > 0) {
    printf("nist: %d of %d runs at LRE >= 6, mean LRE %.2f "
           "(targets 54/54, mean >= 9)\n",
           def.solved, def.runs, def.sum_lre / def.runs);
    CHECKF(def.runs == 54, "NIST: %d runs, expected 54", def.runs);
    CHECKF(def.sum_lre / def.runs >= 9, "NIST: mean LRE %.2f < 9",
           def.sum_lre / def.runs);
  }
  return wgt_summary();
}
