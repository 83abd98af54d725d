/* Tests of section 3 (sparse): triplet assembly, orderings, symbolic
 * analysis, supernodal Cholesky against a dense Cholesky, error paths. */
#include "wgtest.h"

/* ---- helpers ------------------------------------------------------------- */

typedef struct trip {
  int n, nnz, cap;
  int *r, *c;
  double *v;
} trip;

static void trip_init(trip *t, int n) {
  t->n = n;
  t->nnz = 0;
  t->cap = 64;
  t->r = (int *)malloc(sizeof(int) * (size_t)t->cap);
  t->c = (int *)malloc(sizeof(int) * (size_t)t->cap);
  t->v = (double *)malloc(sizeof(double) * (size_t)t->cap);
}
static void trip_add(trip *t, int r, int c, double v) {
  if (t->nnz == t->cap) {
    t->cap *= 2;
    t->r = (int *)realloc(t->r, sizeof(int) * (size_t)t->cap);
    t->c = (int *)realloc(t->c, sizeof(int) * (size_t)t->cap);
    t->v = (double *)realloc(t->v, sizeof(double) * (size_t)t->cap);
  }
  t->r[t->nnz] = r;
  t->c[t->nnz] = c;
  t->v[t->nnz] = v;
  t->nnz++;
}
static void trip_free(trip *t) {
  free(t->r);
  free(t->c);
  free(t->v);
}
/* Symmetric entry: lower triangle stored. */
static void trip_sym(trip *t, int i, int j, double v) {
  if (i >= j) trip_add(t, i, j, v);
  else trip_add(t, j, i, v);
}

/* Random sparse SPD matrix: random off-diagonal entries (each block of
 * `bs` variables coupled as a dense bs x bs block), made diagonally
 * dominant so it is SPD. Lower triangle only; duplicates included. */
static wg_sparse *random_spd(wg_rng *rng, int nb, int bs, double density,
                             double *dense) {
  int n = nb * bs, I, J, a, b, i;
  trip t;
  wg_sparse *A = NULL;
  double *rowsum = (double *)calloc((size_t)n, sizeof(double));
  trip_init(&t, n);
  for (I = 0; I < nb; I++)
    for (J = 0; J < I; J++) {
      if (wg_rng_uniform(rng) >= density) continue;
      for (a = 0; a < bs; a++)
        for (b = 0; b < bs; b++) {
          double v = wg_rng_uniform(rng) * 2 - 1;
          int r = I * bs + a, c = J * bs + b;
          trip_sym(&t, r, c, v * 0.5);
          trip_sym(&t, r, c, v * 0.5); /* a duplicate */
          rowsum[r] += fabs(v);
          rowsum[c] += fabs(v);
        }
    }
  for (I = 0; I < nb; I++) /* dense diagonal blocks */
    for (a = 0; a < bs; a++)
      for (b = 0; b < a; b++) {
        double v = wg_rng_uniform(rng) * 0.2 - 0.1;
        trip_sym(&t, I * bs + a, I * bs + b, v);
        rowsum[I * bs + a] += fabs(v);
        rowsum[I * bs + b] += fabs(v);
      }
  for (i = 0; i < n; i++) trip_add(&t, i, i, rowsum[i] + 0.5 + wg_rng_uniform(rng));
  if (dense) {
    memset(dense, 0, sizeof(double) * (size_t)n * (size_t)n);
    for (i = 0; i < t.nnz; i++) {
      dense[t.r[i] * n + t.c[i]] += t.v[i];
      if (t.r[i] != t.c[i]) dense[t.c[i] * n + t.r[i]] += t.v[i];
    }
  }
  wg_sparse_from_triplets(n, n, t.nnz, t.r, t.c, t.v, NULL, &A, NULL);
  trip_free(&t);
  free(rowsum);
  return A;
}

/* y = A x for a symmetric matrix given by its lower triangle; also
 * |A||x| into ax (may be NULL). */
static void sym_matvec(const wg_sparse *A, const double *x, double *y,
                       double *ax) {
  int n = A->ncols, j, q;
  for (j = 0; j < n; j++) {
    y[j] = 0;
    if (ax) ax[j] = 0;
  }
  for (j = 0; j < n; j++)
    for (q = A->colptr[j]; q < A->colptr[j + 1]; q++) {
      int i = A->rowind[q];
      double v = A->values[q];
      if (i < j) continue;
      y[i] += v * x[j];
      if (ax) ax[i] += fabs(v * x[j]);
      if (i != j) {
        y[j] += v * x[i];
        if (ax) ax[j] += fabs(v * x[i]);
      }
    }
}

/* max_i |Ax-b|_i / (|A||x| + |b|)_i (componentwise backward error). */
static double backward_error(const wg_sparse *A, const double *x,
                             const double *b) {
  int n = A->ncols, i;
  double *y = (double *)malloc(sizeof(double) * (size_t)n + 8);
  double *ax = (double *)malloc(sizeof(double) * (size_t)n + 8);
  double worst = 0;
  sym_matvec(A, x, y, ax);
  for (i = 0; i < n; i++) {
    double den = ax[i] + fabs(b[i]);
    double e = den > 0 ? fabs(y[i] - b[i]) / den : fabs(y[i] - b[i]);
    if (!(e <= worst)) worst = e;
  }
  free(y);
  free(ax);
  return worst;
}

