/* cmd_vary.c: the `dampspec vary` subcommand (placeholder until its issue lands).
 * SPDX-License-Identifier: MIT */
#include <stdio.h>

#include "commands.h"

int cmd_vary(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "dampspec: error: 'vary' is not implemented yet\n");
    return 1;
}
