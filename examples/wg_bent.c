/* wg panel --intrinsic REF / --bendable - bendable panels (section panel,
 * wg_panel_intrinsic and wg_panel_bendable): each panel bent from its mold
 * onto the mesh. Prints the Table-1 row of the bent panels, the row of the
 * same mold panels placed rigidly, (intrinsic) the rigid fit's row on
 * REF, and the strain the panels need. --out DIR writes labels.csv,
 * report.json, panels.obj (the bent panels), strains.csv, molds.csv (kind
 * and K of each mold) and seams.csv. */

static const char *wgbp_kind_name(wg_bent_mold_kind k) {
  return k == WG_BENT_MOLD_PLANE    ? "plane"
         : k == WG_BENT_MOLD_SPHERE ? "sphere"
         : k == WG_BENT_MOLD_PSEUDOSPHERE ? "pseudosphere"
                                          : "cubic";
}

static void wgbp_row(const wg_seam_report *r) {
  printf("%d %d %.6g %.6g %.6g %.6g\n", r->molds, r->panels, r->gap_median,
         r->gap_max, r->kink_median_deg, r->kink_max_deg);
}

static void wgbp_json(FILE *f, const wg_bent_result *r, const char *mode,
                     const char *units) {
  int j;
  fputs("{", f);
  wgp_json_report(f, &r->report);
  fprintf(f, ", \"mode\": \"%s\"", mode);
  if (units)
    fprintf(f, ", \"units\": \"%s\"", units);
  else
    fputs(", \"units\": null", f);
  fprintf(f, ", \"converged\": %s, \"stop_reason\": \"%s\"",
          r->fits_converged == r->fits ? "true" : "false",
          r->fits_converged == r->fits ? "converged" : "max_iterations");
  fprintf(f, ", \"fits\": %d, \"fits_converged\": %d", r->fits,
          r->fits_converged);
  fputs(", \"strain_max\": ", f);
  wgc_json_num(f, r->strain_max);
  fputs(", \"strain_median\": ", f);
  wgc_json_num(f, r->strain_median);
  fputs(", \"strain_tol\": ", f);
  wgc_json_num(f, r->strain_tol);
  fprintf(f, ", \"over_strain\": %d", r->over_strain);
  fputs(", \"curvature_change_max\": ", f);
  wgc_json_num(f, r->curvature_change_max);
  fputs(", \"placed_strain_max\": ", f);
  wgc_json_num(f, r->placed_strain_max);
  fputs(", \"seconds\": ", f);
  wgc_json_num(f, r->seconds_reference + r->seconds_bend);
  fputs(", \"mold_list\": [", f);
  for (j = 0; j < r->num_molds; j++) {
    fprintf(f, "%s{\"kind\": \"%s\", \"K\": ", j ? ", " : "",
            wgbp_kind_name(r->mold_kind[j]));
    wgc_json_num(f, r->mold_gauss[j]);
    fputs("}", f);
  }
  fputs("], \"rigid\": {", f);
  wgp_json_report(f, &r->rigid);
  fputs("}, \"reference\": ", f);
  if (r->have_reference) {
    fputs("{", f);
    wgp_json_report(f, &r->reference);
    fputs("}", f);
  } else {
    fputs("null", f);
  }
  fputs(", \"baseline\": null}\n", f);
}

/* panels.obj: each bent panel as a (g + 1) x (g + 1) grid of quads over
 * its footprint parameter, one group per panel. */
static int wgbp_panels_obj(FILE *f, const wg_bent_result *r) {
  const int g = 4;
  int p, i, j, base = 1;
  fprintf(f, "# wg panel: bent panels, %d per panel\n", (g + 1) * (g + 1));
  for (p = 0; p < r->num_panels; p++) {
    fprintf(f, "g panel%d\n", p);
    for (j = 0; j <= g; j++)
      for (i = 0; i <= g; i++) {
        double X[3];
        wg_bent_panel_point(r, p, (double)i / g, (double)j / g, X);
        fprintf(f, "v %.17g %.17g %.17g\n", X[0], X[1], X[2]);
      }
    for (j = 0; j < g; j++)
      for (i = 0; i < g; i++) {
        int a = base + j * (g + 1) + i;
        fprintf(f, "f %d %d %d %d\n", a, a + 1, a + g + 2, a + g + 1);
      }
    base += (g + 1) * (g + 1);
  }
  return ferror(f) ? -1 : 0;
}