static int is_permutation(const int *p, int n) {
  int *seen = (int *)calloc((size_t)n + 1, sizeof(int)), i, ok = 1;
  for (i = 0; i < n; i++) {
    if (p[i] < 0 || p[i] >= n || seen[p[i]]) {
      ok = 0;
      break;
    }
    seen[p[i]] = 1;
  }
  free(seen);
  return ok;
}

/* ---- triplet assembly ---------------------------------------------------- */

static void test_triplets(void) {
  /* 3 x 4 with duplicates in reverse order and an explicit zero */
  int r[] = {2, 0, 2, 1, 0, 2, 1};
  int c[] = {3, 1, 3, 0, 1, 0, 2};
  double v[] = {1.5, 2.0, 0.25, -1.0, 3.0, 4.0, 0.0};
  wg_sparse *A = NULL;
  wg_error e;
  CHECK_STATUS(wg_sparse_from_triplets(3, 4, 7, r, c, v, NULL, &A, &e), WG_OK);
  if (!A) return;
  CHECK(A->nrows == 3 && A->ncols == 4);
  CHECK(A->colptr[0] == 0 && A->colptr[1] == 2 && A->colptr[2] == 3 &&
        A->colptr[3] == 4 && A->colptr[4] == 5);
  /* column 0: rows 1, 2 (sorted although given 1 then 2 ... and 2 first) */
  CHECK(A->rowind[0] == 1 && A->values[0] == -1.0);
  CHECK(A->rowind[1] == 2 && A->values[1] == 4.0);
  CHECK(A->rowind[2] == 0 && A->values[2] == 5.0);
  CHECK(A->rowind[3] == 1 && A->values[3] == 0.0);
  CHECK(A->rowind[4] == 2 && A->values[4] == 1.75);
  wg_sparse_free(A);
  wg_sparse_free(NULL);
  /* empty matrix */
  A = NULL;
  CHECK_STATUS(wg_sparse_from_triplets(0, 0, 0, NULL, NULL, NULL, NULL, &A, &e),
               WG_OK);
  CHECK(A && A->colptr[0] == 0);
  wg_sparse_free(A);
}

static void test_triplet_errors(void) {
  int r[] = {0, 5}, c[] = {0, 1};
  double v[] = {1.0, 2.0}, bad[2];
  wg_sparse *A = NULL;
  wg_error e;
  bad[0] = 1.0;
  bad[1] = 0.0;
  bad[1] = bad[1] / bad[1]; /* NaN */
  CHECK_STATUS(wg_sparse_from_triplets(3, 3, 2, r, c, v, NULL, &A, &e),
               WG_ERR_INDEX_RANGE);
  CHECK(e.index == 1 && A == NULL);
  r[1] = 1;
  CHECK_STATUS(wg_sparse_from_triplets(3, 3, 2, r, c, bad, NULL, &A, &e),
               WG_ERR_NONFINITE);
  CHECK(e.index == 1 && A == NULL);
  CHECK_STATUS(wg_sparse_from_triplets(-1, 3, 2, r, c, v, NULL, &A, &e),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_sparse_from_triplets(3, 3, 2, NULL, c, v, NULL, &A, &e),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_sparse_from_triplets(3, 3, 2, r, c, v, NULL, NULL, &e),
               WG_ERR_INVALID_ARG);
  c[0] = -1;
  CHECK_STATUS(wg_sparse_from_triplets(3, 3, 2, r, c, v, NULL, &A, &e),
               WG_ERR_INDEX_RANGE);
  CHECK(e.index == 0);
}

static void test_triplets_nomem(void) {
  int r[] = {2, 0, 2, 1}, c[] = {1, 1, 1, 0};
  double v[] = {1, 2, 3, 4};
  long k;
  int done = 0, all_nomem = 1, no_leak = 1;
  for (k = 1; k < 100 && !done; k++) {
    wgt_counting cnt;
    wg_allocator al = wgt_counting_allocator(&cnt, k);
    wg_sparse *A = NULL;
    wg_status s = wg_sparse_from_triplets(3, 3, 4, r, c, v, &al, &A, NULL);
    if (s == WG_OK) {
      done = 1;
      wg_sparse_free(A);
    } else if (s != WG_ERR_NOMEM || A != NULL) {
      all_nomem = 0;
    }
    if (cnt.live != 0) no_leak = 0;
  }
  CHECK(done);
  CHECK(all_nomem);
  CHECK(no_leak);
}

/* ---- factorisation against a dense Cholesky ------------------------------ */

/* 1: run the portable C kernels instead of the CPU's SIMD ones */
static int g_portable = 0;

