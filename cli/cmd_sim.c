/* sprung — cli/cmd_sim.c: `sprung sim MODEL.urdf ...` runs a model and writes a CSV trace. */
#include <limits.h>
#include <stddef.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "view.h"

typedef struct {
  const char* model;
  const char* out;
  double duration, dt;
  int every, have_height;
  CliFeedback fb;
  double height;
  CliIntegrator ci;
  CliRunOutputs ro;
  ModelEdits edits;
} SimArgs;

#define OFF(m) offsetof(SimArgs, m)
static const CliOpt kSimOpts[] = {
    {.name = "--duration",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(duration),
     .meta = "S",
     .unit = "s",
     .lim = CLI_GT_LO,
     .why = "must be positive",
     .help = "simulated time, s",
     .dflt = "1"},
    {.name = "--dt",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(dt),
     .meta = "S",
     .unit = "s",
     .lim = CLI_GT_LO,
     .why = "must be a positive, finite time step",
     .help = "time step, s",
     .dflt = "the model's, else chosen from its stiffest element"},
    {.kind = CLI_OPT_GROUP, .group = cli_integrator_group, .off = OFF(ci)},
    {.name = "--out",
     .kind = CLI_OPT_STRING,
     .off = OFF(out),
     .meta = "FILE.csv",
     .help = "write a trace; the header names every column"},
    {.name = "--every",
     .kind = CLI_OPT_INT,
     .off = OFF(every),
     .meta = "N",
     .lo = 1,
     .hi = INT_MAX,
     .help = "write every N-th step to the trace",
     .dflt = "1"},
    {.kind = CLI_OPT_GROUP,
     .group = cli_run_output_group,
     .off = OFF(ro),
     .help = "(--animate without --out: a temporary trace sampled every 1 ms)"},
    {.kind = CLI_OPT_GROUP, .group = cli_feedback_group, .off = OFF(fb)},
    {.name = "--height",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(height),
     .seen = CLI_SEEN(SimArgs, have_height),
     .meta = "H",
     .unit = "m",
     .lim = CLI_GE_LO | CLI_LE_HI,
     .lo = 0,
     .hi = 100,
     .why = "must be a height above the ground between 0 and 100 m",
     .help = "start at rest with the lowest contact point H above the ground (moves the root), m"},
    {.kind = CLI_OPT_GROUP, .group = cli_model_group, .off = OFF(edits)},
    {.name = NULL}};
#undef OFF

static const CliSpec kSim = {
    .name = "sim",
    .usage = "usage: sprung sim MODEL.urdf [options]",
    .about = "Simulate a URDF model (with optional <sprung:*> extensions) and print a summary.",
    .opts = kSimOpts,
    .positional = "model file",
    .pos_off = offsetof(SimArgs, model),
};

void help_sim(FILE* out) { cli_help(&kSim, out); }

