/* Tests of section 7 (panel), part 1: clustering of feature points. */
#include "wgtest.h"

/* Labels recover the truth exactly: one label per true cluster, all
 * different (up to a permutation). */
static int same_partition(const int *truth, const int *labels, int n, int k) {
  int *map = (int *)malloc(sizeof(int) * (size_t)k);
  int *used = (int *)calloc((size_t)k, sizeof(int));
  int i, ok = 1;
  for (i = 0; i < k; i++) map[i] = -1;
  for (i = 0; i < n && ok; i++) {
    int t = truth[i], l = labels[i];
    if (l < 0 || l >= k) ok = 0;
    else if (map[t] < 0) {
      if (used[l]) ok = 0;
      map[t] = l;
      used[l] = 1;
    } else if (map[t] != l) ok = 0;
  }
  free(map);
  free(used);
  return ok;
}

/* Blobs with centres (c, -c + 0.3 sin c) (near a curve, as Weingarten
 * features are) or on a 2-D lattice; noise much smaller than the gaps. */
static void blobs(double *x, int *truth, int n, int k, int on_curve,
                  uint64_t seed) {
  wg_rng r;
  int i;
  wg_rng_seed(&r, seed);
  for (i = 0; i < n; i++) {
    int c = i % k;
    double cx, cy;
    if (on_curve) {
      cx = 0.1 * c;
      cy = -cx + 0.03 * sin(10 * cx);
    } else {
      cx = 0.1 * (c % 3);
      cy = 0.1 * (c / 3);
    }
    x[2 * i] = cx + 0.004 * wg_rng_normal(&r);
    x[2 * i + 1] = cy + 0.004 * wg_rng_normal(&r);
    truth[i] = c;
  }
}

static void test_recovery(void) {
  enum { N = 600, K = 9 };
  double x[2 * N];
  int truth[N], m, curve;
  for (curve = 0; curve < 2; curve++) {
    blobs(x, truth, N, K, curve, 7 + curve);
    for (m = 0; m < 3; m++) {
      wg_cluster_options o;
      wg_clustering *c = NULL;
      memset(&o, 0, sizeof o);
      o.k = K;
      o.method = (wg_cluster_method)m;
      o.seed = 3;
      if (!curve && m == WG_CLUSTER_CURVE) continue; /* a lattice is 2-D */
      CHECK_STATUS(wg_cluster(x, N, 2, &o, &c, NULL), WG_OK);
      if (!c) continue;
      CHECKF(same_partition(truth, c->labels, N, K),
             "exact recovery, curve %d method %d", curve, m);
      CHECK(c->k == K && c->n == N && c->dim == 2);
      wg_clustering_free(c);
    }
  }
}

/* Exact 1-D: the dynamic program equals the brute-force optimum over all
 * contiguous splits of the sorted values (1-D optimal clusters are
 * contiguous, so this is the global optimum). */
static double seg_sse(const double *y, int a, int b) {
  double m = 0, s = 0;
  int i;
  for (i = a; i < b; i++) m += y[i];
  m /= (b - a);
  for (i = a; i < b; i++) s += (y[i] - m) * (y[i] - m);
  return s;
}
static int dcmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}
static void test_exact_1d(void) {
  enum { N = 15 };
  double y[N], ys[N], best = HUGE_VAL;
  int i, a, b, c, rep;
  wg_rng r;
  wg_rng_seed(&r, 11);
  for (rep = 0; rep < 5; rep++) {
    wg_cluster_options o;
    wg_clustering *cl = NULL;
    for (i = 0; i < N; i++) y[i] = wg_rng_normal(&r) + (i % 3) * 1.5;
    memcpy(ys, y, sizeof y);
    qsort(ys, N, sizeof(double), dcmp);
    best = HUGE_VAL;
    for (a = 1; a < N; a++)
      for (b = a + 1; b < N; b++)
        for (c = b + 1; c < N; c++) {
          double s = seg_sse(ys, 0, a) + seg_sse(ys, a, b) +
                     seg_sse(ys, b, c) + seg_sse(ys, c, N);
          if (s < best) best = s;
        }
    memset(&o, 0, sizeof o);
    o.k = 4;
    o.method = WG_CLUSTER_CURVE;
    CHECK_STATUS(wg_cluster(y, N, 1, &o, &cl, NULL), WG_OK);
    if (!cl) continue;
    CHECK(cl->exact_1d == 1);
    CHECK_NEAR(cl->sse, best, 1e-12 * (1 + best));
    /* the best-of method can only be as good or better */
    wg_clustering_free(cl);
    o.method = WG_CLUSTER_BEST;
    CHECK_STATUS(wg_cluster(y, N, 1, &o, &cl, NULL), WG_OK);
    if (cl) CHECK(cl->sse <= best * (1 + 1e-12));
    wg_clustering_free(cl);
  }
}

