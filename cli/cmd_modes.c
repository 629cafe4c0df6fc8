/* cmd_modes.c: the `dampspec modes` subcommand (placeholder until its issue lands).
 * SPDX-License-Identifier: MIT */
#include <stdio.h>

#include "commands.h"

int cmd_modes(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "dampspec: error: 'modes' is not implemented yet\n");
    return 1;
}
