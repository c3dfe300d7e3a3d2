/* sprung — cli/cmd_view.c: `sprung view TRACE.csv --out FILE.html` makes the animated view of a
 * pose trace (see view.h). */
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "view.h"

void help_view(FILE* out) {
  fputs("usage: sprung view TRACE.csv --out FILE.html [--fps N]\n"
        "\n"
        "Make one self-contained HTML file (no network, no external code) that plays a run: the\n"
        "bodies as capsules and boxes from their inertia, the ground, contact points with their\n"
        "forces, a time slider, play/pause, speed 0.1x to 2x, a turnable camera (side view preset\n"
        "for planar robots), and plots of joint angles, joint torques and ground reaction force\n"
        "with a cursor at the current time. The trace must carry body poses: record it with\n"
        "`sprung sim --poses --out`, or `drop`/`walk` --trace with --poses (--animate on sim, drop\n"
        "and walk does both steps at once).\n"
        "\n"
        "  --out FILE.html           the page to write (written whole or not at all)\n"
        "  --fps N                   display rate of the poses, frames/s (default 60; 10 s of a walk\n"
        "                            at 60 frames/s is under 1 MB)\n",
        out);
}

int cmd_view(int argc, char** argv) {
  const char *in = NULL, *out = NULL;
  CliViewOptions o = cli_view_defaults();
  for (int i = 1; i < argc; i++) {
    const char* a = argv[i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      help_view(stdout);
      return CLI_OK;
    } else if (!strcmp(a, "--out")) {
      if (!(out = cli_arg(argc, argv, &i))) return CLI_USAGE;
    } else if (!strcmp(a, "--fps")) {
      const char* v = cli_arg(argc, argv, &i);
      if (!v || cli_number(a, v, "1/s", &o.fps)) return CLI_USAGE;
      if (!(o.fps >= 1 && o.fps <= 1000)) {
        cli_error("--fps must be within 1 to 1000 frames/s (got %g)", o.fps);
        return CLI_USAGE;
      }
    } else if (a[0] == '-' && a[1]) {
      cli_error("unknown option '%s' (see `sprung view --help`)", a);
      return CLI_USAGE;
    } else if (!in) {
      in = a;
    } else {
      cli_error("unexpected argument '%s' (one trace only)", a);
      return CLI_USAGE;
    }
  }
  if (!in || !out) {
    cli_error("view needs a trace and --out FILE.html (see `sprung view --help`)");
    return CLI_USAGE;
  }
  return cli_view_write(in, out, &o) ? CLI_FAIL : CLI_OK;
}