static void test_defaults_spread_determinism(void) {
  enum { N = 2000 };
  double *x = (double *)malloc(sizeof(double) * 2 * N);
  int *truth = (int *)malloc(sizeof(int) * N);
  wg_cluster_options o;
  wg_clustering *a = NULL, *b = NULL;
  int i, j, same = 1, sizes_ok = 1;
  double sse = 0, mx = 0;
  wg_rng r;
  wg_rng_seed(&r, 5);
  for (i = 0; i < N; i++) { /* features spread along a curve */
    double t = wg_rng_uniform(&r);
    x[2 * i] = t;
    x[2 * i + 1] = -t * t + 0.01 * wg_rng_normal(&r);
  }
  memset(&o, 0, sizeof o);
  o.seed = 99;
  CHECK_STATUS(wg_cluster(x, N, 2, &o, &a, NULL), WG_OK);
  CHECK_STATUS(wg_cluster(x, N, 2, &o, &b, NULL), WG_OK);
  if (a && b) {
    CHECK(a->k == 45); /* ceil(sqrt(2000)) = 45 */
    for (i = 0; i < N; i++) same &= a->labels[i] == b->labels[i];
    CHECK(same);
    CHECK(a->sse <= a->sse_kmeans * (1 + 1e-12));
    CHECK(a->sse <= a->sse_curve * (1 + 1e-12));
    for (j = 0; j < a->k; j++) {
      int cnt = 0;
      for (i = 0; i < N; i++) cnt += a->labels[i] == j;
      sizes_ok &= cnt == a->sizes[j] && cnt > 0;
    }
    CHECK(sizes_ok);
    for (i = 0; i < N; i++) {
      const double *c = a->centers + 2 * a->labels[i];
      double d = (x[2 * i] - c[0]) * (x[2 * i] - c[0]) +
                 (x[2 * i + 1] - c[1]) * (x[2 * i + 1] - c[1]);
      sse += d;
      if (d > mx) mx = d;
    }
    CHECK_NEAR(a->sse, sse, 1e-12 * sse);
    CHECK_NEAR(a->spread_rms, sqrt(sse / N), 1e-12);
    CHECK_NEAR(a->spread_max, sqrt(mx), 1e-12);
  }
  wg_clustering_free(a);
  wg_clustering_free(b);
  /* k = n: every point its own cluster, zero spread */
  o.k = 30;
  CHECK_STATUS(wg_cluster(x, 30, 2, &o, &a, NULL), WG_OK);
  if (a) CHECK(a->sse == 0 && a->spread_max == 0);
  wg_clustering_free(a);
  /* the 1-D Lloyd path (beyond the exact limit is too big for a test, so
     check the exact path against it on a small case through k = 1) */
  o.k = 1;
  o.method = WG_CLUSTER_CURVE;
  CHECK_STATUS(wg_cluster(x, N, 2, &o, &a, NULL), WG_OK);
  if (a) {
    double mx0 = 0, my0 = 0, s0 = 0;
    for (i = 0; i < N; i++) {
      mx0 += x[2 * i] / N;
      my0 += x[2 * i + 1] / N;
    }
    for (i = 0; i < N; i++)
      s0 += (x[2 * i] - mx0) * (x[2 * i] - mx0) +
            (x[2 * i + 1] - my0) * (x[2 * i + 1] - my0);
    CHECK_NEAR(a->sse, s0, 1e-10 * s0);
  }
  wg_clustering_free(a);
  free(x);
  free(truth);
}