static int wgbp_write(const char *dir, const wg_bent_result *r,
                     const char *mode, const char *units) {
  char path[4096];
  FILE *f;
  int p, k;
  if (!(f = wgp_open(dir, "labels.csv", path, sizeof path)))
    return wgp_cannot_write("panel", path);
  fputs("panel,mold\n", f);
  for (p = 0; p < r->num_panels; p++) fprintf(f, "%d,%d\n", p, r->labels[p]);
  if (fclose(f)) return wgp_cannot_write("panel", path);
  if (!(f = wgp_open(dir, "strains.csv", path, sizeof path)))
    return wgp_cannot_write("panel", path);
  fputs("panel,mold,strain,curvature_change,placed_strain\n", f);
  for (p = 0; p < r->num_panels; p++)
    fprintf(f, "%d,%d,%.17g,%.17g,%.17g\n", p, r->labels[p], r->strain[p],
            r->curvature_change[p], r->placed_strain[p]);
  if (fclose(f)) return wgp_cannot_write("panel", path);
  if (!(f = wgp_open(dir, "molds.csv", path, sizeof path)))
    return wgp_cannot_write("panel", path);
  fputs("mold,kind,K\n", f);
  for (k = 0; k < r->num_molds; k++)
    fprintf(f, "%d,%s,%.17g\n", k, wgbp_kind_name(r->mold_kind[k]),
            r->mold_gauss[k]);
  if (fclose(f)) return wgp_cannot_write("panel", path);
  if (!(f = wgp_open(dir, "seams.csv", path, sizeof path)))
    return wgp_cannot_write("panel", path);
  fputs("sample,panel_a,panel_b,x,y,z,gap,kink_deg\n", f);
  for (k = 0; k < r->num_seam_samples; k++)
    fprintf(f, "%d,%d,%d,%.17g,%.17g,%.17g,%.17g,%.17g\n", k,
            r->seam_panels[2 * k], r->seam_panels[2 * k + 1],
            r->seam_points[3 * k], r->seam_points[3 * k + 1],
            r->seam_points[3 * k + 2], r->seam_gap[k],
            r->seam_kink[k] * 45.0 / atan(1.0));
  if (fclose(f)) return wgp_cannot_write("panel", path);
  if (!(f = wgp_open(dir, "panels.obj", path, sizeof path)))
    return wgp_cannot_write("panel", path);
  if (wgbp_panels_obj(f, r) || fclose(f)) return wgp_cannot_write("panel", path);
  if (!(f = wgp_open(dir, "report.json", path, sizeof path)))
    return wgp_cannot_write("panel", path);
  wgbp_json(f, r, mode, units);
  if (fclose(f)) return wgp_cannot_write("panel", path);
  return 0;
}

/* Run the bent pipeline on MESH (and REF for intrinsic); exit status. */
static int wgbp_run(const char *mesh_path, const char *ref_path,
                   const char *layout, const wg_panel_options *po,
                   double strain_tol, const char *dir, int json,
                   const char *units) {
  const char *mode = ref_path ? "intrinsic" : "bendable";
  wg_mesh *m = NULL, *w = NULL;
  wg_bent_options o;
  wg_bent_result *r = NULL;
  wg_error e;
  wg_status s;
  int rc = 0;
  memset(&o, 0, sizeof o);
  o.panel = *po;
  o.strain_tol = strain_tol;
  s = wgc_read_mesh(mesh_path, &m, &e);
  if (s != WG_OK) return wgc_fail("panel", s, &e);
  if (ref_path && (s = wgc_read_mesh(ref_path, &w, &e)) != WG_OK) {
    wg_mesh_free(m);
    return wgc_fail("panel", s, &e);
  }
  if (layout && ((rc = wgp_apply_layout(layout, &m)) != 0 ||
                 (w && (rc = wgp_apply_layout(layout, &w)) != 0)))
    goto done;
  if (dir && (rc = wgc_prepare_out_dir("panel", dir)) != 0) goto done;
  if (po->molds > m->num_faces) {
    fprintf(stderr, "wg panel: %s: --molds %d exceeds the %d panels\n",
            mesh_path, po->molds, m->num_faces);
    rc = 2;
    goto done;
  }
  s = ref_path ? wg_panel_intrinsic(m, w, &o, &r, &e)
               : wg_panel_bendable(m, &o, &r, &e);
  if (s != WG_OK) {
    if (ref_path && s == WG_ERR_INVALID_ARG && e.index >= -1 &&
        strstr(e.what, "intrinsic:")) {
      fprintf(stderr, "wg panel: %s and %s: %s\n", mesh_path, ref_path,
              e.what + strlen("intrinsic: "));
      rc = 2;
    } else {
      rc = wgc_fail("panel", s, &e);
    }
    goto done;
  }
  if (json) {
    wgbp_json(stdout, r, mode, units);
  } else {
    printf("molds panels gap_median gap_max kink_median_deg kink_max_deg\n");
    wgbp_row(&r->report);
    wgbp_row(&r->rigid);
    if (r->have_reference) wgbp_row(&r->reference);
    printf("rows: the panels bent from their molds onto %s; the same mold "
           "panels placed rigidly%s\n",
           mesh_path, r->have_reference ? "; the rigid fit on the reference" : "");
    printf("strain_max %.6g strain_median %.6g curvature_change_max %.6g "
           "over_strain %d (tolerance %g)\n",
           r->strain_max, r->strain_median, r->curvature_change_max,
           r->over_strain, r->strain_tol);
    if (units) printf("gaps in %s, kinks in degrees\n", units);
  }
  if (dir) {
    rc = wgbp_write(dir, r, mode, units);
    if (!rc && !json)
      printf("wrote %s/labels.csv strains.csv molds.csv seams.csv panels.obj "
             "report.json\n", dir);
  }
  if (!rc && r->over_strain)
    fprintf(stderr, "wg panel: warning: %d of %d panels need more strain than "
            "%g (largest %.3g; strains.csv lists them)\n", r->over_strain,
            r->num_panels, r->strain_tol, r->strain_max);
  if (!rc && r->fits_converged < r->fits) {
    fprintf(stderr, "wg panel: warning: %d of %d per-panel bending fits "
            "stopped on their iteration cap; the result is reported anyway\n",
            r->fits - r->fits_converged, r->fits);
    rc = 1;
  }
done:
  wg_bent_result_free(r);
  wg_mesh_free(m);
  wg_mesh_free(w);
  return rc;
}
