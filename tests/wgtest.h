/* wgtest.h - the project's tiny test runner (C99 and C++).
 *
 * Each tests/test_*.c is one program: it runs its checks, prints one line
 * per failing check, one line per expected failure and per skip, and ends
 * with exactly one line "N passed, M failed", or "N passed, M failed,
 * K skipped" when it skipped something (wgt_skip). tests/run.sh adds the
 * programs' lines up across build variants.
 *
 * Expected failures (known shortfalls) are a fixed list of names in the
 * test's source, defined before this header is included, each name a
 * string literal followed by a comma:
 *
 *   #define WGT_EXPECTED_FAILURES "nist_MGH10_start1", "chords_65",
 *   #include "wgtest.h"
 *
 * A named case (CHECK_NAMED, or wgt_xfail, its older spelling) whose name
 * is listed and still fails prints "expected failure: NAME: FIGURE" and
 * counts as neither passed nor failed; the day it passes it is a FAILURE
 * ("unexpected pass"), so the list can only shrink. A named case that is
 * not listed is an ordinary check: a miss is a FAILURE. A listed name that
 * never runs (in a full run without skips) is a FAILURE too. Whether a
 * case is expected to fail is never decided at run time.
 *
 * Quick runs: tests/run.sh sets WGT_VARIANT (gcc, gxx, asan, clang,
 * clangxx) and, in every variant but the full one (gcc), WGT_QUICK=1;
 * wgt_quick() then lets a slow numerical case run at a smaller size,
 * saying so with wgt_quick_note ("quick: ..."). The full sizes run once,
 * in the gcc variant. */
#ifndef WGTEST_H
#define WGTEST_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../weingarten.h"

#if defined(__GNUC__) || defined(__clang__)
#define WGT_FN static __attribute__((unused))
#else
#define WGT_FN static
#endif

static int wgt_passed = 0, wgt_failed = 0, wgt_xfailed = 0, wgt_skipped = 0;

#ifndef WGT_EXPECTED_FAILURES
#define WGT_EXPECTED_FAILURES /* none */
#endif
/* The program's expected failures (NULL-terminated) and how often each ran. */
static const char *const wgt_expected[] = {WGT_EXPECTED_FAILURES NULL};
static int wgt_expected_ran[sizeof wgt_expected / sizeof wgt_expected[0]];

/* An lm residual block (the rest of its members zero). */
WGT_FN void wgt_lm_block(wg_lm_block *b, int nres, int nvars,
                         const int *vars, wg_lm_eval_fn f, void *user,
                         int has_jacobian) {
  memset(b, 0, sizeof *b);
  b->num_residuals = nres;
  b->num_vars = nvars;
  b->vars = vars;
  b->eval = f;
  b->user = user;
  b->has_jacobian = has_jacobian;
}

/* A linear residual block for the lm tests: r = M x - c over nres <= 3
 * residuals and nvars <= 10 variables (M row-major), its Jacobian M. */
typedef struct wgt_linblock {
  int nres, nvars;
  double M[30], c[3];
} wgt_linblock;
WGT_FN int wgt_linblock_eval(const double *x, double *r, double *J,
                             void *user) {
  const wgt_linblock *L = (const wgt_linblock *)user;
  int i, j;
  for (i = 0; i < L->nres; i++) {
    r[i] = -L->c[i];
    for (j = 0; j < L->nvars; j++) r[i] += L->M[i * L->nvars + j] * x[j];
  }
  if (J) memcpy(J, L->M, sizeof(double) * (size_t)(L->nres * L->nvars));
  return 0;
}

/* The tests' own dense Cholesky, the independent reference the sparse and
 * lm tests compare against: a = L L^T in place (row-major, lower), 0 if
 * not SPD; then L L^T x = b (x may be b); and the two as one solve (x
 * into b). */
WGT_FN int wgt_dense_cholesky(double *a, int n) {
  int i, j, k;
  for (j = 0; j < n; j++) {
    double d = a[j * n + j];
    for (k = 0; k < j; k++) d -= a[j * n + k] * a[j * n + k];
    if (!(d > 0)) return 0;
    d = sqrt(d);
    a[j * n + j] = d;
    for (i = j + 1; i < n; i++) {
      double s = a[i * n + j];
      for (k = 0; k < j; k++) s -= a[i * n + k] * a[j * n + k];
      a[i * n + j] = s / d;
    }
  }
  return 1;
}
WGT_FN void wgt_dense_subst(const double *l, int n, const double *b,
                            double *x) {
  int i, k;
  for (i = 0; i < n; i++) {
    double s = b[i];
    for (k = 0; k < i; k++) s -= l[i * n + k] * x[k];
    x[i] = s / l[i * n + i];
  }
  for (i = n - 1; i >= 0; i--) {
    double s = x[i];
    for (k = i + 1; k < n; k++) s -= l[k * n + i] * x[k];
    x[i] = s / l[i * n + i];
  }
}

