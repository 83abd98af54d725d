/* wgtest.h - the project's tiny test runner (C99 and C++).
 *
 * Each tests/test_*.c is one program: it runs its checks, prints one line
 * per failing check, one line per expected failure and per skip, and ends
 * with exactly one line "N passed, M failed". tests/run.sh adds the
 * programs' lines up across build variants.
 *
 * Expected failures (known shortfalls) go through WGT_XFAIL: a shortfall
 * still failing prints "expected failure: NAME: FIGURE" and counts as
 * neither passed nor failed; the day it passes it counts as a FAILURE
 * ("unexpected pass"), so that its name is taken off the list. */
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

static int wgt_passed = 0, wgt_failed = 0, wgt_xfailed = 0;

/* A grid mesh of the surface f over [u0,u1] x [v0,v1] (wg_mesh_grid,
 * nu x nv vertices, periodic directions as flagged), or NULL. */
WGT_FN wg_mesh *wgt_grid(wg_surface_fn f, void *user, int nu, int nv,
                         double u0, double u1, double v0, double v1,
                         int periodic_u, int periodic_v) {
  wg_grid_desc g;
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

/* Known shortfall: ok says whether the bar is met now; figure says the
 * measured value. */
WGT_FN void wgt_xfail(int ok, const char *name, const char *fmt, ...) {
  char fig[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(fig, sizeof fig, fmt, ap);
  va_end(ap);
  if (ok) {
    wgt_failed++;
    printf("FAIL unexpected pass of expected failure %s (%s): take it off "
           "the list\n",
           name, fig);
  } else {
    wgt_xfailed++;
    printf("expected failure: %s: %s\n", name, fig);
  }
}

WGT_FN void wgt_skip(const char *fmt, ...) {
  va_list ap;
  printf("skip: ");
  va_start(ap, fmt);
  vprintf(fmt, ap);
  va_end(ap);
  printf("\n");
}

WGT_FN int wgt_summary(void) {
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

/* ---- running the wg tool ------------------------------------------------
 * The tests run from the repository root, after build/wg is built. */

/* A whole file into buf, NUL-terminated (at most cap - 1 bytes; empty when
 * the file is absent). */
WGT_FN void wgt_slurp(const char *path, char *buf, size_t cap) {
  FILE *f = fopen(path, "rb");
  size_t n = f ? fread(buf, 1, cap - 1, f) : 0;
  if (f) fclose(f);
  buf[n] = '\0';
}

/* Run `build/wg ARGS`, its stdout and stderr captured through
 * build/TAG.out and build/TAG.err into out and err; returns its exit
 * status, -1 if it could not be run. */
WGT_FN int wgt_run_wg(const char *tag, const char *args, char *out,
                      size_t outcap, char *err, size_t errcap) {
  char cmd[2048], path[256], rc[32];
  snprintf(cmd, sizeof cmd,
           "build/wg %s > build/%s.out 2> build/%s.err; echo $? > build/%s.rc",
           args, tag, tag, tag);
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
