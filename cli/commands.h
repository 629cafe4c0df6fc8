/* commands.h: the dampspec subcommands; each lives in cli/cmd_<name>.c and returns the process exit
 * status (0 ok, 1 runtime failure, 2 bad input, 3 unreachable target).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_CLI_COMMANDS_H
#define DAMPSPEC_CLI_COMMANDS_H

int cmd_modes(int argc, char **argv);
int cmd_frf(int argc, char **argv);
int cmd_simulate(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_doe(int argc, char **argv);
int cmd_compare(int argc, char **argv);
int cmd_match(int argc, char **argv);
int cmd_vary(int argc, char **argv);
int cmd_run(int argc, char **argv);
int cmd_init(int argc, char **argv);
int cmd_damper(int argc, char **argv);
int cmd_design(int argc, char **argv);
int cmd_road(int argc, char **argv);
int cmd_weighting(int argc, char **argv);

#endif
