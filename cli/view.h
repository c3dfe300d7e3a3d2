/* sprung — cli/view.h: the animated view of a run (`sprung view`, and --animate on sim, drop
 * and walk): a pose trace (spr_trace_open_opt(..., SPR_TRACE_POSES, ...)) turned into one
 * self-contained HTML file that plays it. */
#ifndef SPRUNG_CLI_VIEW_H
#define SPRUNG_CLI_VIEW_H

#include <stddef.h>

typedef struct {
  double fps;         // display rate of the poses, frames per second (default 60)
  int plot_bins;      // time bins of the plots (min and max kept per bin; default 1000)
  const char* source; // what the page names as its source (default: the trace's file name)
} CliViewOptions;

// The page's limits: a trace whose span at the display rate would exceed either gets fewer
// frames (a lower rate, said in a note); a page over the size limit without any frame is refused.
#define CLI_VIEW_MAX_BYTES 100e6      // bytes of a page at most (an upper estimate of it is held to this)
#define CLI_VIEW_FRAMES_PER_ROW 100.0 // frames per row of the trace at most (more only interpolate)

CliViewOptions cli_view_defaults(void);
/// Read the pose trace `trace` and write the HTML view to `html` (through a temporary file in
/// the same folder, renamed at the end: no partial file is left). Prints an error naming the
/// file and line and returns -1 on failure, 0 on success.
int cli_view_write(const char* trace, const char* html, const CliViewOptions* o);
/// Check before a run that `html`'s folder is writable (creates and removes a temporary file
/// there); prints the error and returns -1 if not.
int cli_view_check_out(const char* html);

/// --animate support: the trace the run writes for the view. If `user_trace` is set, that is
/// it (written with poses); otherwise a temporary file is made (path into buf), registered with
/// spr_temp_register so that a signal removes it. Returns the path to trace into, or NULL after
/// printing an error.
const char* cli_animate_trace(const char* user_trace, char* buf, size_t n);
/// Remove the temporary trace of cli_animate_trace (nothing when user_trace is set), after a failed run.
void cli_animate_discard(const char* trace, const char* user_trace);
/// After the run: write the view from the trace, remove a temporary trace; `what` names the
/// run on the page (e.g. "sprung drop"). 0 or -1.
int cli_animate_finish(const char* trace, const char* user_trace, const char* html, const char* what);

#endif