static void check_against_dense(wg_rng *rng, int nb, int bs, double density,
                                wg_ordering ord, int opt_bs) {
  int n = nb * bs, i;
  double *D = (double *)malloc(sizeof(double) * (size_t)n * (size_t)n + 8);
  double *b = (double *)malloc(sizeof(double) * (size_t)n + 8);
  double *x = (double *)malloc(sizeof(double) * (size_t)n + 8);
  double *xd = (double *)malloc(sizeof(double) * (size_t)n + 8);
  wg_sparse *A = random_spd(rng, nb, bs, density, D);
  wg_cholesky *C = NULL;
  wg_cholesky_options o;
  wg_cholesky_info info;
  wg_error e;
  double maxdiff = 0, xmax = 0, be;
  memset(&o, 0, sizeof o);
  o.ordering = ord;
  o.block_size = opt_bs;
  o.portable_kernels = g_portable;
  CHECK(A != NULL);
  CHECK_STATUS(wg_cholesky_analyze(A, &o, &C, &e), WG_OK);
  if (!A || !C) return;
  CHECK(is_permutation(wg_cholesky_permutation(C), n));
  CHECK_STATUS(wg_cholesky_factor(C, A, &e), WG_OK);
  for (i = 0; i < n; i++) b[i] = wg_rng_uniform(rng) * 2 - 1;
  CHECK_STATUS(wg_cholesky_solve(C, b, x), WG_OK);
  be = backward_error(A, x, b);
  CHECKF(be < 1e-12, "n %d bs %d density %g: backward error %g", n, bs,
         density, be);
  CHECK(wgt_dense_cholesky(D, n));
  wgt_dense_subst(D, n, b, xd);
  for (i = 0; i < n; i++) {
    if (fabs(x[i] - xd[i]) > maxdiff) maxdiff = fabs(x[i] - xd[i]);
    if (fabs(xd[i]) > xmax) xmax = fabs(xd[i]);
  }
  CHECKF(maxdiff <= 1e-12 * (xmax + 1), "n %d: sparse vs dense differ by %g",
         n, maxdiff);
  /* solving in place (x and b alias) gives the same answer */
  memcpy(xd, b, sizeof(double) * (size_t)n);
  CHECK_STATUS(wg_cholesky_solve(C, xd, xd), WG_OK);
  CHECK(n == 0 || memcmp(xd, x, sizeof(double) * (size_t)n) == 0);
  /* refactor with scaled values: same pattern, the solution scales */
  for (i = 0; i < A->colptr[n]; i++) A->values[i] *= 2.0;
  CHECK_STATUS(wg_cholesky_factor(C, A, &e), WG_OK);
  CHECK_STATUS(wg_cholesky_solve(C, b, xd), WG_OK);
  maxdiff = 0;
  for (i = 0; i < n; i++)
    if (fabs(2 * xd[i] - x[i]) > maxdiff) maxdiff = fabs(2 * xd[i] - x[i]);
  CHECKF(maxdiff <= 1e-12 * (xmax + 1), "refactor differs by %g", maxdiff);
  wg_cholesky_get_info(C, &info);
  CHECK(info.n == n && info.factor_nnz >= (size_t)n && info.flops >= n);
  wg_cholesky_free(C);
  wg_sparse_free(A);
  free(D);
  free(b);
  free(x);
  free(xd);
}

static void test_random_dense_comparison(void) {
  wg_rng rng;
  int t;
  wg_rng_seed(&rng, 7);
  for (t = 0; t < 4; t++) {
    wg_ordering ord = t == 0   ? WG_ORDERING_NATURAL
                      : t == 1 ? WG_ORDERING_AMD
                      : t == 2 ? WG_ORDERING_DEFAULT
                               : WG_ORDERING_NESTED_DISSECTION;
    check_against_dense(&rng, 1, 1, 0.5, ord, 0);
    check_against_dense(&rng, 12, 1, 0.3, ord, 0);
    check_against_dense(&rng, 60, 1, 0.05, ord, 0);
    check_against_dense(&rng, 150, 1, 0.02, ord, 0);
    check_against_dense(&rng, 80, 1, 0.5, ord, 0);
    check_against_dense(&rng, 40, 3, 0.1, ord, 3);
    check_against_dense(&rng, 100, 3, 0.03, ord, 3);
    check_against_dense(&rng, 50, 3, 0.08, ord, 0);
    check_against_dense(&rng, 30, 2, 0.1, ord, 3); /* n not a multiple of 3 */
  }
  /* the same with the portable kernels (the SIMD ones are the default on
     CPUs that have them) */
  g_portable = 1;
  check_against_dense(&rng, 150, 1, 0.02, WG_ORDERING_AMD, 0);
  check_against_dense(&rng, 80, 1, 0.5, WG_ORDERING_AMD, 0);
  check_against_dense(&rng, 100, 3, 0.03, WG_ORDERING_DEFAULT, 3);
  g_portable = 0;
}

/* Larger random matrices: residual only (no dense copy). */
static void test_random_large(void) {
  wg_rng rng;
  int t;
  wg_rng_seed(&rng, 11);
  for (t = 0; t < 6; t++) {
    int nb = t < 2 ? 2000 : 700, bs = t < 2 ? 1 : 3, n = nb * bs, i;
    double dens = t % 2 ? 0.002 : 0.004;
    wg_sparse *A = random_spd(&rng, nb, bs, dens, NULL);
    wg_cholesky *C = NULL;
    wg_cholesky_options o;
    double *b = (double *)malloc(sizeof(double) * (size_t)n);
    double *x = (double *)malloc(sizeof(double) * (size_t)n);
    double be;
    memset(&o, 0, sizeof o);
    o.block_size = bs;
    if (t >= 4) o.ordering = WG_ORDERING_NESTED_DISSECTION;
    CHECK_STATUS(wg_cholesky_analyze(A, &o, &C, NULL), WG_OK);
    CHECK(is_permutation(wg_cholesky_permutation(C), n));
    CHECK_STATUS(wg_cholesky_factor(C, A, NULL), WG_OK);
    for (i = 0; i < n; i++) b[i] = wg_rng_normal(&rng);
    CHECK_STATUS(wg_cholesky_solve(C, b, x), WG_OK);
    be = backward_error(A, x, b);
    CHECKF(be < 1e-12, "large n %d: backward error %g", n, be);
    wg_cholesky_free(C);
    wg_sparse_free(A);
    free(b);
    free(x);
  }
}


