/* cmd_modes.c: `dampspec modes`: poles, natural frequencies and damping ratios of the (linearised) car,
 * each mode labelled by where its energy sits (issue 2). A non-linear curve enters through its slope
 * at v = 0 (ds_damper_linearised), and the output says so.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/damper_spec.h>
#include <dampspec/json.h>
#include <dampspec/json_doc.h>

#include "args.h"
#include "commands.h"

static void usage(FILE *out)
{
    fprintf(out, "usage: dampspec modes [MODEL] [DAMPER] [--json]\n\n"
                 "Poles p of the linear(ised) car: omega_n = |p| (rad/s), f_n = omega_n / 2 pi (Hz),\n"
                 "zeta = -Re(p)/|p|, each mode labelled by where its energy sits (body, wheel_hop; half\n"
                 "cars bounce, roll or pitch; wheel modes hop/tramp (roll) or hop_in_phase/hop_anti_phase (pitch) when both\n"
                 "wheels take part, left_hop/right_hop or front_hop/rear_hop when one dominates; *_on_tyres when\n"
                 "stiff dampers lock the car on its tyres). Non-linear curves are linearised at v = 0.\n\n");
    cli_help_common(out, 0);
    fprintf(out, "OUTPUT:\n  --json   one JSON object on stdout (keys model, linearised, damping, modes[])\n");
}

/* A number for a table, "-" where there is none (NaN never reaches the output). */
static void cell(char *buf, size_t n, const char *fmt, double x)
{
    if (isfinite(x)) {
        snprintf(buf, n, fmt, x);
    } else {
        snprintf(buf, n, "-");
    }
}

static void print_table(const cli_common *c, const ds_modes *modes)
{
    char spec[256];
    ds_damper_spec_format(&c->damper, spec, sizeof spec);
    printf("model %s, damper %s %s\n", ds_model_kind_name(c->model.kind), ds_damper_kind_name(c->damper.kind), spec);
    if (modes->linearised) {
        printf("damper curve linearised at v = 0: c = %.6g N s/m\n", modes->c_mount[0]);
    }
    printf("\n%-24s %12s %16s %10s %14s %14s\n", "mode", "f_n [Hz]", "omega_n [rad/s]", "zeta [-]", "Re p [rad/s]",
           "Im p [rad/s]");
    for (size_t i = 0; i < modes->n; i++) {
        const ds_mode *m = &modes->mode[i];
        char f[32], w[32], z[32], re[32], im[32];
        cell(f, sizeof f, "%.6f", m->f_n);
        cell(w, sizeof w, "%.6f", m->omega_n);
        cell(z, sizeof z, "%.6f", m->zeta);
        cell(re, sizeof re, "%.6f", m->re);
        cell(im, sizeof im, "%.6f", m->im);
        printf("%-24s %12s %16s %10s %14s %14s\n", m->label ? m->label : "?", f, w, z, re, im);
    }
    if (c->model.kind == DS_MODEL_QUARTER1 && modes->n > 0 && modes->mode[0].oscillatory) {
        ds_second_order so;
        ds_modes_second_order(modes->mode[0].omega_n, modes->mode[0].zeta, &so);
        printf("\nzero-free form k/(m s^2 + c s + k) (thesis eqs. 2.17-2.21, eq. 2.19 without omega):\n"
               "  overshoot %.6g %%, peak time %.6g s, settling estimate 4/(zeta omega_n) %.6g s\n"
               "  (the base-excited car (c s + k)/(m s^2 + c s + k) overshoots more: see dampspec simulate)\n",
               so.overshoot_pct, so.peak_time, so.settling_time);
    }
    printf("\nenergy share per coordinate:\n%-24s", "mode");
    for (size_t k = 0; k < c->model.dof; k++) {
        printf(" %12s", c->model.coord[k]);
    }
    printf("\n");
    for (size_t i = 0; i < modes->n; i++) {
        printf("%-24s", modes->mode[i].label ? modes->mode[i].label : "?");
        for (size_t k = 0; k < c->model.dof; k++) {
            char e[32];
            cell(e, sizeof e, "%.4f", modes->mode[i].energy[k]);
            printf(" %12s", e);
        }
        printf("\n");
    }
}

int cmd_modes(int argc, char **argv)
{
    static const char *const not_here[] = {"csv", NULL};
    cli_common c;
    cli_common_init(&c);
    int rc = 0;
    for (int i = 1; i < argc && rc == 0;) {
        const char *arg = argv[i];
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            usage(stdout);
            cli_common_free(&c);
            return 0;
        }
        if (cli_flag_in(arg, cli_input_flags) || cli_flag_in(arg, not_here)) {
            rc = cli_not_applicable("modes", arg);
            break;
        }
        int took = cli_take_common(&c, argc, argv, &i);
        if (took < 0) {
            rc = 2;
        } else if (took == 0) {
            rc = cli_unknown_flag("modes", arg);
        }
    }
    if (rc == 0) {
        rc = cli_common_finish(&c);
    }
    if (rc != 0) {
        cli_common_free(&c);
        return rc;
    }

    ds_damper dampers[DS_MAX_MOUNTS];
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        dampers[j] = c.damper;
    }
    ds_modes modes;
    ds_error err;
    ds_error_clear(&err);
    if (ds_modes_compute(&c.model, dampers, c.model.n_mounts, &modes, &err) != DS_OK) {
        cli_common_free(&c);
        return cli_error(&err, err.code == DS_EINVAL ? 2 : 1);
    }
    if (c.json) {
        json_t *root = ds_json_modes_doc(&c.model, &c.damper, &modes);
        char *text = root ? ds_json_dumps(root, 2) : NULL;
        json_decref(root);
        if (text == NULL) {
            fprintf(stderr, "dampspec: error: out of memory writing JSON\n");
            cli_common_free(&c);
            return 1;
        }
        printf("%s\n", text);
        free(text);
    } else {
        print_table(&c, &modes);
    }
    cli_common_free(&c);
    return 0;
}