static void test_invalid(void) {
  double x[8] = {0, 0, 1, 1, 2, 2, 3, 3};
  wg_cluster_options o;
  wg_clustering *c = (wg_clustering *)&o; /* must be reset to NULL */
  wg_error e;
  wgt_counting cnt;
  memset(&o, 0, sizeof o);
  CHECK_STATUS(wg_cluster(x, 0, 2, &o, &c, &e), WG_ERR_EMPTY);
  CHECK(c == NULL);
  CHECK_STATUS(wg_cluster(x, 4, 0, &o, &c, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_cluster(NULL, 4, 2, &o, &c, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_cluster(x, 4, 2, &o, NULL, &e), WG_ERR_INVALID_ARG);
  o.k = 5;
  CHECK_STATUS(wg_cluster(x, 4, 2, &o, &c, &e), WG_ERR_INVALID_ARG);
  o.k = -1;
  CHECK_STATUS(wg_cluster(x, 4, 2, &o, &c, &e), WG_ERR_INVALID_ARG);
  o.k = 2;
  o.method = (wg_cluster_method)7;
  CHECK_STATUS(wg_cluster(x, 4, 2, &o, &c, &e), WG_ERR_INVALID_ARG);
  o.method = WG_CLUSTER_BEST;
  o.max_iterations = -1;
  CHECK_STATUS(wg_cluster(x, 4, 2, &o, &c, &e), WG_ERR_INVALID_ARG);
  o.max_iterations = 0;
  o.allocator = wgt_counting_allocator(&cnt, 0);
  o.allocator.free = NULL;
  CHECK_STATUS(wg_cluster(x, 4, 2, &o, &c, &e), WG_ERR_INVALID_ARG);
  memset(&o.allocator, 0, sizeof o.allocator);
  x[5] = strtod("nan", NULL);
  CHECK_STATUS(wg_cluster(x, 4, 2, &o, &c, &e), WG_ERR_NONFINITE);
  CHECK(e.index == 2);
  CHECK(c == NULL);
}

/* Every allocation failing in turn: WG_ERR_NOMEM, nothing leaked. */
static void test_nomem(void) {
  enum { N = 200 };
  double x[2 * N];
  int truth[N], m;
  blobs(x, truth, N, 5, 1, 1);
  for (m = 0; m < 3; m++) {
    long k;
    int ok = 1, done = 0;
    for (k = 1; k < 200 && !done; k++) {
      wgt_counting cnt;
      wg_cluster_options o;
      wg_clustering *c = NULL;
      wg_status s;
      memset(&o, 0, sizeof o);
      o.method = (wg_cluster_method)m;
      o.allocator = wgt_counting_allocator(&cnt, k);
      s = wg_cluster(x, N, 2, &o, &c, NULL);
      if (s == WG_OK) {
        done = 1;
        wg_clustering_free(c);
        ok &= cnt.live == 0;
      } else {
        ok &= s == WG_ERR_NOMEM && c == NULL && cnt.live == 0;
      }
    }
    CHECKF(ok && done, "allocation failure at every k, method %d", m);
  }
}

/* Brute-force nearest centre: squared distance, ties to the lower index. */
static int brute_nearest(const double *xi, const double *c, int k, int dim) {
  int j, d, b = 0;
  double best = HUGE_VAL;
  for (j = 0; j < k; j++) {
    double s = 0;
    for (d = 0; d < dim; d++)
      s += (xi[d] - c[(size_t)j * dim + d]) * (xi[d] - c[(size_t)j * dim + d]);
    if (s < best) {
      best = s;
      b = j;
    }
  }
  return b;
}

/* Random points and centres of one of five kinds: 0 uniform square,
 * 1 Gaussian blobs, 2 near a line (Weingarten-like), 3 centres in a small
 * box and points far around it, 4 centres on a coarse lattice with
 * duplicates (exact ties). */
static void random_set(double *v, int m, int dim, int kind, wg_rng *r) {
  int i, d;
  for (i = 0; i < m; i++) {
    double t = wg_rng_uniform(r);
    for (d = 0; d < dim; d++) {
      double *p = v + (size_t)i * dim + d;
      switch (kind) {
      case 0: *p = wg_rng_uniform(r); break;
      case 1: *p = 0.3 * (i % 5) + 0.02 * wg_rng_normal(r) + 0.1 * d; break;
      case 2: *p = (d == 0 ? t : -t) + 1e-4 * wg_rng_normal(r); break;
      case 3: *p = 10 * wg_rng_normal(r); break;
      default: *p = 0.25 * (double)wg_rng_below(r, 4); break;
      }
    }
  }
}

/* The accelerated nearest-centre search (grid in 2-D, sorted first
 * coordinate otherwise) gives exactly the brute-force labels. */
static void test_assign_exact(void) {
  enum { N = 4000 };
  static const int ks[] = {1, 2, 7, 60, 400};
  double *x = (double *)malloc(sizeof(double) * 3 * N);
  double *c = (double *)malloc(sizeof(double) * 3 * 400);
  int *lab = (int *)malloc(sizeof(int) * N);
  int dim, kind, q, i, bad_total = 0, runs = 0;
  wg_rng r;
  wg_rng_seed(&r, 2024);
  for (dim = 1; dim <= 3; dim++)
    for (kind = 0; kind < 5; kind++)
      for (q = 0; q < 5; q++) {
        int k = ks[q], bad = 0;
        random_set(x, N, dim, kind, &r);
        random_set(c, k, dim, kind == 3 ? 0 : kind, &r);
        if (kind == 3)
          for (i = 0; i < k * dim; i++) c[i] = 0.01 * c[i];
        CHECK_STATUS(wg_cluster_assign(x, N, dim, c, k, lab, NULL, NULL),
                     WG_OK);
        for (i = 0; i < N; i++)
          bad += lab[i] != brute_nearest(x + (size_t)i * dim, c, k, dim);
        CHECKF(bad == 0, "assign = brute force: dim %d kind %d k %d, %d off",
               dim, kind, k, bad);
        bad_total += bad;
        runs++;
      }
  CHECK(runs == 75 && bad_total == 0);
  free(x);
  free(c);
  free(lab);
}

/* A converged k-means result is a Lloyd fixed point: every label is the
 * brute-force nearest of the returned centres (exercises the grid inside
 * the Lloyd rounds, the subsampled seeding, 1-D and 2-D). */
static void test_kmeans_fixed_point(void) {
  enum { N = 20000 };
  double *x = (double *)malloc(sizeof(double) * 2 * N);
  int dim, kind;
  wg_rng r;
  wg_rng_seed(&r, 77);
  for (dim = 1; dim <= 2; dim++)
    for (kind = 0; kind < 3; kind++) {
      wg_cluster_options o;
      wg_clustering *a = NULL;
      int i, bad = 0;
      random_set(x, N, dim, kind, &r);
      memset(&o, 0, sizeof o);
      o.k = 150;
      o.method = WG_CLUSTER_KMEANS;
      o.max_iterations = 1000;
      CHECK_STATUS(wg_cluster(x, N, dim, &o, &a, NULL), WG_OK);
      if (!a) continue;
      CHECKF(a->iterations < 1000, "converged: dim %d kind %d (%d rounds)",
             dim, kind, a->iterations);
      for (i = 0; i < N; i++)
        bad += a->labels[i] !=
               brute_nearest(x + (size_t)i * dim, a->centers, a->k, dim);
      CHECKF(bad == 0, "fixed point: dim %d kind %d, %d labels off", dim,
             kind, bad);
      wg_clustering_free(a);
    }
  free(x);
}

/* Beyond WG_CLUSTER_SEEDING_LIMIT BEST polishes only the better start:
 * still never worse than either candidate it reports. */
static void test_best_large(void) {
  enum { N = 100000, K = 1001 };
  double *x = (double *)malloc(sizeof(double) * 2 * N);
  wg_cluster_options o;
  wg_clustering *a = NULL;
  wg_rng r;
  wg_rng_seed(&r, 8);
  random_set(x, N, 2, 0, &r);
  memset(&o, 0, sizeof o);
  o.k = K;
  CHECK((double)N * K > WG_CLUSTER_SEEDING_LIMIT);
  CHECK_STATUS(wg_cluster(x, N, 2, &o, &a, NULL), WG_OK);
  if (a) {
    CHECK(a->sse_kmeans > 0 && a->sse_curve > 0);
    CHECK(a->sse <= a->sse_kmeans * (1 + 1e-12));
    CHECK(a->sse <= a->sse_curve * (1 + 1e-12));
    /* a 2-D square: k-means beats the 1-D split by far */
    CHECKF(a->sse < 0.5 * a->sse_curve, "sse %g vs 1-D %g", a->sse,
           a->sse_curve);
  }
  wg_clustering_free(a);
  free(x);
}

static void test_assign_invalid(void) {
  double x[6] = {0, 0, 1, 1, 2, 2}, c[4] = {0, 0, 2, 2};
  int lab[3];
  long k;
  int ok = 1, done = 0;
  wg_error e;
  wg_allocator bad;
  wgt_counting cnt;
  CHECK_STATUS(wg_cluster_assign(NULL, 3, 2, c, 2, lab, NULL, &e),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_cluster_assign(x, 3, 2, NULL, 2, lab, NULL, &e),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_cluster_assign(x, 3, 2, c, 2, NULL, NULL, &e),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_cluster_assign(x, -1, 2, c, 2, lab, NULL, &e),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_cluster_assign(x, 3, 2, c, 0, lab, NULL, &e),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_cluster_assign(x, 3, 0, c, 2, lab, NULL, &e),
               WG_ERR_INVALID_ARG);
  bad = wgt_counting_allocator(&cnt, 0);
  bad.realloc = NULL;
  CHECK_STATUS(wg_cluster_assign(x, 3, 2, c, 2, lab, &bad, &e),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_cluster_assign(x, 0, 2, c, 2, lab, NULL, &e), WG_OK);
  c[3] = strtod("inf", NULL);
  CHECK_STATUS(wg_cluster_assign(x, 3, 2, c, 2, lab, NULL, &e),
               WG_ERR_NONFINITE);
  CHECK(e.index == -2);
  c[3] = 2;
  x[2] = strtod("nan", NULL);
  CHECK_STATUS(wg_cluster_assign(x, 3, 2, c, 2, lab, NULL, &e),
               WG_ERR_NONFINITE);
  CHECK(e.index == 1);
  x[2] = 1;
  for (k = 1; k < 50 && !done; k++) {
    wg_allocator a = wgt_counting_allocator(&cnt, k);
    wg_status s = wg_cluster_assign(x, 3, 2, c, 2, lab, &a, NULL);
    if (s == WG_OK) {
      done = 1;
      ok &= lab[0] == 0 && lab[1] == 0 && lab[2] == 1; /* tie -> lower */
    } else {
      ok &= s == WG_ERR_NOMEM;
    }
    ok &= cnt.live == 0;
  }
  CHECKF(ok && done, "wg_cluster_assign: allocation failure at every k");
}

/* The resolved options: k ceil(sqrt(n)), 100 iterations, the allocator
 * filled in; a copy that resolves to itself and clusters the same; bad
 * values rejected; n = 0 leaves k to the data. */
static void test_resolve_options(void) {
  enum { N = 300 };
  double x[N];
  wg_cluster_options o, o2, in;
  wg_clustering *a = NULL, *b = NULL;
  wg_error e;
  wg_rng r;
  int i, same = 1;
  CHECK_STATUS(wg_cluster_resolve_options(NULL, 2000, &o, NULL), WG_OK);
  CHECK(o.k == 45 && o.max_iterations == 100 && o.method == WG_CLUSTER_BEST &&
        o.seed == 0 && o.allocator.alloc && o.allocator.free);
  CHECK_STATUS(wg_cluster_resolve_options(&o, 2000, &o2, NULL), WG_OK);
  CHECK(memcmp(&o, &o2, sizeof o) == 0);
  CHECK_STATUS(wg_cluster_resolve_options(NULL, 0, &o2, NULL), WG_OK);
  CHECK(o2.k == 0 && o2.max_iterations == 100);
  wg_rng_seed(&r, 3);
  for (i = 0; i < N; i++) x[i] = wg_rng_uniform(&r) + (i % 3);
  memset(&in, 0, sizeof in);
  in.seed = 7;
  CHECK_STATUS(wg_cluster_resolve_options(&in, N, &o, NULL), WG_OK);
  CHECK(o.k == 18 && o.seed == 7); /* ceil(sqrt(300)) */
  CHECK_STATUS(wg_cluster(x, N, 1, &in, &a, NULL), WG_OK);
  CHECK_STATUS(wg_cluster(x, N, 1, &o, &b, NULL), WG_OK);
  for (i = 0; a && b && i < N; i++) same &= a->labels[i] == b->labels[i];
  CHECK(a && b && same && a->sse == b->sse);
  in.k = N + 1;
  CHECK_STATUS(wg_cluster_resolve_options(&in, N, &o2, &e), WG_ERR_INVALID_ARG);
  in.k = 0;
  in.method = (wg_cluster_method)9;
  CHECK_STATUS(wg_cluster_resolve_options(&in, N, &o2, &e), WG_ERR_INVALID_ARG);
  in.method = WG_CLUSTER_BEST;
  in.allocator.alloc = o.allocator.alloc; /* partial */
  CHECK_STATUS(wg_cluster_resolve_options(&in, N, &o2, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_cluster_resolve_options(NULL, -1, &o2, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_cluster_resolve_options(NULL, N, NULL, &e), WG_ERR_INVALID_ARG);
  wg_clustering_free(a);
  wg_clustering_free(b);
}

int main(void) {
  test_resolve_options();
  test_recovery();
  test_exact_1d();
  test_defaults_spread_determinism();
  test_invalid();
  test_nomem();
  test_assign_exact();
  test_assign_invalid();
  test_kmeans_fixed_point();
  test_best_large();
  return wgt_summary();
}
