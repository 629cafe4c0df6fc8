/* serve.h: `dampspec serve`, the interactive tool: a local web server with a JSON API and one page,
 * registered as a subcommand of the dampspec binary (cli/main.c). Returns the process exit status
 * (0 after a clean shutdown on SIGINT / SIGTERM, 1 runtime failure, 2 bad input).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_SERVE_SERVE_H
#define DAMPSPEC_SERVE_SERVE_H

int serve_command(int argc, char **argv);

#endif