WGT_FN int wgt_spd_solve(double *A, double *b, int n) {
  if (!wgt_dense_cholesky(A, n)) return 0;
  wgt_dense_subst(A, n, b, b);
  return 1;
}

/* A grid mesh of the surface f over [u0,u1] x [v0,v1] (wg_mesh_grid,
 * nu x nv vertices, periodic directions as flagged), or NULL. */
WGT_FN wg_mesh *wgt_grid(wg_surface_fn f, void *user, int nu, int nv,
                         double u0, double u1, double v0, double v1,
                         int periodic_u, int periodic_v) {
  wg_grid_options g;
  wg_mesh *m = NULL;
  memset(&g, 0, sizeof g);
  g.nu = nu;
  g.nv = nv;
  g.u0 = u0;
  g.u1 = u1;
  g.v0 = v0;
  g.v1 = v1;
  g.periodic_u = periodic_u;
  g.periodic_v = periodic_v;
  if (wg_mesh_grid(f, user, &g, &m, NULL) != WG_OK) return NULL;
  return m;
}

WGT_FN void wgt_report(int ok, const char *file, int line, const char *fmt,
                       ...) {
  if (ok) {
    wgt_passed++;
    return;
  }
  wgt_failed++;
  {
    va_list ap;
    printf("FAIL %s:%d: ", file, line);
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    printf("\n");
  }
}