/* ---- errors --------------------------------------------------------------- */

/* Tridiagonal (2, -1) with A(5,5) = 0.5: with the natural ordering the
 * pivots are (k+2)/(k+1) until pivot 5 = 0.5 - 5/6 < 0. */
static void test_not_posdef(void) {
  trip t;
  int i, n = 10;
  wg_sparse *A = NULL;
  wg_cholesky *C = NULL;
  wg_cholesky_options o;
  wg_error e;
  double one = 1, x[10];
  memset(&o, 0, sizeof o);
  o.ordering = WG_ORDERING_NATURAL;
  trip_init(&t, n);
  for (i = 0; i < n; i++) trip_add(&t, i, i, i == 5 ? 0.5 : 2.0);
  for (i = 1; i < n; i++) trip_add(&t, i, i - 1, -1.0);
  CHECK_STATUS(wg_sparse_from_triplets(n, n, t.nnz, t.r, t.c, t.v, NULL, &A, &e),
               WG_OK);
  CHECK_STATUS(wg_cholesky_analyze(A, &o, &C, &e), WG_OK);
  CHECK_STATUS(wg_cholesky_factor(C, A, &e), WG_ERR_NOT_POSDEF);
  CHECK(e.index == 5);
  CHECK_STATUS(wg_cholesky_solve(C, &one, x), WG_ERR_INVALID_ARG);
  wg_cholesky_free(C);
  wg_sparse_free(A);
  trip_free(&t);
  /* any ordering: column 7 decoupled with a negative diagonal, the rest a
   * 2-D Laplacian-like SPD coupling */
  for (i = 0; i < 3; i++) {
    int k;
    trip_init(&t, 30);
    for (k = 0; k < 30; k++) trip_add(&t, k, k, k == 7 ? -1.0 : 4.0);
    for (k = 1; k < 30; k++)
      if (k != 7 && k - 1 != 7) trip_add(&t, k, k - 1, -1.0);
    for (k = 6; k < 30; k++)
      if (k != 7 && k - 6 != 7) trip_add(&t, k, k - 6, -1.0);
    A = NULL;
    C = NULL;
    o.ordering = i == 0 ? WG_ORDERING_NATURAL : WG_ORDERING_AMD;
    o.block_size = i == 2 ? 3 : 0;
    wg_sparse_from_triplets(30, 30, t.nnz, t.r, t.c, t.v, NULL, &A, NULL);
    CHECK_STATUS(wg_cholesky_analyze(A, &o, &C, &e), WG_OK);
    CHECK_STATUS(wg_cholesky_factor(C, A, &e), WG_ERR_NOT_POSDEF);
    CHECKF(e.index == 7, "ordering %d: pivot index %ld", i, e.index);
    /* a corrected value factors again on the same analysis */
    for (k = 0; k < A->colptr[30]; k++)
      if (A->values[k] == -1.0 && A->rowind[k] == 7) A->values[k] = 4.0;
    CHECK_STATUS(wg_cholesky_factor(C, A, &e), WG_OK);
    wg_cholesky_free(C);
    wg_sparse_free(A);
    trip_free(&t);
  }
}

