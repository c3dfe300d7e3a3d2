/* sprung — cli/cmd_view.c: `sprung view TRACE.csv --out FILE.html` makes the animated view of a
 * pose trace (see view.h). */
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "view.h"

typedef struct {
  const char *in, *out;
  CliViewOptions o;
} ViewArgs;

static const CliOpt kViewOpts[] = {
    {.name = "--out",
     .kind = CLI_OPT_STRING,
     .off = offsetof(ViewArgs, out),
     .meta = "FILE.html",
     .help = "the page to write (written whole or not at all)"},
    {.name = "--fps",
     .kind = CLI_OPT_NUMBER,
     .off = offsetof(ViewArgs, o.fps),
     .meta = "N",
     .unit = "1/s",
     .lim = CLI_GE_LO | CLI_LE_HI,
     .lo = 1,
     .hi = 1000,
     .why = "must be within 1 to 1000 frames/s",
     .help = "display rate of the poses, frames/s (10 s of a walk at 60 frames/s is under 1 MB)",
     .dflt = "60"},
    {.name = NULL}};

static const CliSpec kView = {
    .name = "view",
    .usage = "usage: sprung view TRACE.csv --out FILE.html [--fps N]",
    .about =
        "Make one self-contained HTML file (no network, no external code) that plays a run: the\n"
        "bodies as capsules and boxes from their inertia, the ground, contact points with their\n"
        "forces, a time slider, play/pause, speed 0.1x to 2x, a turnable camera (side view preset\n"
        "for planar robots), and plots of joint angles, joint torques and ground reaction force\n"
        "with a cursor at the current time. The trace must carry body poses: record it with\n"
        "`sprung sim --poses --out`, or `drop`/`walk` --trace with --poses (--animate on sim, drop\n"
        "and walk does both steps at once).\n"
        "\n"
        "A page holds at most 100 MB and 100 frames per row of the trace: a trace whose span at\n"
        "--fps would exceed either is shown at a lower frame rate, and a note says so. A value\n"
        "the page would show that is not finite (NaN, inf) is an error naming its line and column.",
    .opts = kViewOpts,
    .positional = "trace",
    .pos_off = offsetof(ViewArgs, in),
};

void help_view(FILE* out) { cli_help(&kView, out); }

int cmd_view(int argc, char** argv) {
  ViewArgs a = {NULL, NULL, cli_view_defaults()};
  const int pr = cli_parse(&kView, argc, argv, &a);
  if (pr) return pr == CLI_HELP_SHOWN ? CLI_OK : pr;
  if (!a.in || !a.out) {
    cli_error("view needs a trace and --out FILE.html (see `sprung view --help`)");
    return CLI_USAGE;
  }
  const char* outs[1] = {a.out};
  if (cli_check_outputs(outs, 1, &a.in, 1)) return CLI_USAGE; // view T.csv --out T.csv would replace its input
  return cli_view_write(a.in, a.out, &a.o) ? CLI_FAIL : CLI_OK;
}
