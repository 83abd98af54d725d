// Benchmark (accuracy, not speed): the default curvature estimator of
// weingarten.h beside CGAL's Monge_via_jet_fitting (Cazals & Pouget's jet
// fitting, CGAL 5.x) on the stretched quad grids of tests/wgt_stretched.h
// (latitude-longitude patches, a pole region, geometric grading, the
// pseudosphere), against the closed-form principal curvatures.
//
// CGAL is run the way its users run it (its Mesh_estimation example): per
// vertex the vertex first, then its neighbours -- the face k-ring (k = 1,
// 2, 3; on these quad grids the (2k+1) x (2k+1) block of indices, clipped at
// the boundary) or the k nearest vertices in space (k = 16, 24, 36, 48) --
// grown ring by ring while there are fewer points than the jet has
// coefficients; fitting degree 2, 3, 4, Monge degree 2; the Monge form
// oriented by the winding normal (comply_wrt_given_normal). CGAL's
// curvature is positive where the surface bends towards the normal, ours
// (DESIGN.md) where it bends away: ours k1 = -CGAL k2, k2 = -CGAL k1.
//
// Printed per case and resolution: our interior rms and max error (k1 and
// k2, relative to the largest |k|), the rms of k1 over all vertices, the
// observed order, for the default (degree 3) and degree 4; at n = 129,
// every CGAL configuration and the best one (smallest interior rms), and
// the ratios ours / CGAL best. Built and run
// only by `make bench` (the Makefile installs libcgal-dev and
// libeigen3-dev with apt-get when they are missing, and skips this
// program, saying so, when it cannot); no test uses CGAL.
#define WEINGARTEN_IMPLEMENTATION
#include "../../weingarten.h"
#include "../wgt_stretched.h"

#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <utility>
#include <vector>

typedef CGAL::Simple_cartesian<double> Kernel;
typedef Kernel::Point_3 Point;
typedef Kernel::Vector_3 Vector;
typedef CGAL::Monge_via_jet_fitting<Kernel> Fitting;

struct Grid {
  int n;
  std::vector<double> P;
  std::vector<int> Q;
};

// The neighbourhood of vertex (i, j): itself first, then the k-ring
// (kind 0, size = rings) or the size nearest vertices (kind 1), at least
// need points.
static void gather(const Grid &g, int i, int j, int kind, int size, int need,
                   std::vector<Point> &pts) {
  const int n = g.n;
  const double *P = &g.P[0];
  pts.clear();
  pts.push_back(Point(P[3 * (j * n + i)], P[3 * (j * n + i) + 1],
                      P[3 * (j * n + i) + 2]));
  if (kind == 0) {
    for (int r = size;; r++) {
      pts.resize(1);
      for (int b = std::max(0, j - r); b <= std::min(n - 1, j + r); b++)
        for (int a = std::max(0, i - r); a <= std::min(n - 1, i + r); a++)
          if (a != i || b != j)
            pts.push_back(Point(P[3 * (b * n + a)], P[3 * (b * n + a) + 1],
                                P[3 * (b * n + a) + 2]));
      if ((int)pts.size() >= need || r > n) return;
    }
  }
  {
    const int W = 14; // index window searched (aspect ratios up to ~8)
    const double *o = P + 3 * (j * n + i);
    std::vector<std::pair<double, int> > cand;
    for (int b = std::max(0, j - W); b <= std::min(n - 1, j + W); b++)
      for (int a = std::max(0, i - W); a <= std::min(n - 1, i + W); a++) {
        const double *q = P + 3 * (b * n + a);
        double d = (q[0] - o[0]) * (q[0] - o[0]) + (q[1] - o[1]) * (q[1] - o[1]) +
                   (q[2] - o[2]) * (q[2] - o[2]);
        if (a != i || b != j) cand.push_back(std::make_pair(d, b * n + a));
      }
    int k = std::min((int)cand.size(), std::max(size, need) - 1);
    std::partial_sort(cand.begin(), cand.begin() + k, cand.end());
    for (int t = 0; t < k; t++) {
      const double *q = P + 3 * cand[t].second;
      pts.push_back(Point(q[0], q[1], q[2]));
    }
  }
}