static void test_invalid_arguments(void) {
  int r[] = {0, 1, 2, 1}, c[] = {0, 1, 2, 0};
  double v[] = {4, 4, 4, 1}, nan_ = 0.0;
  wg_sparse *A = NULL, *B = NULL, *R = NULL;
  wg_cholesky *C = NULL;
  wg_error e;
  int saved;
  nan_ = nan_ / nan_;
  wg_sparse_from_triplets(3, 3, 4, r, c, v, NULL, &A, NULL);
  wg_sparse_from_triplets(3, 4, 4, r, c, v, NULL, &R, NULL);
  wg_sparse_from_triplets(3, 3, 3, r, c, v, NULL, &B, NULL);
  CHECK_STATUS(wg_cholesky_analyze(NULL, NULL, &C, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_cholesky_analyze(A, NULL, NULL, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_cholesky_analyze(R, NULL, &C, &e), WG_ERR_INVALID_ARG);
  CHECK(C == NULL);
  /* bad colptr */
  saved = A->colptr[1];
  A->colptr[1] = 3;
  A->colptr[2] = 2;
  CHECK_STATUS(wg_cholesky_analyze(A, NULL, &C, &e), WG_ERR_INVALID_ARG);
  CHECK(e.index == 1);
  A->colptr[1] = saved;
  A->colptr[2] = 3;
  A->colptr[0] = 1;
  CHECK_STATUS(wg_cholesky_analyze(A, NULL, &C, &e), WG_ERR_INVALID_ARG);
  A->colptr[0] = 0;
  /* unsorted rows, row out of range */
  A->rowind[0] = 1;
  A->rowind[1] = 0;
  CHECK_STATUS(wg_cholesky_analyze(A, NULL, &C, &e), WG_ERR_INVALID_ARG);
  A->rowind[0] = 0;
  A->rowind[1] = 7;
  CHECK_STATUS(wg_cholesky_analyze(A, NULL, &C, &e), WG_ERR_INDEX_RANGE);
  CHECK(e.index == 0);
  A->rowind[1] = 1;
  {
    /* options out of range are refused, not coerced to a default */
    wg_cholesky_options o;
    memset(&o, 0, sizeof o);
    o.ordering = (wg_ordering)99;
    CHECK(wg_cholesky_analyze(A, &o, &C, &e) == WG_ERR_INVALID_ARG && !C &&
          strstr(e.what, "unknown ordering 99"));
    o.ordering = (wg_ordering)-1;
    CHECK(wg_cholesky_analyze(A, &o, &C, &e) == WG_ERR_INVALID_ARG && !C);
    o.ordering = WG_ORDERING_AMD;
    o.block_size = -3;
    CHECK(wg_cholesky_analyze(A, &o, &C, &e) == WG_ERR_INVALID_ARG && !C &&
          strstr(e.what, "block size -3"));
    o.block_size = 0; /* scalar, as 1 */
    CHECK_STATUS(wg_cholesky_analyze(A, &o, &C, &e), WG_OK);
    wg_cholesky_free(C);
    C = NULL;
  }
  CHECK_STATUS(wg_cholesky_analyze(A, NULL, &C, &e), WG_OK);
  CHECK_STATUS(wg_cholesky_factor(NULL, A, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_cholesky_factor(C, NULL, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_cholesky_factor(C, B, &e), WG_ERR_INVALID_ARG);
  A->values[2] = nan_;
  CHECK_STATUS(wg_cholesky_factor(C, A, &e), WG_ERR_NONFINITE);
  CHECK(e.index == 1);
  A->values[2] = 4;
  CHECK_STATUS(wg_cholesky_factor(C, A, &e), WG_OK);
  CHECK_STATUS(wg_cholesky_solve(C, NULL, v), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_cholesky_solve(NULL, v, v), WG_ERR_INVALID_ARG);
  wg_cholesky_free(C);
  wg_cholesky_free(NULL);
  wg_sparse_free(A);
  wg_sparse_free(B);
  wg_sparse_free(R);
}

static wg_sparse *grid_laplacian(int m, int bs);

/* Fail the k-th allocation of analyze for every k until it succeeds; the
 * factorisation itself must not allocate at all. Cases: natural, AMD,
 * AMD on 3-blocks, and the default (AMD and nested dissection compared)
 * on a grid large enough to be dissected. */
static void test_cholesky_nomem(void) {
  wg_rng rng;
  int t;
  wg_rng_seed(&rng, 3);
  for (t = 0; t < 4; t++) {
    wg_sparse *A = t == 3 ? grid_laplacian(22, 1)
                          : random_spd(&rng, 30, t == 2 ? 3 : 1, 0.15, NULL);
    long k;
    int done = 0, all_nomem = 1, no_leak = 1;
    for (k = 1; k < 5000 && !done; k++) {
      wgt_counting cnt;
      wg_cholesky_options o;
      wg_cholesky *C = NULL;
      wg_status s;
      memset(&o, 0, sizeof o);
      o.allocator = wgt_counting_allocator(&cnt, k);
      o.ordering = t == 0 ? WG_ORDERING_NATURAL
                   : t == 3 ? WG_ORDERING_DEFAULT : WG_ORDERING_AMD;
      o.block_size = t == 2 ? 3 : 1;
      s = wg_cholesky_analyze(A, &o, &C, NULL);
      if (s == WG_OK) {
        long before = cnt.calls;
        done = 1;
        cnt.fail_at = 0;
        CHECK_STATUS(wg_cholesky_factor(C, A, NULL), WG_OK);
        CHECKF(cnt.calls == before, "factor allocated %ld times",
               cnt.calls - before);
        wg_cholesky_free(C);
      } else if (s != WG_ERR_NOMEM || C != NULL) {
        all_nomem = 0;
      }
      if (cnt.live != 0) no_leak = 0;
    }
    CHECK(done);
    CHECK(all_nomem);
    CHECK(no_leak);
    wg_sparse_free(A);
  }
}

/* ---- fill on a grid ------------------------------------------------------- */

/* 5-point Laplacian on an m x m grid (node k = j*m + i), each node a dense
 * bs x bs block (bs = 1 or 3). */
static wg_sparse *grid_laplacian(int m, int bs) {
  trip t;
  int i, j, a, b, n = m * m * bs;
  wg_sparse *A = NULL;
  trip_init(&t, n);
  for (j = 0; j < m; j++)
    for (i = 0; i < m; i++) {
      int k = j * m + i, nb[2], q;
      nb[0] = i + 1 < m ? k + 1 : -1;
      nb[1] = j + 1 < m ? k + m : -1;
      for (a = 0; a < bs; a++)
        for (b = 0; b <= a; b++)
          trip_add(&t, k * bs + a, k * bs + b, a == b ? 8.0 + bs : 0.5);
      for (q = 0; q < 2; q++)
        if (nb[q] >= 0)
          for (a = 0; a < bs; a++)
            for (b = 0; b < bs; b++)
              trip_add(&t, nb[q] * bs + a, k * bs + b, a == b ? -1.0 : -0.25);
    }
  wg_sparse_from_triplets(n, n, t.nnz, t.r, t.c, t.v, NULL, &A, NULL);
  trip_free(&t);
  return A;
}

/* Natural ordering of the m x m grid: the first grid row is a path (row k
 * of L holds k - 1 and k), every later row of L fills the band from k - m
 * to k (the row subtree of k - m is the chain k - m .. k - 1), so
 * nnz(L) = 1 + 2 (m - 1) + (m^2 - m)(m + 1); with dense 3 x 3 blocks each
 * block column of c blocks gives columns of 3c, 3c - 1, 3c - 2 entries:
 * 9 nnz(L_blocks) - 3 m^2. */
static void test_grid_fill(void) {
  int m, bs;
  for (bs = 1; bs <= 3; bs += 2)
    for (m = 5; m <= 40; m += 7) {
      wg_sparse *A = grid_laplacian(m, bs);
      wg_cholesky_options o;
      wg_cholesky *nat = NULL, *amd = NULL, *nd = NULL;
      wg_cholesky_info inat, iamd, ind;
      size_t expect = 0;
      int k, n = A->ncols;
      double *b = (double *)malloc(sizeof(double) * (size_t)n);
      double *x = (double *)malloc(sizeof(double) * (size_t)n);
      expect = 1 + 2 * (size_t)(m - 1) + (size_t)(m * m - m) * (size_t)(m + 1);
      if (bs == 3) expect = 9 * expect - 3 * (size_t)(m * m);
      memset(&o, 0, sizeof o);
      o.ordering = WG_ORDERING_NATURAL;
      o.block_size = bs;
      CHECK_STATUS(wg_cholesky_analyze(A, &o, &nat, NULL), WG_OK);
      o.ordering = WG_ORDERING_AMD;
      CHECK_STATUS(wg_cholesky_analyze(A, &o, &amd, NULL), WG_OK);
      o.ordering = WG_ORDERING_NESTED_DISSECTION;
      CHECK_STATUS(wg_cholesky_analyze(A, &o, &nd, NULL), WG_OK);
      if (!nat || !amd || !nd) return;
      wg_cholesky_get_info(nat, &inat);
      wg_cholesky_get_info(amd, &iamd);
      wg_cholesky_get_info(nd, &ind);
      CHECK(is_permutation(wg_cholesky_permutation(nd), n));
      if (m >= 26)
        CHECKF(2 * ind.factor_nnz < inat.factor_nnz,
               "grid %d bs %d: ND nnz(L) %lu, natural %lu", m, bs,
               (unsigned long)ind.factor_nnz, (unsigned long)inat.factor_nnz);
      CHECK_STATUS(wg_cholesky_factor(nd, A, NULL), WG_OK);
      for (k = 0; k < n; k++) b[k] = sin(k * 0.3);
      CHECK_STATUS(wg_cholesky_solve(nd, b, x), WG_OK);
      CHECK(backward_error(A, x, b) < 1e-12);
      wg_cholesky_free(nd);
      CHECKF(inat.factor_nnz == expect, "grid %d bs %d: natural nnz(L) %lu, "
             "expected %lu", m, bs, (unsigned long)inat.factor_nnz,
             (unsigned long)expect);
      CHECK(inat.factor_storage >= inat.factor_nnz);
      CHECK(is_permutation(wg_cholesky_permutation(amd), n));
      if (m >= 12)
        CHECKF(iamd.factor_nnz < inat.factor_nnz,
               "grid %d bs %d: AMD nnz(L) %lu not below natural %lu", m, bs,
               (unsigned long)iamd.factor_nnz, (unsigned long)inat.factor_nnz);
      if (m >= 26) /* asymptotically O(n log n) against O(n^1.5) */
        CHECKF(2 * iamd.factor_nnz < inat.factor_nnz,
               "grid %d bs %d: AMD nnz(L) %lu, natural %lu", m, bs,
               (unsigned long)iamd.factor_nnz, (unsigned long)inat.factor_nnz);
      /* the block ordering keeps each 3-block together, in order */
      if (bs == 3) {
        const int *p = wg_cholesky_permutation(amd);
        int ok = 1;
        for (k = 0; k < n; k += 3)
          ok &= p[k] % 3 == 0 && p[k + 1] == p[k] + 1 && p[k + 2] == p[k] + 2;
        CHECK(ok);
      }
      CHECK_STATUS(wg_cholesky_factor(nat, A, NULL), WG_OK);
      CHECK_STATUS(wg_cholesky_factor(amd, A, NULL), WG_OK);
      for (k = 0; k < n; k++) b[k] = cos(k * 0.7);
      CHECK_STATUS(wg_cholesky_solve(amd, b, x), WG_OK);
      CHECK(backward_error(A, x, b) < 1e-12);
      CHECK_STATUS(wg_cholesky_solve(nat, b, x), WG_OK);
      CHECK(backward_error(A, x, b) < 1e-12);
      wg_cholesky_free(nat);
      wg_cholesky_free(amd);
      wg_sparse_free(A);
      free(b);
      free(x);
    }
}

/* A dense 300-column supernode that updates a dense 100-column one (natural
 * ordering): the dense kernels' panels and k-blocking, against the dense
 * Cholesky. */
static void test_large_supernodes(int portable) {
  int n = 400, i, j;
  trip t;
  wg_sparse *A = NULL;
  wg_cholesky *C = NULL;
  wg_cholesky_options o;
  wg_cholesky_info info;
  wg_rng rng;
  double *D = (double *)calloc((size_t)n * n, sizeof(double));
  double *b = (double *)malloc(sizeof(double) * (size_t)n);
  double *x = (double *)malloc(sizeof(double) * (size_t)n);
  double *xd = (double *)malloc(sizeof(double) * (size_t)n);
  double diff = 0, xmax = 0;
  wg_rng_seed(&rng, 99);
  trip_init(&t, n);
  for (j = 0; j < n; j++)
    for (i = j; i < n; i++) {
      double v;
      if (j < 300 && i >= 350) continue; /* block 1 meets rows 300..349 */
      v = i == j ? n : wg_rng_uniform(&rng) - 0.5;
      trip_add(&t, i, j, v);
      D[i * n + j] = D[j * n + i] = v;
    }
  wg_sparse_from_triplets(n, n, t.nnz, t.r, t.c, t.v, NULL, &A, NULL);
  memset(&o, 0, sizeof o);
  o.ordering = WG_ORDERING_NATURAL;
  o.portable_kernels = portable;
  CHECK_STATUS(wg_cholesky_analyze(A, &o, &C, NULL), WG_OK);
  if (!C) return;
  wg_cholesky_get_info(C, &info);
  CHECKF(info.supernodes == 2, "supernodes %d", info.supernodes);
  CHECK_STATUS(wg_cholesky_factor(C, A, NULL), WG_OK);
  for (i = 0; i < n; i++) b[i] = wg_rng_normal(&rng);
  CHECK_STATUS(wg_cholesky_solve(C, b, x), WG_OK);
  CHECK(backward_error(A, x, b) < 1e-12);
  CHECK(wgt_dense_cholesky(D, n));
  wgt_dense_subst(D, n, b, xd);
  for (i = 0; i < n; i++) {
    if (fabs(x[i] - xd[i]) > diff) diff = fabs(x[i] - xd[i]);
    if (fabs(xd[i]) > xmax) xmax = fabs(xd[i]);
  }
  CHECKF(diff <= 1e-13 * (1 + xmax), "large supernodes: differ by %g", diff);
  wg_cholesky_free(C);
  wg_sparse_free(A);
  trip_free(&t);
  free(D);
  free(b);
  free(x);
  free(xd);
}

/* A structurally missing diagonal is a zero pivot. */
static void test_missing_diagonal(void) {
  int r[] = {1, 2}, c[] = {0, 2};
  double v[] = {1.0, 3.0};
  wg_sparse *A = NULL;
  wg_cholesky *C = NULL;
  wg_cholesky_options o;
  wg_error e;
  memset(&o, 0, sizeof o);
  o.ordering = WG_ORDERING_NATURAL;
  wg_sparse_from_triplets(3, 3, 2, r, c, v, NULL, &A, NULL);
  CHECK_STATUS(wg_cholesky_analyze(A, &o, &C, &e), WG_OK);
  CHECK_STATUS(wg_cholesky_factor(C, A, &e), WG_ERR_NOT_POSDEF);
  CHECK(e.index == 0);
  wg_cholesky_free(C);
  wg_sparse_free(A);
}

/* An arrow matrix with its dense row first: natural order fills L
 * completely; AMD leaves the dense row out and orders it last, so L has at
 * most 3 entries per column. */
static void test_dense_row(void) {
  int n = 3000, i;
  trip t;
  wg_sparse *A = NULL;
  wg_cholesky *C = NULL;
  wg_cholesky_options o;
  wg_cholesky_info info;
  double *b = (double *)malloc(sizeof(double) * (size_t)n);
  double *x = (double *)malloc(sizeof(double) * (size_t)n);
  trip_init(&t, n);
  trip_add(&t, 0, 0, (double)n);
  for (i = 1; i < n; i++) {
    trip_add(&t, i, i, 4.0);
    trip_add(&t, i, 0, 1.0);
    if (i > 1) trip_add(&t, i, i - 1, -1.0);
  }
  wg_sparse_from_triplets(n, n, t.nnz, t.r, t.c, t.v, NULL, &A, NULL);
  memset(&o, 0, sizeof o);
  o.ordering = WG_ORDERING_AMD;
  CHECK_STATUS(wg_cholesky_analyze(A, &o, &C, NULL), WG_OK);
  if (!C) return;
  wg_cholesky_get_info(C, &info);
  CHECKF(info.factor_nnz <= 3 * (size_t)n, "arrow: nnz(L) %lu",
         (unsigned long)info.factor_nnz);
  CHECK(wg_cholesky_permutation(C)[n - 1] == 0);
  CHECK_STATUS(wg_cholesky_factor(C, A, NULL), WG_OK);
  for (i = 0; i < n; i++) b[i] = 1.0 / (i + 1);
  CHECK_STATUS(wg_cholesky_solve(C, b, x), WG_OK);
  CHECK(backward_error(A, x, b) < 1e-12);
  wg_cholesky_free(C);
  wg_sparse_free(A);
  trip_free(&t);
  free(b);
  free(x);
}

/* The empty matrix: analyse, factor, solve all succeed and do nothing. */
static void test_empty_matrix(void) {
  wg_sparse *A = NULL;
  wg_cholesky *C = NULL;
  wg_cholesky_info info;
  double b = 1.0, x = 2.0;
  CHECK_STATUS(wg_sparse_from_triplets(0, 0, 0, NULL, NULL, NULL, NULL, &A, NULL),
               WG_OK);
  CHECK_STATUS(wg_cholesky_analyze(A, NULL, &C, NULL), WG_OK);
  CHECK_STATUS(wg_cholesky_factor(C, A, NULL), WG_OK);
  CHECK_STATUS(wg_cholesky_solve(C, &b, &x), WG_OK);
  CHECK(x == 2.0);
  wg_cholesky_get_info(C, &info);
  CHECK(info.n == 0 && info.factor_nnz == 0 && info.supernodes == 0);
  wg_cholesky_get_info(NULL, &info);
  CHECK(info.n == 0);
  CHECK(wg_cholesky_permutation(NULL) == NULL);
  wg_cholesky_free(C);
  wg_sparse_free(A);
}

/* Random patterns and values, often indefinite, empty columns included,
 * every ordering: analysis succeeds, the factorisation succeeds or reports
 * NOT_POSDEF at a valid column, nothing crashes (ASan build). */
static void test_random_indefinite(void) {
  wg_rng rng;
  int t, ok = 1;
  wg_rng_seed(&rng, 5);
  for (t = 0; t < 60; t++) {
    int n = 1 + (int)wg_rng_below(&rng, 120), k, nnz = (int)wg_rng_below(&rng, 4 * (uint64_t)n + 1);
    trip tr;
    wg_sparse *A = NULL;
    wg_cholesky *C = NULL;
    wg_cholesky_options o;
    wg_error e;
    wg_status st;
    trip_init(&tr, n);
    for (k = 0; k < nnz; k++)
      trip_add(&tr, (int)wg_rng_below(&rng, (uint64_t)n),
               (int)wg_rng_below(&rng, (uint64_t)n), wg_rng_normal(&rng));
    wg_sparse_from_triplets(n, n, tr.nnz, tr.r, tr.c, tr.v, NULL, &A, NULL);
    memset(&o, 0, sizeof o);
    o.ordering = (wg_ordering)(t % 4);
    o.block_size = t % 3 == 0 ? 3 : 1;
    st = wg_cholesky_analyze(A, &o, &C, &e);
    ok &= st == WG_OK;
    if (st == WG_OK) {
      st = wg_cholesky_factor(C, A, &e);
      ok &= st == WG_OK || (st == WG_ERR_NOT_POSDEF && e.index >= 0 &&
                            e.index < n);
    }
    wg_cholesky_free(C);
    wg_sparse_free(A);
    trip_free(&tr);
  }
  CHECK(ok);
}

/* The resolved defaults (block size 1, the default ordering kept, the
 * allocator filled in) and the values the analysis rejects. */
static void test_resolve_options(void) {
  wg_cholesky_options o, in;
  wg_error e;
  CHECK_STATUS(wg_cholesky_resolve_options(NULL, &o, NULL), WG_OK);
  CHECK(o.ordering == WG_ORDERING_DEFAULT && o.block_size == 1 &&
        o.portable_kernels == 0 && o.allocator.alloc && o.allocator.free);
  memset(&in, 0, sizeof in);
  in.ordering = WG_ORDERING_NESTED_DISSECTION;
  in.block_size = 3;
  in.portable_kernels = 5;
  CHECK_STATUS(wg_cholesky_resolve_options(&in, &o, NULL), WG_OK);
  CHECK(o.ordering == WG_ORDERING_NESTED_DISSECTION && o.block_size == 3 &&
        o.portable_kernels == 1);
  in.block_size = -2;
  CHECK_STATUS(wg_cholesky_resolve_options(&in, &o, &e), WG_ERR_INVALID_ARG);
  in.block_size = 0;
  in.ordering = (wg_ordering)9;
  CHECK_STATUS(wg_cholesky_resolve_options(&in, &o, &e), WG_ERR_INVALID_ARG);
  in.ordering = WG_ORDERING_AMD;
  in.allocator.free = o.allocator.free; /* partial */
  CHECK_STATUS(wg_cholesky_resolve_options(&in, &o, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_cholesky_resolve_options(NULL, NULL, &e), WG_ERR_INVALID_ARG);
}

int main(void) {
  test_resolve_options();
  test_triplets();
  test_triplet_errors();
  test_triplets_nomem();
  test_random_dense_comparison();
  test_random_large();
  test_not_posdef();
  test_invalid_arguments();
  test_cholesky_nomem();
  test_grid_fill();
  test_large_supernodes(0);
  test_large_supernodes(1);
  test_missing_diagonal();
  test_dense_row();
  test_empty_matrix();
  test_random_indefinite();
  return wgt_summary();
}
