/* wg_panel_fewest_molds (section panel): the fewest molds that meet a gap
 * and a kink tolerance. A plane needs one mold at any tolerance; a
 * tolerance nothing meets returns the fit at one mold per panel, not met;
 * on a surface of revolution the answer's own full fit meets the
 * tolerances (recomputed here from its seam samples, at the percentile),
 * the count just below it failed, the curve is increasing and holds every
 * fit's figures; the percentile is the nearest rank; bad options are
 * rejected with the place. */
#include "wgtest.h"

static const double PI = 3.14159265358979323846;

static void plane(double u, double v, void *user, double o[3]) {
  (void)user;
  o[0] = u + 0.1 * v;
  o[1] = v;
  o[2] = 0.3 * u - 0.2 * v;
}
/* rho = 3 + cos v, z = 2 v: bands of congruent panels */
static void vase(double u, double v, void *user, double o[3]) {
  double r = 3 + cos(v);
  (void)user;
  o[0] = r * cos(u);
  o[1] = r * sin(u);
  o[2] = 2 * v;
}

static int cmp_d(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* The p-th percentile by nearest rank, computed here independently. */
static double nearest_rank(const double *v, int n, double p, double scale) {
  double *t = (double *)malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
  double x;
  int r;
  if (!t || n == 0) {
    free(t);
    return 0;
  }
  memcpy(t, v, sizeof(double) * (size_t)n);
  qsort(t, (size_t)n, sizeof(double), cmp_d);
  r = (int)ceil(p * n / 100.0) - 1;
  x = scale * t[r < 0 ? 0 : r];
  free(t);
  return x;
}

/* The answer's invariants; max_full: the full fits allowed (4 where the
 * first full fits settle it, the searches below but one). */
static void check_answer_within(const char *what, const wg_panel_result *r,
                                const wg_molds_search_report *q,
                                const wg_molds_search_options *o, int n,
                                int max_full) {
  double pct = o->percentile > 0 ? o->percentile : 100, deg = 180 / PI;
  double gap = nearest_rank(r->seam_gap, r->num_seam_samples, pct, 1);
  double kink = nearest_rank(r->seam_kink, r->num_seam_samples, pct, deg);
  int i, sorted = 1, has = 0, below_failed = q->molds == 1;
  CHECKF(r->num_molds == q->molds && q->gap == gap && q->kink_deg == kink,
         "%s: %d molds (report %d), gap %g/%g, kink %g/%g", what, r->num_molds,
         q->molds, q->gap, gap, q->kink_deg, kink);
  CHECKF(q->met == (gap <= o->gap_tol && kink <= o->kink_tol_deg), "%s: met %d",
         what, q->met);
  for (i = 0; i < q->curve_points; i++) {
    if (i && q->curve_molds[i] <= q->curve_molds[i - 1]) sorted = 0;
    if (q->curve_molds[i] == q->molds)
      has = q->curve_gap[i] == gap && q->curve_kink_deg[i] == kink;
    if (q->curve_molds[i] == q->molds - 1)
      below_failed = q->curve_gap[i] > o->gap_tol ||
                     q->curve_kink_deg[i] > o->kink_tol_deg;
  }
  CHECKF(sorted && has && q->curve_points >= 1 && q->curve_molds[0] >= 1 &&
             q->curve_molds[q->curve_points - 1] <= n,
         "%s: curve of %d points", what, q->curve_points);
  /* "fewest": the count below the answer was tried and failed */
  CHECKF(!q->met || below_failed, "%s: %d molds, but %d was not shown to fail",
         what, q->molds, q->molds - 1);
  CHECKF(q->probes >= 1 && q->full_fits >= 1 && q->full_fits <= max_full &&
             q->probes <= 2 * (int)ceil(log((double)n) / log(2.0)) + 2,
         "%s: %d probes, %d full fits", what, q->probes, q->full_fits);
}
static void check_answer(const char *what, const wg_panel_result *r,
                         const wg_molds_search_report *q,
                         const wg_molds_search_options *o, int n) {
  check_answer_within(what, r, q, o, n, 4);
}

/* The search's answer is wg_panel_solve's fit at that count, bit for bit:
 * the search shares one setup, one fit of every panel alone and the
 * features between its fits, which must not change what they compute. */
static void same_as_solve(const char *what, const wg_mesh *m,
                          const wg_molds_search_options *o, int molds,
                          const wg_panel_result *r) {
  wg_panel_options po = o->panel;
  wg_panel_result *s = NULL;
  int n = m->num_faces, same;
  po.molds = molds;
  CHECK_STATUS(wg_panel_solve(m, &po, &s, NULL), WG_OK);
  if (!s) return;
  same = s->num_molds == r->num_molds && s->num_coeffs == r->num_coeffs &&
         s->lm_iterations == r->lm_iterations &&
         !memcmp(s->labels, r->labels, sizeof(int) * (size_t)n) &&
         !memcmp(s->coeffs, r->coeffs,
                 sizeof(double) * (size_t)(s->num_molds * s->num_coeffs)) &&
         !memcmp(s->rotation, r->rotation, sizeof(double) * 9 * (size_t)n) &&
         !memcmp(s->translation, r->translation,
                 sizeof(double) * 3 * (size_t)n) &&
         !memcmp(s->features, r->features,
                 sizeof(double) * (size_t)(n * s->feature_dim)) &&
         s->report.cost == r->report.cost &&
         s->report.gap_max == r->report.gap_max &&
         s->report.kink_max_deg == r->report.kink_max_deg &&
         s->cluster_spread_rms == r->cluster_spread_rms &&
         s->have_baseline == r->have_baseline &&
         s->baseline.cost == r->baseline.cost;
  CHECKF(same, "%s: the search's fit at %d molds differs from wg_panel_solve's "
         "(cost %.17g against %.17g)", what, molds, r->report.cost,
         s->report.cost);
  wg_panel_result_free(s);
}

/* Allocation failure at every call of a small search: WG_ERR_NOMEM, no
 * result and no block left alive, until it succeeds. */
static void test_search_nomem(void) {
  wg_mesh *m = wgt_grid(vase, NULL, 3, 2, 0, 2 * PI, 0, 2.5, 1, 0);
  long k, step = wgt_quick() ? 7 : 1;
  int done = 0, bad = 0;
  for (k = 1; k < 100000 && !done && !bad; k += step) {
    wgt_counting c;
    wg_molds_search_options o;
    wg_molds_search_report q;
    wg_panel_result *r = NULL;
    wg_status st;
    memset(&o, 0, sizeof o);
    o.gap_tol = 1e-3;
    o.kink_tol_deg = 1;
    o.panel.max_iterations = 1;
    o.probe_iterations = 1;
    o.panel.allocator = wgt_counting_allocator(&c, k);
    st = wg_panel_fewest_molds(m, &o, &r, &q, NULL);
    if (st == WG_OK) done = 1;
    else if (st != WG_ERR_NOMEM || r) bad = 1;
    wg_panel_result_free(r);
    if (c.live) bad = 1;
    CHECKF(!bad, "search: failing allocation %ld gave %s, %ld blocks live", k,
           wg_status_string(st), c.live);
  }
  CHECKF(done, "search never succeeded (%ld allocations tried)", k);
  if (step > 1)
    wgt_quick_note("search: allocation failure at every 7th call (every call "
                   "in the full variant)");
  wg_mesh_free(m);
}

static void test_plane(void) {
  wg_mesh *m = wgt_grid(plane, NULL, 6, 5, 0, 5, 0, 4, 0, 0);
  wg_molds_search_options o;
  wg_molds_search_report q;
  wg_panel_result *r = NULL;
  memset(&o, 0, sizeof o);
  o.gap_tol = 1e-9;
  o.kink_tol_deg = 1e-6;
  CHECK_STATUS(wg_panel_fewest_molds(m, &o, &r, &q, NULL), WG_OK);
  if (r) {
    CHECK(q.met == 1 && q.molds == 1);
    check_answer("plane", r, &q, &o, m->num_faces);
  }
  wg_panel_result_free(r);
  wg_mesh_free(m);
}

/* The vase's tolerances: between what one mold and one mold per panel
 * reach (measured: gap 0.0085 at 1 mold, 0.0029 at 60; kink 3.4 and 1.0
 * deg); full fits and probes of the given joint iterations. */
static void vase_options(wg_molds_search_options *o, int full, int probe) {
  memset(o, 0, sizeof *o);
  o->gap_tol = 0.0077;
  o->kink_tol_deg = 2.95;
  o->panel.max_iterations = full;
  o->probe_iterations = probe;
}

static void test_vase(void) {
  wg_mesh *m = wgt_grid(vase, NULL, 12, 6, 0, 2 * PI, 0, 2.5, 1, 0);
  wg_molds_search_options o;
  wg_molds_search_report q;
  wg_panel_result *r = NULL;
  vase_options(&o, 20, 10);
  CHECK_STATUS(wg_panel_fewest_molds(m, &o, &r, &q, NULL), WG_OK);
  if (r) {
    CHECK(q.met == 1 && q.molds > 1 && q.molds < m->num_faces);
    check_answer("vase", r, &q, &o, m->num_faces);
    same_as_solve("vase", m, &o, q.molds, r);
  }
  wg_panel_result_free(r);
  r = NULL;
  /* the median: a looser figure, so no more molds (full run only) */
  if (!wgt_quick()) {
    int at_max = q.molds;
    o.percentile = 50;
    CHECK_STATUS(wg_panel_fewest_molds(m, &o, &r, &q, NULL), WG_OK);
    if (r) {
      CHECK(q.met == 1 && q.molds <= at_max);
      check_answer("vase median", r, &q, &o, m->num_faces);
    }
    wg_panel_result_free(r);
    r = NULL;
  } else {
    wgt_quick_note("the median and the impossible searches run in the full "
                   "variant only");
    wg_mesh_free(m);
    return;
  }
  /* nothing meets 1e-9: the fit at one mold per panel, not met */
  o.percentile = 0;
  o.gap_tol = 1e-9;
  CHECK_STATUS(wg_panel_fewest_molds(m, &o, &r, &q, NULL), WG_OK);
  if (r) {
    CHECK(q.met == 0 && q.molds == m->num_faces && r->num_molds == m->num_faces);
    check_answer("vase impossible", r, &q, &o, m->num_faces);
  }
  wg_panel_result_free(r);
  wg_mesh_free(m);
}

/* When the full fits miss where their probes met, the search goes on to
 * the next count a probe met, and last to one mold per panel, then bisects
 * with full fits down from the count that met (the docs' "not met" is of
 * N). Here the full fits get one joint iteration and the probes 30
 * (measured: the probes meet from 3 molds on; the one-iteration fits miss
 * at 3 to 6 and at 8, largest gap 0.0078 against 0.0077, meet at 60 (gap
 * 0.0018, kink 0.80 deg), and the bisection ends at 35 after 11 full
 * fits). The former search stopped after four full fits and said "not
 * met" at 6 molds. At most 4 + 1 + probes + ceil(log2 N) full fits. */
static void test_vase_fallback(void) {
  wg_mesh *m = wgt_grid(vase, NULL, 12, 6, 0, 2 * PI, 0, 2.5, 1, 0);
  wg_molds_search_options o;
  wg_molds_search_report q;
  wg_panel_result *r = NULL;
  vase_options(&o, 1, 30);
  CHECK_STATUS(wg_panel_fewest_molds(m, &o, &r, &q, NULL), WG_OK);
  if (r) {
    int bound = 5 + q.probes + (int)ceil(log((double)m->num_faces) / log(2.0));
    CHECKF(q.met == 1 && q.full_fits > 4,
           "fallback: met %d at %d molds after %d full fits", q.met, q.molds,
           q.full_fits);
    check_answer_within("vase fallback", r, &q, &o, m->num_faces, bound);
    same_as_solve("vase fallback", m, &o, q.molds, r);
  }
  wg_panel_result_free(r);
  wg_mesh_free(m);
}

/* A probe that nearly misses is continued up to the joint fit's own cap
 * (WG__MSEARCH_NEAR = 1.5): tolerances 5 % above what the converged fit
 * reaches at ceil(sqrt(60)) = 8 molds (the continued fit ends 0.3 % above
 * the fresh one on the gap), probes of 40 joint iterations (with 1 to 30
 * the probe at 8 is 2.4-2.5x off, with 130 it meets). The search starts
 * at 8: its probe misses by less than 1.5x (checked below), the continued
 * fit meets, so the answer is at most 8; with the probes'
 * verdict alone it is above 8 (every count up to the answer from the
 * largest failed probe; measured: 42). On shared enneper2 (900 panels,
 * largest gap 0.002, kink 0.5 deg) probes alone answered 881 molds where
 * 27 meet. */
/* Counts the joint fits a progress callback sees: a fit starts where the
 * iteration number does not grow. */
typedef struct fit_counter {
  int fits, calls, last;
  int its[64]; /* the first 64 fits' iteration counts */
} fit_counter;

static int count_fits(const wg_lm_iteration *it, void *user) {
  fit_counter *c = (fit_counter *)user;
  if (c->calls++ == 0 || it->iteration <= c->last) c->fits++;
  c->last = it->iteration;
  if (c->fits <= 64) c->its[c->fits - 1] = it->iteration;
  return 0;
}

/* Search options with the tolerances and probe length, fits counted
 * into *fc (reset). */
static void counted_options(wg_molds_search_options *o, double gap_tol,
                            double kink_tol_deg, int probe, fit_counter *fc) {
  memset(o, 0, sizeof *o);
  o->gap_tol = gap_tol;
  o->kink_tol_deg = kink_tol_deg;
  o->probe_iterations = probe;
  memset(fc, 0, sizeof *fc);
  o->panel.progress = count_fits;
  o->panel.progress_user = fc;
}

/* A probe asks only whether its count can meet the tolerances, so its
 * joint fit stops at the first check (every 5 steps) where the seams
 * meet 0.95 x them: with probes as long as full fits and tolerances twice what
 * the converged fit at the first count reaches, the first probe stops
 * well before that fit's plateau. Scaled by 1024 (a power of two: the
 * solve, over the mean edge, is then the same bit for bit, so that only
 * the check's figures in the caller's unit can differ), every fit stops
 * at the same step. (At x 1000 the rounding of the input alone parts the
 * paths: without the check the vase's first probe takes 123 steps in m
 * and 79 in mm; docs/panel.md, "Units".) */
static void test_probe_stops_on_meet(void) {
  wg_mesh *m = wgt_grid(vase, NULL, 12, 6, 0, 2 * PI, 0, 2.5, 1, 0);
  wg_molds_search_options o;
  wg_molds_search_report q, qs;
  wg_panel_options po;
  wg_panel_result *r = NULL, *f = NULL;
  fit_counter fc, fs;
  int k0 = (int)ceil(sqrt((double)m->num_faces)), i, plain;
  double g, kk;
  if (wgt_quick()) { /* 25 s under the sanitizers */
    wgt_quick_note("the probes' stop on a meet is checked in the full variant only");
    wg_mesh_free(m);
    return;
  }
  memset(&po, 0, sizeof po);
  po.molds = k0;
  po.skip_baseline = 1;
  CHECK_STATUS(wg_panel_solve(m, &po, &f, NULL), WG_OK);
  if (!f) {
    wg_mesh_free(m);
    return;
  }
  plain = f->lm_iterations;
  g = nearest_rank(f->seam_gap, f->num_seam_samples, 100, 1.0);
  kk = nearest_rank(f->seam_kink, f->num_seam_samples, 100, 180.0 / PI);
  wg_panel_result_free(f);
  counted_options(&o, 2 * g, 2 * kk, 300, &fc);
  CHECK_STATUS(wg_panel_fewest_molds(m, &o, &r, &q, NULL), WG_OK);
  CHECKF(fc.fits >= 1 && fc.its[0] % 5 == 0 && fc.its[0] < plain / 2,
         "the probe at %d molds stopped after %d steps (the converged fit "
         "takes %d)", k0, fc.its[0], plain);
  if (r) check_answer("meet stop", r, &q, &o, m->num_faces);
  wg_panel_result_free(r);
  r = NULL;
  for (i = 0; i < 3 * m->num_vertices; i++) m->positions[i] *= 1024;
  o.gap_tol *= 1024;
  memset(&fs, 0, sizeof fs);
  o.panel.progress_user = &fs;
  CHECK_STATUS(wg_panel_fewest_molds(m, &o, &r, &qs, NULL), WG_OK);
  CHECKF(fs.fits == fc.fits && !memcmp(fs.its, fc.its, sizeof fs.its) &&
             qs.molds == q.molds && qs.probes == q.probes,
         "x 1024: %d fits (the first %d steps), %d molds, %d probes; x 1: %d "
         "fits (%d steps), %d molds, %d probes", fs.fits, fs.its[0], qs.molds,
         qs.probes, fc.fits, fc.its[0], q.molds, q.probes);
  wg_panel_result_free(r);
  wg_mesh_free(m);
}

static void test_vase_near_miss(void) {
  fit_counter fc;
  wg_mesh *m;
  wg_molds_search_options o;
  wg_molds_search_report q;
  wg_panel_options po;
  wg_panel_result *r = NULL, *f = NULL;
  double g8, k8;
  if (wgt_quick()) { /* 19 s under the sanitizers */
    wgt_quick_note("the near-miss search runs in the full variant only");
    return;
  }
  m = wgt_grid(vase, NULL, 12, 6, 0, 2 * PI, 0, 2.5, 1, 0);
  memset(&po, 0, sizeof po);
  po.molds = 8;
  po.skip_baseline = 1;
  CHECK_STATUS(wg_panel_solve(m, &po, &f, NULL), WG_OK);
  if (!f) {
    wg_mesh_free(m);
    return;
  }
  g8 = nearest_rank(f->seam_gap, f->num_seam_samples, 100, 1.0);
  k8 = nearest_rank(f->seam_kink, f->num_seam_samples, 100, 180.0 / PI);
  wg_panel_result_free(f);
  f = NULL;
  po.max_iterations = 40; /* the probe at 8, as the search runs it */
  CHECK_STATUS(wg_panel_solve(m, &po, &f, NULL), WG_OK);
  if (f) {
    double pg = nearest_rank(f->seam_gap, f->num_seam_samples, 100, 1.0);
    double pk = nearest_rank(f->seam_kink, f->num_seam_samples, 100, 180.0 / PI);
    double over = pg / (1.05 * g8) > pk / (1.05 * k8) ? pg / (1.05 * g8)
                                                      : pk / (1.05 * k8);
    CHECKF(over > 1 && over <= 1.5,
           "near miss: the probe at 8 molds is %.3g x the tolerance (gap "
           "%.4g vs %.4g, kink %.4g vs %.4g deg)", over, pg,
           1.05 * g8, pk, 1.05 * k8);
  }
  wg_panel_result_free(f);
  counted_options(&o, 1.05 * g8, 1.05 * k8, 40, &fc);
  CHECK_STATUS(wg_panel_fewest_molds(m, &o, &r, &q, NULL), WG_OK);
  if (r) {
    CHECKF(q.met == 1 && q.molds <= 8, "near miss: met %d at %d molds (<= 8)",
           q.met, q.molds);
    /* every fit reports its steps, the continued probe too (a continuation
       counts as a probe in the report) */
    CHECKF(fc.fits == q.probes + q.full_fits,
           "near miss: the progress callback saw %d joint fits, the search "
           "ran %d probes and %d full fits", fc.fits, q.probes, q.full_fits);
    check_answer("vase near miss", r, &q, &o, m->num_faces);
  }
  wg_panel_result_free(r);
  wg_mesh_free(m);
}

static void test_invalid(void) {
  wg_mesh *m = wgt_grid(plane, NULL, 4, 4, 0, 3, 0, 3, 0, 0);
  wg_molds_search_options o;
  wg_molds_search_report q;
  wg_panel_result *r = NULL;
  wg_error e;
  memset(&o, 0, sizeof o);
  CHECK(wg_panel_fewest_molds(m, &o, &r, &q, &e) == WG_ERR_INVALID_ARG &&
        strstr(e.what, "gap tolerance") && !r);
  o.gap_tol = 1;
  o.kink_tol_deg = 90;
  CHECK(wg_panel_fewest_molds(m, &o, &r, &q, &e) == WG_ERR_INVALID_ARG);
  o.kink_tol_deg = 1;
  o.percentile = 101;
  CHECK(wg_panel_fewest_molds(m, &o, &r, &q, &e) == WG_ERR_INVALID_ARG &&
        strstr(e.what, "percentile"));
  o.percentile = 0;
  o.probe_iterations = -1;
  CHECK(wg_panel_fewest_molds(m, &o, &r, &q, &e) == WG_ERR_INVALID_ARG);
  o.probe_iterations = 0;
  o.panel.shape = (wg_mold_shape)77; /* the fits' own checks apply */
  CHECK(wg_panel_fewest_molds(m, &o, &r, &q, &e) == WG_ERR_INVALID_ARG && !r);
  CHECK(wg_panel_fewest_molds(NULL, &o, &r, &q, &e) == WG_ERR_INVALID_ARG);
  CHECK(wg_panel_fewest_molds(m, &o, NULL, &q, &e) == WG_ERR_INVALID_ARG);
  wg_mesh_free(m);
}

int main(void) {
  test_plane();
  test_vase();
  test_vase_fallback();
  test_vase_near_miss();
  test_probe_stops_on_meet();
  test_invalid();
  test_search_nomem();
  return wgt_summary();
}
