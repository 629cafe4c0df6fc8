/* cmd_frf.c: the `dampspec frf` subcommand (placeholder until its issue lands).
 * SPDX-License-Identifier: MIT */
#include <stdio.h>

#include "commands.h"

int cmd_frf(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "dampspec: error: 'frf' is not implemented yet\n");
    return 1;
}
