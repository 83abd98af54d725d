/* wg info MESH [--json]: counts, face sizes, boundary loops, irregular
 * vertices, Euler characteristic, edge lengths (docs/mesh.md). */

static void wgc_info_help(FILE *f) {
  fprintf(f,
          "usage: wg info MESH [--json]\n"
          "  MESH    an OBJ, OFF, PLY or STL file (by extension or content; "
          "- for stdin)\n"
          "  --json  one JSON object on stdout instead of text\n"
          "Prints vertices, faces (quads, triangles, others), edges, the face "
          "size histogram,\n"
          "boundary loops, isolated vertices, irregular vertices (interior "
          "valence != 4,\n"
          "boundary valence not 2 or 3), the Euler characteristic V - E + F "
          "and edge lengths.\n"
          "Exit status 2 with one line on stderr for a bad argument or file.\n");
}

static void wgc_json_str(FILE *f, const char *s) {
  fputc('"', f);
  for (; *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\')
      fprintf(f, "\\%c", c);
    else if (c < 0x20)
      fprintf(f, "\\u%04x", c);
    else
      fputc(c, f);
  }
  fputc('"', f);
}

static void wgc_info_json(FILE *f, const char *path, const wg_mesh_stats *s,
                          const wg_mesh_checks *c) {
  int k, first = 1;
  fprintf(f, "{\"file\": ");
  wgc_json_str(f, path);
  fprintf(f,
          ", \"vertices\": %d, \"faces\": %d, \"quads\": %d, "
          "\"triangles\": %d, \"other_faces\": %d, \"edges\": %d, "
          "\"boundary_loops\": %d, \"boundary_edges\": %d, "
          "\"isolated_vertices\": %d, \"irregular_vertices\": %d, "
          "\"irregular_interior\": %d, \"irregular_boundary\": %d, "
          "\"euler_characteristic\": %d, \"max_face_size\": %d, "
          "\"face_sizes\": {",
          s->vertices, s->faces, s->quads, s->triangles, s->other_faces,
          s->edges, s->boundary_loops, s->boundary_edges, s->isolated_vertices,
          s->irregular_vertices, s->irregular_interior, s->irregular_boundary,
          s->euler_characteristic, s->max_face_size);
  for (k = 0; k <= WG_MESH_STATS_FACE_SIZES; k++) {
    if (!s->face_size_count[k]) continue;
    fprintf(f, "%s\"%d%s\": %d", first ? "" : ", ", k,
            k == WG_MESH_STATS_FACE_SIZES ? "+" : "", s->face_size_count[k]);
    first = 0;
  }
  fprintf(f, "}, \"edge_length_min\": ");
  wgc_json_num(f, s->edge_min);
  fprintf(f, ", \"edge_length_mean\": ");
  wgc_json_num(f, s->edge_mean);
  fprintf(f, ", \"edge_length_max\": ");
  wgc_json_num(f, s->edge_max);
  fprintf(f, ", \"bbox_min\": [");
  for (k = 0; k < 3; k++) {
    if (k) fprintf(f, ", ");
    wgc_json_num(f, s->bbox_min[k]);
  }
  fprintf(f, "], \"bbox_max\": [");
  for (k = 0; k < 3; k++) {
    if (k) fprintf(f, ", ");
    wgc_json_num(f, s->bbox_max[k]);
  }
  fprintf(f, "], \"skipped_statements\": %d, \"first_skipped_line\": %ld",
          s->skipped_statements, s->first_skipped_line);
  fprintf(f, ", \"folded_faces\": %d, \"zero_area_faces\": %d, "
          "\"folded_edges\": %d, \"components\": %d, \"duplicate_vertices\": %d, "
          "\"weld_tolerance\": ", c->folded_faces, c->zero_area_faces,
          c->folded_edges, c->components, c->duplicate_vertices);
  wgc_json_num(f, c->weld_tolerance);
  fputs(", \"planarity_max\": ", f);
  wgc_json_num(f, c->planarity_max);
  fputs(", \"planarity_median\": ", f);
  wgc_json_num(f, c->planarity_median);
  fputs("}\n", f);
}