static sg_errs cgal_errors(const sg_case *c, const Grid &g, const double *normals,
                           int kind, int size, int degree) {
  const int n = g.n, need = (degree + 1) * (degree + 2) / 2;
  std::vector<double> k1(n * n), k2(n * n);
  std::vector<Point> pts;
  Fitting fit;
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      const int v = j * n + i;
      gather(g, i, j, kind, size, need, pts);
      Fitting::Monge_form mf = fit(pts.begin(), pts.end(), degree, 2);
      mf.comply_wrt_given_normal(
          Vector(normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]));
      k1[v] = -mf.principal_curvatures(1);
      k2[v] = -mf.principal_curvatures(0);
    }
  return sg_errors(c, n, &k1[0], &k2[0]);
}

int main() {
  static const int ns[3] = {65, 129, 257};
  static const int sizes[2][4] = {{1, 2, 3, 0}, {16, 24, 36, 48}};
  std::printf("errors relative to max |k|: interior rms and max of k1, k2; rms k1 over all vertices\n");
  for (int ci = 0; ci < SG_NCASES; ci++) {
    const sg_case *c = &SG_CASES[ci];
    double prev = 0, prev4 = 0, ours129 = 0, ours4 = 0;
    std::printf("== %s\n", c->name);
    for (int r = 0; r < 3; r++) {
      const int n = ns[r];
      Grid g;
      double *P = NULL;
      int *Q = NULL;
      wg_mesh *m = NULL;
      wg_curvature *cv = NULL;
      if (!sg_build(c, n, &P, &Q)) return 1;
      g.n = n;
      g.P.assign(P, P + 3 * n * n);
      g.Q.assign(Q, Q + 4 * (n - 1) * (n - 1));
      wg_curvature_options o4;
      wg_curvature *c4 = NULL;
      std::memset(&o4, 0, sizeof o4);
      o4.degree = 4;
      if (wg_mesh_create_quads(P, n * n, Q, (n - 1) * (n - 1), NULL, &m, NULL) != WG_OK ||
          wg_curvature_vertices(m, NULL, &cv, NULL) != WG_OK ||
          wg_curvature_vertices(m, &o4, &c4, NULL) != WG_OK) {
        std::printf("  n=%d: weingarten.h failed\n", n);
        return 1;
      }
      sg_errs e = sg_errors(c, n, cv->k1, cv->k2);
      sg_errs e4 = sg_errors(c, n, c4->k1, c4->k2);
      const double hr = std::log((ns[r] - 1.0) / (ns[r > 0 ? r - 1 : 0] - 1.0));
      std::printf("  n=%3d aspect %.2f  ours (default, degree 3): interior rms %.3e max %.3e, k1 all %.3e",
                  n, sg_aspect(P, n), e.rms_int, e.max_int, e.rms_k1_all);
      if (r) std::printf(", order %.2f", std::log(prev / e.rms_int) / hr);
      std::printf("\n  n=%3d              ours (degree 4):          interior rms %.3e max %.3e, k1 all %.3e",
                  n, e4.rms_int, e4.max_int, e4.rms_k1_all);
      if (r) std::printf(", order %.2f", std::log(prev4 / e4.rms_int) / hr);
      std::printf("\n");
      prev = e.rms_int;
      prev4 = e4.rms_int;
      ours4 = e4.rms_int;
      wg_curvature_free(c4);
      if (n == 129) {
        double best = 1e300;
        char best_name[64] = "";
        ours129 = e.rms_int;
        for (int kind = 0; kind < 2; kind++)
          for (int s = 0; s < 4 && sizes[kind][s]; s++)
            for (int degree = 2; degree <= 4; degree++) {
              if (kind == 0 && sizes[kind][s] == 1 && degree > 2) continue; // 9 points
              sg_errs ce = cgal_errors(c, g, cv->normal, kind, sizes[kind][s], degree);
              char name[64];
              std::snprintf(name, sizeof name, "degree %d, %s %d", degree,
                            kind ? "nearest" : "rings", sizes[kind][s]);
              std::printf("    CGAL %-22s interior rms %.3e max %.3e, k1 all %.3e\n",
                          name, ce.rms_int, ce.max_int, ce.rms_k1_all);
              if (ce.rms_int < best) {
                best = ce.rms_int;
                std::memcpy(best_name, name, sizeof name);
              }
            }
        std::printf("  n=129 CGAL best: %s, interior rms %.3e; ours / best: default %.3g, degree 4 %.3g\n",
                    best_name, best, ours129 / best, ours4 / best);
      }
      wg_curvature_free(cv);
      wg_mesh_free(m);
      std::free(P);
      std::free(Q);
    }
  }
  return 0;
}
