/* The Moré-Garbow-Hillstrom least-squares set (tests/wgt_mgh.h, 46
 * instances) solved by the lm section as tests/test_lm_mgh.c does it
 * (default options except max_iterations = 1000; from x0, 10 x0, 100 x0;
 * analytic and finite-difference Jacobians), printed as the markdown
 * table of docs/lm.md: per run "yes" or "no", the iterations, the stop
 * reason, and f = sum r^2 (= 2 * cost, the paper's f) where it missed.
 * `bench_mgh --all` prints f for every run. */
#define WEINGARTEN_IMPLEMENTATION
#include "../../weingarten.h"

#include <stdio.h>
#include <string.h>
#include <time.h>

#include "../wgt_mgh.h"

static const char *stop_short(wg_lm_stop s) {
  switch (s) {
  case WG_LM_STOP_GRADIENT: return "grad";
  case WG_LM_STOP_STEP: return "step";
  case WG_LM_STOP_COST: return "cost";
  case WG_LM_STOP_MAX_ITERATIONS: return "maxit";
  case WG_LM_STOP_CALLBACK: return "callback";
  case WG_LM_STOP_LAMBDA: return "lambda";
  default: return "none";
  }
}

int main(int argc, char **argv) {
  static const double scale[3] = {1, 10, 100};
  static const char *const sname[3] = {"x0", "10x0", "100x0"};
  int all = argc > 1 && !strcmp(argv[1], "--all");
  int count[3][2] = {{0, 0}, {0, 0}, {0, 0}}, stops[2][8], k, s, a, q;
  clock_t t0 = clock();
  memset(stops, 0, sizeof stops);
  printf("MGH 1981 least-squares set, 46 instances; wg_lm_solve, default "
         "options, max_iterations 1000.\n"
         "f = sum r^2 (the paper's f, 2 * the library's cost). A run reaches "
         "f* when f <= 1e-10 (f* = 0) or |f - f*| <= 1e-4 f*;\n"
         "f* marked + is not in the paper (a local minimum checked in "
         "tests/test_lm_mgh.c), marked ~ only approached as |x| -> inf.\n"
         "Cells: iterations and stop reason; which f* where there are "
         "several; f where f* was not reached.\n\n");
  printf("| # | instance | n | m | f* |");
  for (s = 0; s < 3; s++) printf(" %s analytic | %s FD |", sname[s], sname[s]);
  printf("\n|---|---|---|---|---|");
  for (s = 0; s < 6; s++) printf("---|");
  printf("\n");
  for (k = 0; k < WGT_MGH_COUNT; k++) {
    const wgt_mgh_instance *p = &wgt_mgh_table[k];
    printf("| %d | %s | %d | %d | ", p->problem, p->name, p->n, p->m);
    for (q = 0; q < p->nfstar; q++)
      printf("%s%.6g%s%s", q ? ", " : "", p->fstar[q],
             (p->fstar_extra >> q & 1u) ? "+" : "",
             (p->fstar_inf >> q & 1u) ? "~" : "");
    printf(" |");
    for (s = 0; s < 3; s++)
      for (a = 0; a < 2; a++) {
        wgt_mgh_outcome o;
        wgt_mgh_solve(p, scale[s], a == 0, 1000, &o, NULL);
        count[s][a] += o.reached;
        if (o.status != WG_OK) {
          printf(" **no**: %s |", wg_status_string(o.status));
          continue;
        }
        if (!o.reached) stops[a][o.rep.stop & 7]++;
        if (o.reached && !all && p->nfstar > 1)
          printf(" yes %d %s, at %.6g%s |", o.rep.iterations,
                 stop_short(o.rep.stop), p->fstar[o.which],
                 (p->fstar_extra >> o.which & 1u) ? "+" : "");
        else if (o.reached && !all)
          printf(" yes %d %s |", o.rep.iterations, stop_short(o.rep.stop));
        else
          printf(" %s %d %s, f %.4g |", o.reached ? "yes" : "**no**",
                 o.rep.iterations, stop_short(o.rep.stop), o.f);
      }
    printf("\n");
  }
  printf("| | **reached** | | | |");
  for (s = 0; s < 3; s++)
    printf(" **%d**/46 | **%d**/46 |", count[s][0], count[s][1]);
  printf("\n\nBars (the issue): 45 / 42 / 38 of 46 from x0 / 10x0 / 100x0, "
         "analytic and FD alike.\n");
  for (a = 0; a < 2; a++) {
    printf("%s misses end by:", a == 0 ? "analytic" : "FD");
    for (q = 0; q < 8; q++)
      if (stops[a][q]) printf(" %s %d", stop_short((wg_lm_stop)q), stops[a][q]);
    printf("\n");
  }
  printf("%.2f s CPU for the 276 solves\n",
         (double)(clock() - t0) / CLOCKS_PER_SEC);
  return 0;
}