static void wgc_info_text(FILE *f, const char *path, const wg_mesh_stats *s,
                          const wg_mesh_checks *c) {
  int k;
  fprintf(f, "%s\n", path);
  fprintf(f, "  vertices              %d\n", s->vertices);
  fprintf(f, "  faces                 %d (quads %d, triangles %d, other %d)\n",
          s->faces, s->quads, s->triangles, s->other_faces);
  fprintf(f, "  edges                 %d\n", s->edges);
  fprintf(f, "  face sizes           ");
  for (k = 0; k <= WG_MESH_STATS_FACE_SIZES; k++)
    if (s->face_size_count[k])
      fprintf(f, " %d%s: %d", k, k == WG_MESH_STATS_FACE_SIZES ? "+" : "",
              s->face_size_count[k]);
  fprintf(f, "%s\n", s->faces ? "" : " none");
  fprintf(f, "  boundary loops        %d (%d boundary edges)\n",
          s->boundary_loops, s->boundary_edges);
  fprintf(f, "  isolated vertices     %d\n", s->isolated_vertices);
  fprintf(f,
          "  irregular vertices    %d (interior %d with valence != 4, "
          "boundary %d with valence not 2 or 3)\n",
          s->irregular_vertices, s->irregular_interior, s->irregular_boundary);
  fprintf(f, "  euler characteristic  %d\n", s->euler_characteristic);
  fprintf(f, "  edge length           min %.6g  mean %.6g  max %.6g\n",
          s->edge_min, s->edge_mean, s->edge_max);
  fprintf(f, "  bounding box          [%.6g, %.6g] x [%.6g, %.6g] x [%.6g, %.6g]\n",
          s->bbox_min[0], s->bbox_max[0], s->bbox_min[1], s->bbox_max[1],
          s->bbox_min[2], s->bbox_max[2]);
  if (s->skipped_statements)
    fprintf(f, "  skipped statements    %d (unknown to the OBJ reader; the first "
            "on line %ld)\n", s->skipped_statements, s->first_skipped_line);
  fprintf(f, "  components            %d\n", c->components);
  fprintf(f, "  folded                %d non-convex or bow-tie faces, %d edges "
          "folding back (> 90 deg)\n", c->folded_faces, c->folded_edges);
  fprintf(f, "  zero-area faces       %d\n", c->zero_area_faces);
  fprintf(f, "  duplicate vertices    %d (within %.3g: unwelded copies)\n",
          c->duplicate_vertices, c->weld_tolerance);
  if (c->quads)
    fprintf(f, "  quad planarity        max %.3g (face %d), median %.3g (diagonal "
            "distance / mean edge)\n", c->planarity_max,
            c->planarity_max_face, c->planarity_median);
}

static int wg_cmd_info(int argc, char **argv) {
  const char *path = NULL;
  int json = 0, i;
  wg_mesh *m = NULL;
  wg_mesh_stats s;
  wg_mesh_checks c;
  wg_error e;
  wg_status st;
  for (i = 1; i < argc; i++) {
    if (wgc_is_help(argv[i])) {
      wgc_info_help(stdout);
      return 0;
    } else if (strcmp(argv[i], "--json") == 0) {
      json = 1;
    } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
      return wgc_usage("info", "unknown option '%s'", argv[i]);
    } else if (path) {
      return wgc_usage("info", "one MESH only ('%s' and '%s' given)", path,
                       argv[i]);
    } else {
      path = argv[i];
    }
  }
  if (!path) return wgc_usage("info", "no MESH given");
  st = wgc_read_mesh(path, &m, &e);
  if (st != WG_OK) return wgc_fail("info", st, &e);
  wg_mesh_get_stats(m, &s);
  st = wg_mesh_check(m, 0.0, &c, &e);
  if (st != WG_OK) {
    wg_mesh_free(m);
    return wgc_fail("info", st, &e);
  }
  if (json)
    wgc_info_json(stdout, path, &s, &c);
  else
    wgc_info_text(stdout, path, &s, &c);
  wg_mesh_free(m);
  return 0;
}
