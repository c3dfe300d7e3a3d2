/* sprung — studies/cmd_study.c: `sprung study SEED` reruns a source document's published results. */
#include <stddef.h>
#include <string.h>

#include "studies.h"

static int parse_pdf(const CliOpt* o, const char* v, void* base) {
  (void)o;
  (void)base;
  double w;
  if (cli_figure_width(v, &w) || cli_plot_check("--pdf.pdf")) return CLI_USAGE;
  cli_study_pdf(w);
  return 0;
}

const CliOpt study_out_group[] = {
    {.name = "--out",
     .kind = CLI_OPT_STRING,
     .off = offsetof(StudyCommon, dir),
     .meta = "DIR",
     .help = "where the CSV, JSON and SVG figures go",
     .dflt = "study-STUDY"},
    {.kind = CLI_OPT_GROUP, .group = cli_backend_group, .off = offsetof(StudyCommon, backend)},
    {.name = NULL}};

const CliOpt study_runs_group[] = {{.kind = CLI_OPT_GROUP, .group = study_out_group},
                                   {.name = "--jobs",
                                    .kind = CLI_OPT_INT,
                                    .off = offsetof(StudyCommon, jobs),
                                    .meta = "N",
                                    .lo = 1,
                                    .hi = 64,
                                    .help = "simultaneous runs",
                                    .dflt = "the processors online"},
                                   {.name = "--fresh",
                                    .kind = CLI_OPT_FLAG,
                                    .off = offsetof(StudyCommon, fresh),
                                    .help = "forget the runs recorded in DIR/runs.db and run everything again"},
                                   {.name = "--pdf",
                                    .kind = CLI_OPT_CUSTOM,
                                    .parse = parse_pdf,
                                    .meta = "single|double",
                                    .help = "also write each figure as PDF, one column (88 mm) or two (180 mm) wide"},
                                   {.name = NULL}};

static const struct {
  const char* name;
  const char* summary;
  int (*run)(int, char**);
  const CliSpec* spec;
} kStudies[] = {
    {"seed000", "OLASAT stance-phase biped: one step (Figs. 15-16) and five steps (Fig. 17)", study_seed000,
     &study_seed000_spec},
    {"seed002", "stiffness vs quasi-stiffness: impedance pendulum (Fig. 2), rocker-foot walker gait (Fig. 5)",
     study_seed002, &study_seed002_spec},
    {"seed001", "standard man walking and running with a compliant hip, knee or ankle: Figs. 7-10", study_seed001,
     &study_seed001_spec},
    {"seed003", "passive rebound of the stiff, b-SEA and BioBiped1 robots: Tables II-IV, Figs. 5-8", study_seed003,
     &study_seed003_spec},
};

void help_study(FILE* out) {
  fputs("usage: sprung study STUDY [--out DIR] [options]\n\nstudies:\n", out);
  for (size_t i = 0; i < sizeof kStudies / sizeof kStudies[0]; i++)
    fprintf(out, "  %-9s %s\n", kStudies[i].name, kStudies[i].summary);
  for (size_t i = 0; i < sizeof kStudies / sizeof kStudies[0]; i++) {
    fprintf(out, "\noptions (%s):\n", kStudies[i].name);
    cli_help_options(kStudies[i].spec->opts, out);
  }
  fputs(
      "\nThe studies that run many simulations record them one by one in DIR/runs.db (SQLite, table\n"
      "runs: one row per run with its JSON); a rerun reads back the runs recorded there and runs only\n"
      "the missing ones, and the tables and figures are built from the database.\n",
      out);
}

int cmd_study(int argc, char** argv) {
  if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
    help_study(argc < 2 ? stderr : stdout);
    return argc < 2 ? CLI_USAGE : CLI_OK;
  }
  for (size_t i = 0; i < sizeof kStudies / sizeof kStudies[0]; i++)
    if (!strcmp(argv[1], kStudies[i].name)) return kStudies[i].run(argc - 1, argv + 1);
  const char* names[sizeof kStudies / sizeof kStudies[0]];
  for (size_t i = 0; i < sizeof kStudies / sizeof kStudies[0]; i++) names[i] = kStudies[i].name;
  char list[256];
  cli_error("unknown study '%s' (the studies: %s; see `sprung study --help`)", argv[1],
            cli_list_of(list, sizeof list, names, (int)(sizeof names / sizeof names[0])));
  return CLI_USAGE;
}
