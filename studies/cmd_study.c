/* sprung — studies/cmd_study.c: `sprung study SEED` reruns a source document's published results. */
#include <string.h>

#include "studies.h"

static const struct {
  const char* name;
  const char* summary;
  int (*run)(int, char**);
} kStudies[] = {
    {"seed000", "OLASAT stance-phase biped: one step (Figs. 15-16) and five steps (Fig. 17)", study_seed000},
    {"seed002", "stiffness vs quasi-stiffness: impedance pendulum (Fig. 2), rocker-foot walker gait (Fig. 5)", study_seed002},
    {"seed001", "standard man walking and running with a compliant hip, knee or ankle: Figs. 7-10", study_seed001},
    {"seed003", "passive rebound of the stiff, b-SEA and BioBiped1 robots: Tables II-IV, Figs. 5-8", study_seed003},
};

void help_study(FILE* out) {
  fputs("usage: sprung study STUDY [--out DIR] [options]\n\nstudies:\n", out);
  for (size_t i = 0; i < sizeof kStudies / sizeof kStudies[0]; i++)
    fprintf(out, "  %-9s %s\n", kStudies[i].name, kStudies[i].summary);
  fputs("\noptions (seed003):\n"
        "  --out DIR        where the CSV, JSON and SVG figures go (default study-<name>)\n"
        "  --calibrate      refit the two calibrated unknowns (mass scale, contact share) first\n"
        "  --no-critical    skip the critical-height searches\n"
        "  --sensitivity    instead of the tables: run every choice seed 003 leaves unpublished over its\n"
        "                   values and print how much each metric moves against the default model\n"
        "                   (DIR/seed003_sensitivity.csv, runs in DIR/sensitivity.db)\n"
        "  --only NAME      with --sensitivity: only that choice (posture, stiction, sole_points, segments)\n"
        "  --damping        instead of the tables: fit one stretch-proportional spring damping per actuation\n"
        "                   (tendons on Table IV's Set 2, b-SEA on Table III's 1 x 87), test it on the\n"
        "                   held-out cases (DIR/seed003_damping.json)\n"
        "  --pdf single|double  also write each figure as PDF, one column (88 mm) or two (180 mm) wide\n"
        "  --jobs N         simultaneous runs (default: the processors online)\n"
        "  --dt S           every drop's step, or output period of an adaptive integrator\n"
        CLI_INTEGRATOR_HELP
        "  --fresh          forget the runs recorded in DIR/runs.db and run everything again\n"
        "The runs are recorded one by one in DIR/runs.db (SQLite, table runs: one row per run with its\n"
        "JSON); a rerun reads back the runs recorded there and runs only the missing ones, and the\n"
        "tables and figures are built from the database. seed001 works the same way (see\n"
        "`sprung study seed001 --help`).\n"
        "\noptions (seed000):\n"
        "  --out DIR        as above\n"
        "  --transition-loss F  the fraction (or F%) of the kinetic energy lost between two stances, which\n"
        "                   seed 000 does not publish (default 0); the study also sweeps it over 0-20 %\n",
        out);
}

int cmd_study(int argc, char** argv) {
  if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
    help_study(argc < 2 ? stderr : stdout);
    return argc < 2 ? CLI_USAGE : CLI_OK;
  }
  for (size_t i = 0; i < sizeof kStudies / sizeof kStudies[0]; i++)
    if (!strcmp(argv[1], kStudies[i].name)) return kStudies[i].run(argc - 1, argv + 1);
  cli_error("unknown study '%s' (see `sprung study --help`)", argv[1]);
  return CLI_USAGE;
}
