/* cmd_init.c: the `dampspec init` subcommand (placeholder until its issue lands).
 * SPDX-License-Identifier: MIT */
#include <stdio.h>

#include "commands.h"

int cmd_init(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "dampspec: error: 'init' is not implemented yet\n");
    return 1;
}
