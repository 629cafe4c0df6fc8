/* cmd_simulate.c: the `dampspec simulate` subcommand (placeholder until its issue lands).
 * SPDX-License-Identifier: MIT */
#include <stdio.h>

#include "commands.h"

int cmd_simulate(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "dampspec: error: 'simulate' is not implemented yet\n");
    return 1;
}
