/* cmd_init.c: `dampspec init [FILE]`: write the commented default study (the thesis workflow on its
 * reference car, the same text `dampspec run` runs without a file) as a starting point.
 * SPDX-License-Identifier: MIT */
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include <dampspec/study.h>

#include "args.h"
#include "commands.h"
#include "options.h"

static void usage(FILE *out)
{
    fprintf(out, "usage: dampspec init [FILE] [--force]\n\n"
                 "Writes a commented example study (default FILE: study.yaml): the built-in default study,\n"
                 "the thesis workflow on its reference quarter car. Edit it, then `dampspec run FILE`.\n"
                 "An existing FILE is kept unless --force is given.\n");
}

/* This command's own options (options.h): their names for "did you mean"; the usage text above
 * describes them. */
static const cli_option own_options[] = {
    {.name = "force", .value = NULL, .kind = CLI_SWITCH},
};
/* The shared options it refuses ("*": every one): help leaves them out. */
static const char *const refused_options[] = {"*", NULL};

int cmd_init(int argc, char **argv)
{
    cli_command_begin("init", own_options, sizeof own_options / sizeof own_options[0], refused_options);
    const char *file = NULL;
    int force = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(argv[i], "--force") == 0) {
            force = 1;
        } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
            return cli_unknown_flag("init", argv[i]);
        } else if (file == NULL) {
            file = argv[i];
        } else {
            fprintf(stderr, "dampspec: error: 'dampspec init' takes one file name, got '%s' and '%s'\n", file, argv[i]);
            return 2;
        }
    }
    if (file == NULL) {
        file = "study.yaml";
    }
    struct stat sb;
    if (!force && stat(file, &sb) == 0) {
        fprintf(stderr, "dampspec: error: '%s' exists; pass --force to replace it\n", file);
        return 2;
    }
    int rc = cli_write_file(file, ds_study_default_text());
    if (rc == 0) {
        printf("dampspec: wrote %s; run it with: dampspec run %s\n", file, file);
    }
    return rc;
}