int cmd_sim(int argc, char** argv) {
  SimArgs a;
  memset(&a, 0, sizeof a);
  a.duration = 1.0;
  a.dt = -1;
  a.every = 1;
  a.ci = (CliIntegrator){SPR_INTEGRATOR_EULER, -1, -1, 0};
  a.edits.urdf = spr_urdf_options_default();
  a.edits.backend = -1;
  const int pr = cli_parse(&kSim, argc, argv, &a);
  if (pr) return pr == CLI_HELP_SHOWN ? CLI_OK : pr;
  const char* model = a.model;
  const char* out = a.out;
  const char* animate = a.ro.animate;
  const int poses = a.ro.poses, quiet = a.fb.quiet, strict = a.ro.strict, json = a.ro.json;
  const double duration = a.duration, dt = a.dt;
  int every = a.every;
  const CliIntegrator ci = a.ci;
  const ModelEdits* edits = &a.edits;
  if (!model) {
    cli_error("sim needs a model file (see `sprung sim --help`)");
    return CLI_USAGE;
  }

  const char* outs[2] = {out, animate};
  if (cli_check_outputs(outs, 2, &model, 1)) return CLI_USAGE;
  if (animate && cli_view_check_out(animate)) return CLI_FAIL;
  char err[1024];
  const sprUrdfOptions uo = cli_model_urdf_options(edits, strict);
  sprSpec* s = spr_urdf_load_opt(model, &uo, err, sizeof err);
  if (!s) {
    cli_error("%s", err);
    return CLI_FAIL;
  }
  sprOptions opt = spr_spec_options(s);
  if (dt > 0) opt.timestep = dt;
  if (ci.given) opt.integrator = ci.integrator;
  if (ci.rtol > 0) opt.rtol = ci.rtol;
  if (ci.atol > 0) opt.atol = ci.atol;
  if (spr_spec_set_options(s, &opt) != SPR_OK) {
    cli_error("%s", spr_spec_error(s));
    spr_spec_free(s);
    return CLI_USAGE;
  }
  if (cli_apply_spec_edits(s, edits) || cli_apply_state_edits(s, edits)) { // they print their errors
    spr_spec_free(s);
    return CLI_USAGE;
  }
  if (a.have_height && spr_spec_place(s, a.height) != SPR_OK) {
    cli_error("--height: %s", spr_spec_error(s));
    spr_spec_free(s);
    return CLI_USAGE;
  }
  // every file the model was read from (meshes, terrain files, their CSVs), before anything is written
  if (cli_check_outputs_spec(outs, 2, s, &model, 1)) {
    spr_spec_free(s);
    return CLI_USAGE;
  }
  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  if (!m) {
    cli_error("%s: %s", model, err);
    return CLI_FAIL;
  }
  sprData* d = spr_data_new(m, err, sizeof err);
  if (!d) {
    cli_error("%s", err);
    spr_model_free(m);
    return CLI_FAIL;
  }
  char why[256];
  spr_suggest_timestep(m, why, sizeof why);
  const double h = m->opt.timestep;
  long nsteps = 0;
  if (cli_steps(duration, h, &nsteps)) {
    spr_data_free(d);
    spr_model_free(m);
    return CLI_USAGE;
  }
  sprTrace* tr = NULL;
  char tmp[4096];
  const char* path = out;
  if (animate && !(path = cli_animate_trace(out, tmp, sizeof tmp))) {
    spr_data_free(d);
    spr_model_free(m);
    return CLI_FAIL;
  }
  if (animate && !out) every = (int)fmax(1, floor(1e-3 / h + 0.5)); // the temporary trace: every 1 ms
  if (path && !(tr = spr_trace_open_opt(m, path, poses || animate ? SPR_TRACE_POSES : 0, err, sizeof err))) {
    cli_error("%s", err);
    if (animate) cli_animate_discard(path, out);
    spr_data_free(d);
    spr_model_free(m);
    return CLI_FAIL;
  }
  sprEnergy e;
  spr_energy(m, d, &e);
  double peak = fabs(e.total) + fabs(e.kinetic), worst = 0, peak_grf = 0;
  const int ground = m->ncontact > 0 || spr_model_geom_count(m) > 0; // something can touch
  int rc = CLI_OK;
  if (tr) spr_trace_write(tr, m, d);
  CliProgress prog = {.forced = a.fb.progress, .quiet = quiet || json, .duration = duration};
  cli_progress_start(&prog, "sim", m, d);
  double t0 = cli_wall_seconds();
  long k = 0;
  for (; k < nsteps; k++) {
    if ((k & 255) == 0) cli_progress_tick(&prog, d->time);
    if (spr_step(m, d) != SPR_OK) {
      cli_error("%s", d->error);
      rc = CLI_FAIL;
      break;
    }
    spr_energy(m, d, &e);
    if (fabs(e.kinetic) + fabs(e.elastic) + fabs(e.gravity) > peak)
      peak = fabs(e.kinetic) + fabs(e.elastic) + fabs(e.gravity);
    if (fabs(e.residual) > worst) worst = fabs(e.residual);
    if (ground) {
      double f[3];
      spr_ground_reaction(m, d, SPR_NONE, f, NULL);
      if (f[2] > peak_grf) peak_grf = f[2];
    }
    if (tr && (k + 1) % every == 0 && spr_trace_write(tr, m, d) != SPR_OK) {
      cli_error("writing %s failed", path);
      rc = CLI_FAIL;
      break;
    }
  }
  double wall = cli_wall_seconds() - t0;
  cli_progress_end(&prog);
  if (rc == CLI_OK && cli_ledger_check("the peak energy", worst, peak, strict)) rc = CLI_FAIL;
  if (rc != CLI_OK) {
    spr_trace_abort(tr); // a failed run leaves no partial trace, and an existing file as it was
  } else if (spr_trace_close(tr) != SPR_OK) {
    cli_error("writing %s failed", path);
    rc = CLI_FAIL;
  }
  if (animate) {
    if (rc == CLI_OK)
      rc = cli_animate_finish(path, out, animate, "sprung sim") ? CLI_FAIL : CLI_OK;
    else
      cli_animate_discard(path, out);
  }
  if (json && rc == CLI_OK) {
    cli_sim_json(stdout, m, d, k, worst, peak, wall, peak_grf);
  } else if (!quiet && !json) {
    printf("model       %s: %d bodies, %d coordinates, %d DOF, %d contacts, %d actuators; backend %s\n", m->name,
           m->nbody, m->nq, m->nv, m->ncontact, m->nact, spr_backend_name(m->opt.backend));
    if (spr_integrator_adaptive(m->opt.integrator)) {
      sprIntegratorStats is;
      spr_integrator_stats(d, &is);
      printf("solver      %s, rtol %g, atol %g: %ld evaluations, %ld events, %ld restarts\n",
             spr_integrator_name(m->opt.integrator), m->opt.rtol, m->opt.atol, is.evaluations, is.events, is.restarts);
    }
    if (spr_model_has_geometry(m))
      printf("geometry    %d contact geoms, %d terrain elements (ODE collision); %d contacts at the end\n",
             spr_model_geom_count(m), spr_model_terrain_count(m), spr_geom_contact_count(m, d));
    printf("integrator  %s, %s = %g s (%s; automatic choice %g s: %s)\n", spr_integrator_name(m->opt.integrator),
           spr_integrator_adaptive(m->opt.integrator) ? "output period" : "dt", h,
           (dt > 0 || opt.timestep > 0) ? "given" : "automatic", m->timestep_suggested, why);
    printf("simulated   %.6g s in %ld steps, %.3g s wall, %.3g us/step\n", d->time, k, wall,
           k ? 1e6 * wall / (double)k : 0.0);
    spr_energy(m, d, &e);
    printf("energy      E(0) = %.9g J, E(end) = %.9g J, work in %.6g J, dissipated %.6g J\n", e.total0, e.total,
           e.work_in, e.dissipated);
    printf("ledger      residual %.3g J (max |residual| %.3g J = %.3g of peak energy %.6g J)\n", e.residual, worst,
           peak > 0 ? worst / peak : 0.0, peak);
    printf("final      ");
    for (int i = 0; i < m->nq && i < 12; i++) printf(" %s=%.6g", m->q_name[i], d->q[i]);
    printf("%s\n", m->nq > 12 ? " ..." : "");
    if (out && rc == CLI_OK) printf("trace       %s\n", out);
    if (animate && rc == CLI_OK) printf("view        %s\n", animate);
  }
  spr_data_free(d);
  spr_model_free(m);
  return rc;
}