#define CHECK(cond) \
  wgt_report((cond) ? 1 : 0, __FILE__, __LINE__, "%s", #cond)

/* CHECK with a printf-style message shown on failure. */
#define CHECKF(cond, ...) \
  wgt_report((cond) ? 1 : 0, __FILE__, __LINE__, __VA_ARGS__)

/* |a - b| <= tol, both finite. */
#define CHECK_NEAR(a, b, tol)                                                \
  do {                                                                       \
    double wgt_a_ = (double)(a), wgt_b_ = (double)(b),                      \
           wgt_t_ = (double)(tol);                                           \
    int wgt_ok_ = (wgt_a_ - wgt_a_ == 0.0) && (wgt_b_ - wgt_b_ == 0.0) &&    \
                  fabs(wgt_a_ - wgt_b_) <= wgt_t_;                           \
    wgt_report(wgt_ok_, __FILE__, __LINE__,                                  \
               "%s = %.17g, expected %s = %.17g within %.3g", #a, wgt_a_,    \
               #b, wgt_b_, wgt_t_);                                          \
  } while (0)

/* A call returns the given status. */
#define CHECK_STATUS(expr, want)                                             \
  do {                                                                       \
    wg_status wgt_s_ = (expr);                                               \
    wgt_report(wgt_s_ == (want), __FILE__, __LINE__,                         \
               "%s returned %d (%s), expected %s", #expr, (int)wgt_s_,       \
               wg_status_string(wgt_s_), #want);                             \
  } while (0)

/* Quick run (WGT_QUICK set and not "0"): slow cases at smaller sizes. */
WGT_FN int wgt_quick(void) {
  const char *q = getenv("WGT_QUICK");
  return q && *q && strcmp(q, "0") != 0;
}

/* The build variant run.sh names (WGT_VARIANT), "" outside run.sh. */
WGT_FN const char *wgt_variant(void) {
  const char *v = getenv("WGT_VARIANT");
  return v ? v : "";
}

/* One line "quick: ..." saying what a quick run does at a smaller size. */
WGT_FN void wgt_quick_note(const char *fmt, ...) {
  va_list ap;
  printf("quick: ");
  va_start(ap, fmt);
  vprintf(fmt, ap);
  va_end(ap);
  printf("\n");
}

/* A named case: ok says whether the bar is met, the figure (printf-style)
 * what was measured. Listed in WGT_EXPECTED_FAILURES: an expected failure
 * while it misses, a failure when it passes; not listed: an ordinary
 * check. Returns ok. */
WGT_FN int wgt_named_v(int ok, const char *file, int line, const char *name,
                       const char *fmt, va_list ap) {
  char fig[512];
  int i, listed = -1;
  vsnprintf(fig, sizeof fig, fmt, ap);
  for (i = 0; wgt_expected[i]; i++)
    if (strcmp(wgt_expected[i], name) == 0) listed = i;
  if (listed >= 0) {
    wgt_expected_ran[listed]++;
    if (ok) {
      wgt_failed++;
      printf("FAIL %s:%d: unexpected pass of expected failure %s (%s): take "
             "it off WGT_EXPECTED_FAILURES\n", file, line, name, fig);
    } else {
      wgt_xfailed++;
      printf("expected failure: %s: %s\n", name, fig);
    }
  } else if (ok) {
    wgt_passed++;
  } else {
    wgt_failed++;
    printf("FAIL %s:%d: %s: %s\n", file, line, name, fig);
  }
  return ok;
}
WGT_FN int wgt_named(int ok, const char *file, int line, const char *name,
                     const char *fmt, ...) {
  va_list ap;
  int r;
  va_start(ap, fmt);
  r = wgt_named_v(ok, file, line, name, fmt, ap);
  va_end(ap);
  return r;
}

/* CHECK_NAMED(cond, "name", "figure %g", x): a case with a fixed name, so
 * that it can be listed in WGT_EXPECTED_FAILURES. */
#define CHECK_NAMED(cond, ...) \
  wgt_named((cond) ? 1 : 0, __FILE__, __LINE__, __VA_ARGS__)
/* The older spelling: wgt_xfail(ok, "name", "figure", ...). The list, not
 * the call, says whether the case is expected to fail. */
#define wgt_xfail(ok, ...) wgt_named((ok) ? 1 : 0, __FILE__, __LINE__, __VA_ARGS__)

/* A check not run (missing data, missing tool): counted, and the reason
 * printed as "skip: REASON". */
WGT_FN void wgt_skip(const char *fmt, ...) {
  va_list ap;
  wgt_skipped++;
  printf("skip: ");
  va_start(ap, fmt);
  vprintf(fmt, ap);
  va_end(ap);
  printf("\n");
}

/* The closing line; returns the exit status (1 if anything failed). */
WGT_FN int wgt_summary(void) {
  int i;
  for (i = 0; wgt_expected[i]; i++) {
    if (wgt_expected_ran[i]) continue;
    if (wgt_skipped || wgt_quick()) {
      printf("note: expected failure %s not run (%s)\n", wgt_expected[i],
             wgt_skipped ? "checks skipped" : "quick run");
    } else {
      wgt_failed++;
      printf("FAIL expected failure %s is listed but never ran: take it off "
             "WGT_EXPECTED_FAILURES\n", wgt_expected[i]);
    }
  }
  if (wgt_skipped && wgt_passed + wgt_failed + wgt_xfailed == 0)
    printf("skipped everything: no check ran (%d skipped)\n", wgt_skipped);
  if (wgt_skipped)
    printf("%d passed, %d failed, %d skipped\n", wgt_passed, wgt_failed,
           wgt_skipped);
  else
    printf("%d passed, %d failed\n", wgt_passed, wgt_failed);
  return wgt_failed ? 1 : 0;
}

/* Path of a file in ../shared (or $WG_SHARED); returns 0 if the shared
 * folder is absent, so the caller skips, saying so. */
WGT_FN int wgt_shared_path(const char *rel, char *buf, size_t size) {
  const char *root = getenv("WG_SHARED");
  FILE *f;
  if (!root || !*root) root = "../shared";
  snprintf(buf, size, "%s/%s", root, rel);
  f = fopen(buf, "rb");
  if (!f) return 0;
  fclose(f);
  return 1;
}

/* ---- allocation-failure injection --------------------------------------
 * An allocator that fails at the k-th allocation (alloc or realloc) and
 * counts live blocks, so a test can run an operation for k = 1, 2, ...
 * until it succeeds and check that every failing run returned
 * WG_ERR_NOMEM and left no block alive. */
typedef struct wgt_counting {
  long calls;    /* allocation calls so far */
  long fail_at;  /* fail the fail_at-th call (1-based); 0 = never */
  long live;     /* blocks currently allocated */
  long failures; /* how many calls were made to fail */
} wgt_counting;

WGT_FN void *wgt_count_alloc(size_t size, void *user) {
  wgt_counting *c = (wgt_counting *)user;
  void *p;
  c->calls++;
  if (c->fail_at && c->calls >= c->fail_at) {
    c->failures++;
    return NULL;
  }
  p = malloc(size ? size : 1);
  if (p) c->live++;
  return p;
}
WGT_FN void *wgt_count_realloc(void *ptr, size_t size, void *user) {
  wgt_counting *c = (wgt_counting *)user;
  void *p;
  c->calls++;
  if (c->fail_at && c->calls >= c->fail_at) {
    c->failures++;
    return NULL;
  }
  p = realloc(ptr, size ? size : 1);
  if (p && !ptr) c->live++;
  return p;
}
WGT_FN void wgt_count_free(void *ptr, void *user) {
  wgt_counting *c = (wgt_counting *)user;
  if (ptr) c->live--;
  free(ptr);
}
WGT_FN wg_allocator wgt_counting_allocator(wgt_counting *c, long fail_at) {
  wg_allocator a;
  memset(c, 0, sizeof *c);
  c->fail_at = fail_at;
  a.alloc = wgt_count_alloc;
  a.realloc = wgt_count_realloc;
  a.free = wgt_count_free;
  a.user = c;
  return a;
}

/* A mesh reader (wg_mesh_read_obj_memory, ...). */
typedef wg_status (*wgt_reader_fn)(const char *, size_t, const char *,
                                   const wg_mesh_options *, wg_mesh **,
                                   wg_error *);

/* Fail the k-th allocation of reader(data) for every k until the read
 * succeeds: every failing run must return WG_ERR_NOMEM, no mesh and no
 * live block. weld: the desc's weld_tolerance. */
WGT_FN void wgt_reader_alloc_failures(wgt_reader_fn reader, const char *data,
                                      size_t size, double weld,
                                      const char *what) {
  long k;
  int done = 0, bad = 0;
  for (k = 1; k < 10000 && !done && !bad; k++) {
    wgt_counting c;
    wg_mesh_options d;
    wg_mesh *m = NULL;
    wg_error e;
    wg_status s;
    memset(&d, 0, sizeof d);
    d.allocator = wgt_counting_allocator(&c, k);
    d.weld_tolerance = weld;
    s = reader(data, size, what, &d, &m, &e);
    if (s == WG_OK) {
      done = 1;
      wgt_report(m != NULL && m->num_vertices > 0, __FILE__, __LINE__,
                 "%s: an empty mesh", what);
      wg_mesh_free(m);
    } else if (s != WG_ERR_NOMEM || m != NULL) {
      bad = 1;
    }
    if (c.live != 0) bad = 1;
    if (bad)
      wgt_report(0, __FILE__, __LINE__,
                 "%s: failing allocation %ld gave %s, %ld blocks live", what, k,
                 wg_status_string(s), c.live);
  }
  wgt_report(done, __FILE__, __LINE__, "%s never succeeded", what);
}

/* ---- running the wg tool ------------------------------------------------
 * The tests run from the repository root and write their scratch files in
 * build/. The tool under test is $WGT_WG (tests/run.sh sets it to $B/wg,
 * the build directory's own), build/wg outside run.sh. */
WGT_FN const char *wgt_wg(void) {
  const char *w = getenv("WGT_WG");
  return w && *w ? w : "build/wg";
}

/* Whether the wg tool is there to test. */
WGT_FN int wgt_wg_built(void) {
  FILE *f = fopen(wgt_wg(), "rb");
  if (!f) return 0;
  fclose(f);
  return 1;
}

/* A whole file into buf, NUL-terminated (at most cap - 1 bytes; empty when
 * the file is absent). */
WGT_FN void wgt_slurp(const char *path, char *buf, size_t cap) {
  FILE *f = fopen(path, "rb");
  size_t n = f ? fread(buf, 1, cap - 1, f) : 0;
  if (f) fclose(f);
  buf[n] = '\0';
}

/* The wg tool is one binary ($WGT_WG) for every build variant, so its
 * runs are checked once, in the full variant. In a quick variant this says
 * so, checks that `wg CMD --help` answers, and returns 1: the caller then
 * ends (its harness, built in this variant, has run). */
WGT_FN int wgt_wg_quick(const char *cmd) {
  char line[512];
  int rc;
  if (!wgt_quick()) return 0;
  wgt_quick_note("the wg tool is one binary for every variant: its runs are "
                 "checked in the full variant (here: wg %s --help)", cmd);
  snprintf(line, sizeof line, "%s %s --help > /dev/null 2>&1", wgt_wg(), cmd);
  rc = system(line);
  CHECKF(rc == 0, "wg %s --help: exit %d", cmd, rc);
  return 1;
}

/* Run `$WGT_WG ARGS` (build/wg), its stdout and stderr captured through
 * build/TAG.out and build/TAG.err into out and err; returns its exit
 * status, -1 if it could not be run. */
WGT_FN int wgt_run_wg(const char *tag, const char *args, char *out,
                      size_t outcap, char *err, size_t errcap) {
  char cmd[2048], path[256], rc[32];
  snprintf(cmd, sizeof cmd,
           "%s %s > build/%s.out 2> build/%s.err; echo $? > build/%s.rc",
           wgt_wg(), args, tag, tag, tag);
  if (system(cmd) == -1) return -1;
  snprintf(path, sizeof path, "build/%s.out", tag);
  wgt_slurp(path, out, outcap);
  snprintf(path, sizeof path, "build/%s.err", tag);
  wgt_slurp(path, err, errcap);
  snprintf(path, sizeof path, "build/%s.rc", tag);
  wgt_slurp(path, rc, sizeof rc);
  return rc[0] ? atoi(rc) : -1;
}

#endif /* WGTEST_H */
