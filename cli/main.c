/* sprung — cli/main.c: the `sprung` command-line tool. Every command documents its options
 * with --help; errors go to stderr with a non-zero exit (2 for usage errors). */
#include <signal.h>
#include <string.h>

#include "cli.h"
#include "sprung/file.h"

// SIGINT, SIGTERM, SIGHUP: remove the temporaries in flight (the atomic writer's and the
// view's scratch trace, all registered in the library's table), then die of the same signal
// (SA_RESETHAND restored the default action; the signal, blocked in the handler, is delivered on
// return) so the caller sees the usual status. The targets stay as they were: no rename happened.
static void on_fatal_signal(int sig) {
  spr_temp_remove_all(); // async-signal-safe
  // the default action set here too, not only by SA_RESETHAND: a handler that chains to this one
  // (the sweep's, which kills its points first) calls it directly, and its own disposition would
  // otherwise take the re-raised signal again, for ever
  struct sigaction dfl;
  memset(&dfl, 0, sizeof dfl);
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  sigaction(sig, &dfl, NULL);
  raise(sig);
}

static void install_signal_handlers(void) {
  static const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
  for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
    struct sigaction old, sa;
    // a signal the parent ignores (nohup, a background job's SIGINT) stays ignored
    if (sigaction(sigs[i], NULL, &old) != 0 || old.sa_handler == SIG_IGN) continue;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_fatal_signal;
    sigemptyset(&sa.sa_mask);
    for (size_t k = 0; k < sizeof sigs / sizeof sigs[0]; k++) sigaddset(&sa.sa_mask, sigs[k]); // one handler at a time
    sa.sa_flags = SA_RESETHAND;
    sigaction(sigs[i], &sa, NULL);
  }
}

// the engine's commands, then the models layer's (cli/commands.c)
static const CliCommand kEngineCommands[] = {
    {"sim", "simulate a URDF model and write a CSV trace", cmd_sim, help_sim},
    {"plugins", "list actuator plugins, or show one plugin's parameters", cmd_plugins, help_plugins},
    {"view", "make an animated HTML view of a pose trace", cmd_view, help_view},
    {"sweep", "run a command over a parameter grid or Latin hypercube into SQLite (threads or MPI)", cmd_sweep,
     help_sweep},
};
#define NENGINE ((int)(sizeof kEngineCommands / sizeof kEngineCommands[0]))
static CliCommand kCommands[NENGINE + CLI_MAX_MODEL_COMMANDS];
static int kNCommands;

static void collect_commands(void) {
  kNCommands = 0;
  for (int i = 0; i < NENGINE; i++) kCommands[kNCommands++] = kEngineCommands[i];
  int n = 0;
  const CliCommand* more = cli_model_commands(&n);
  for (int i = 0; i < n && i < CLI_MAX_MODEL_COMMANDS; i++) kCommands[kNCommands++] = more[i];
}

static void usage(FILE* out) {
  fprintf(out,
          "sprung %s — simulation of legged robots with compliant actuation\n"
          "\n"
          "usage: sprung COMMAND [options]     (sprung COMMAND --help for its options)\n"
          "\n"
          "commands:\n",
          SPRUNG_VERSION_STRING);
  for (int i = 0; i < kNCommands; i++) fprintf(out, "  %-10s %s\n", kCommands[i].name, kCommands[i].summary);
  fputs("\n  --help     this text\n  --version  print the version\n", out);
}

int main(int argc, char** argv) {
  install_signal_handlers();
  collect_commands();
  if (argc < 2) {
    usage(stderr);
    return CLI_USAGE;
  }
  if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "help") == 0) {
    if (argc > 2)
      for (int i = 0; i < kNCommands; i++)
        if (strcmp(argv[2], kCommands[i].name) == 0) {
          kCommands[i].help(stdout);
          return CLI_OK;
        }
    usage(stdout);
    return CLI_OK;
  }
  if (strcmp(argv[1], "--version") == 0) {
    printf("sprung %s\n", SPRUNG_VERSION_STRING);
    return CLI_OK;
  }
  for (int i = 0; i < kNCommands; i++)
    if (strcmp(argv[1], kCommands[i].name) == 0) return kCommands[i].run(argc - 1, argv + 1);
  cli_error("unknown command '%s' (see `sprung --help`)", argv[1]);
  return CLI_USAGE;
}
