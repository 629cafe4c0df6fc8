/* cmd_modes.c: `dampspec modes`: poles, natural frequencies and damping ratios of the (linearised) car,
 * each mode labelled by where its energy sits (issue 2). A non-linear curve enters through its slope
 * at v = 0 (ds_damper_linearised), and the output says so; it also shows an amplitude-aware damping ratio
 * (issue 15): with --equivalent, the modes of the car with every damper replaced by its harmonic or
 * Gaussian equivalent at the level given; without, the effective zeta of the body and wheel-hop
 * resonances under the default sweep road (ds_equiv_zeta_compute), beside the v = 0 one.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/damper_spec.h>
#include <dampspec/equiv.h>
#include <dampspec/equiv_doc.h>
#include <dampspec/json.h>
#include <dampspec/json_doc.h>

#include "args.h"
#include "commands.h"
#include "options.h"
#include "equiv_args.h"

/* The road under which a non-linear curve's effective zeta is shown when --equivalent is not given: a
 * constant-velocity sweep of 0.3 m/s, the thesis's sweep load case. */
#define DEFAULT_ROAD_VELOCITY 0.3

static void usage(FILE *out)
{
    fprintf(out, "usage: dampspec modes [MODEL] [DAMPER] [--equivalent harmonic:V|gaussian:SIGMA] [--json]\n\n"
                 "Poles p of the linear(ised) car: omega_n = |p| (rad/s), f_n = omega_n / 2 pi (Hz),\n"
                 "zeta = -Re(p)/|p|, each mode labelled by where its energy sits (body, wheel_hop; half\n"
                 "cars bounce, roll or pitch; wheel modes hop/tramp (roll) or hop_in_phase/hop_anti_phase (pitch) when both\n"
                 "wheels take part, left_hop/right_hop or front_hop/rear_hop when one dominates; *_on_tyres when\n"
                 "stiff dampers lock the car on its tyres). Non-linear curves are linearised at v = 0, and\n"
                 "beside that zeta the output gives an amplitude-aware one, zeta_eq: the pole pair of the car\n"
                 "with each damper replaced by its harmonic equivalent at the damper velocity amplitude that the\n"
                 "self-consistent (quasi-linear) response reaches at the body and wheel-hop resonance peaks\n"
                 "under a constant-velocity 0.3 m/s sweep (half cars: in phase for bounce and hop, anti-phase\n"
                 "for roll or pitch and tramp).\n\n"
                 "  --equivalent harmonic:V | gaussian:SIGMA\n"
                 "           modes of the car with each damper replaced by its equivalent linear coefficient at\n"
                 "           velocity amplitude V or RMS velocity SIGMA (m/s, > 0); zeta v=0 is shown beside\n\n");
    cli_help_common(out, 0);
    fprintf(out, "OUTPUT:\n  --json   one JSON object on stdout (keys model, linearised, damping, modes[]; with\n"
                 "           --equivalent also equivalent {kind, level, c_eq[], slope_at_zero[]} and each mode's\n"
                 "           zeta_at_zero)\n");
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

/* What the table shows beside each mode's zeta: a second damping ratio per mode (NaN: none), its column
 * title, and the lines that say what it is. */
typedef struct second_zeta {
    const char *title;
    double zeta[DS_MAX_STATE];
} second_zeta;

static void print_table(const cli_common *c, const ds_modes *modes, const second_zeta *z2, const char *note)
{
    char text[1200];
    cli_dampers_text(c, text, sizeof text);
    printf("model %s, %s\n", ds_model_kind_name(c->model.kind), text);
    if (modes->linearised) {
        printf("damper curve linearised at v = 0: c = %.6g N s/m\n", modes->c_mount[0]);
    }
    if (note != NULL) {
        printf("%s\n", note);
    }
    if (z2 == NULL) {
        printf("\n%-24s %12s %16s %10s %14s %14s\n", "mode", "f_n [Hz]", "omega_n [rad/s]", "zeta [-]", "Re p [rad/s]",
               "Im p [rad/s]");
    } else {
        printf("\n%-24s %12s %16s %10s %12s %14s %14s\n", "mode", "f_n [Hz]", "omega_n [rad/s]", "zeta [-]", z2->title,
               "Re p [rad/s]", "Im p [rad/s]");
    }
    for (size_t i = 0; i < modes->n; i++) {
        const ds_mode *m = &modes->mode[i];
        char f[32], w[32], z[32], re[32], im[32];
        cell(f, sizeof f, "%.6f", m->f_n);
        cell(w, sizeof w, "%.6f", m->omega_n);
        cell(z, sizeof z, "%.6f", m->zeta);
        cell(re, sizeof re, "%.6f", m->re);
        cell(im, sizeof im, "%.6f", m->im);
        if (z2 == NULL) {
            printf("%-24s %12s %16s %10s %14s %14s\n", m->label ? m->label : "?", f, w, z, re, im);
        } else {
            char z_2[32];
            cell(z_2, sizeof z_2, "%.6f", z2->zeta[i]);
            printf("%-24s %12s %16s %10s %12s %14s %14s\n", m->label ? m->label : "?", f, w, z, z_2, re, im);
        }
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

/* The effective zeta of each body and wheel mode under the default sweep road (NaN where none is
 * defined), into z->zeta[] by label, and the same as JSON (root "effective"). */
static int effective_zetas(const cli_common *c, const ds_damper dampers[], const ds_modes *modes, second_zeta *z,
                           json_t **json_out)
{
    for (size_t i = 0; i < DS_MAX_STATE; i++) {
        z->zeta[i] = NAN;
    }
    z->title = "zeta_eq [-]";
    json_t *root = json_object();
    int ok = root != NULL && json_object_set_new(root, "law", json_string("velocity")) == 0 &&
             json_object_set_new(root, "velocity", ds_json_number(DEFAULT_ROAD_VELOCITY)) == 0;
    const int phases = c->model.n_wheels > 1 ? 2 : 1;
    for (int ap = 0; ap < phases && ok; ap++) {
        for (int w = 0; w < (c->model.has_tyre ? 2 : 1) && ok; w++) {
            const ds_road_law law = {DS_AMPLITUDE_VELOCITY, DEFAULT_ROAD_VELOCITY, ap};
            ds_equiv_zeta ez;
            ds_error err;
            ds_error_clear(&err);
            /* An over-damped pair has no zeta to read: the row keeps "-". */
            if (ds_equiv_zeta_compute(&c->model, dampers, c->model.n_mounts, &law, (ds_equiv_resonance)w, &ez, &err) !=
                DS_OK) {
                continue;
            }
            for (size_t i = 0; i < modes->n; i++) {
                if (modes->mode[i].label != NULL && strcmp(modes->mode[i].label, ez.mode.label) == 0) {
                    z->zeta[i] = ez.zeta;
                }
            }
            json_t *o = json_object();
            ok = o != NULL && json_object_set_new(o, "label", json_string(ez.mode.label)) == 0 &&
                 json_object_set_new(o, "zeta", ds_json_number(ez.zeta)) == 0 &&
                 json_object_set_new(o, "f_n", ds_json_number(ez.mode.f_n)) == 0 &&
                 json_object_set_new(o, "f_peak_hz", ds_json_number(ez.f_peak_hz)) == 0 &&
                 json_object_set_new(o, "anti_phase", json_boolean(ap)) == 0 &&
                 json_object_set_new(o, "damper_velocity_amplitude", ds_json_array(ez.v_amp, c->model.n_mounts)) ==
                     0 &&
                 json_object_set_new(o, "c_eq", ds_json_array(ez.c_eq, c->model.n_mounts)) == 0 &&
                 json_object_set_new(o, "zeta_half_power", ds_json_number(ez.zeta_half_power)) == 0;
            const char *key = w == 0 ? (ap ? "body_anti_phase" : "body") : (ap ? "wheel_hop_anti_phase" : "wheel_hop");
            ok = ok && json_object_set_new(root, key, o) == 0;
        }
    }
    if (!ok) {
        json_decref(root);
        return 1;
    }
    *json_out = root;
    return 0;
}

/* This command's own options (options.h): their names for "did you mean"; the usage text above
 * describes them. */
static const cli_option own_options[] = {
    {.name = "equivalent", .value = "harmonic:V|gaussian:SIGMA", .kind = CLI_TEXT},
};
/* The shared options it refuses ("*": every one): help leaves them out. */
static const char *const refused_options[] = {"@input", "csv", NULL};

int cmd_modes(int argc, char **argv)
{
    cli_command_begin("modes", own_options, sizeof own_options / sizeof own_options[0], refused_options);
    static const char *const not_here[] = {"csv", NULL};
    static const char *const once[] = {"--equivalent", NULL};
    cli_common c;
    cli_common_init(&c);
    int rc = cli_refuse_repeats(argc, argv, once);
    int equiv_given = 0;
    ds_equiv_kind kind = DS_EQUIV_HARMONIC;
    double level = NAN;
    for (int i = 1; i < argc && rc == 0;) {
        const char *arg = argv[i];
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            usage(stdout);
            cli_common_free(&c);
            return 0;
        }
        if (strcmp(arg, "--equivalent") == 0 || strncmp(arg, "--equivalent=", 13) == 0) {
            const char *value = arg[12] == '=' ? arg + 13 : (i + 1 < argc ? argv[i + 1] : NULL);
            if (value == NULL) {
                fprintf(stderr, "dampspec: error: --equivalent needs a value: harmonic:V or gaussian:SIGMA\n");
                rc = 2;
                break;
            }
            rc = cli_parse_equivalent("--equivalent", value, &kind, &level);
            equiv_given = 1;
            i += arg[12] == '=' ? 1 : 2;
            continue;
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
        dampers[j] = c.dampers[j];
    }
    ds_modes modes, at_zero;
    double c_eq[DS_MAX_MOUNTS] = {0};
    ds_error err;
    ds_error_clear(&err);
    if (ds_modes_compute(&c.model, dampers, c.model.n_mounts, &at_zero, &err) != DS_OK ||
        (equiv_given &&
         ds_modes_equivalent(&c.model, dampers, c.model.n_mounts, kind, level, &modes, c_eq, &err) != DS_OK)) {
        cli_common_free(&c);
        return cli_error(&err, err.code == DS_EINVAL ? 2 : 1);
    }
    if (!equiv_given) {
        modes = at_zero;
    }
    /* The second damping ratio: v = 0 beside the equivalent, or the effective one beside v = 0. */
    second_zeta z2;
    json_t *effective = NULL;
    const int nonlinear = !ds_damper_is_linear(&c.damper);
    if (equiv_given) {
        z2.title = "zeta v=0 [-]";
        for (size_t i = 0; i < modes.n; i++) {
            const ds_mode *m0 = ds_modes_find(&at_zero, modes.mode[i].label);
            z2.zeta[i] = m0 != NULL ? m0->zeta : NAN;
        }
    } else if (nonlinear && !c.json && effective_zetas(&c, dampers, &modes, &z2, &effective) != 0) {
        fprintf(stderr, "dampspec: error: out of memory\n");
        cli_common_free(&c);
        return 1;
    }
    if (c.json) {
        json_t *root = ds_json_modes_doc(&c.model, &c.damper, &modes);
        if (root != NULL && equiv_given &&
            ds_json_modes_equivalent(root, &c.model, kind, level, c_eq, &at_zero, &modes) != 0) {
            json_decref(root);
            root = NULL;
        }
        cli_add_mount_dampers_json(&c, root);
        char *text = root ? ds_json_dumps(root, 2) : NULL;
        json_decref(root);
        json_decref(effective);
        if (text == NULL) {
            fprintf(stderr, "dampspec: error: out of memory writing JSON\n");
            cli_common_free(&c);
            return 1;
        }
        printf("%s\n", text);
        free(text);
    } else {
        char note[256];
        if (equiv_given) {
            snprintf(note, sizeof note,
                     "damper curve replaced by its %s equivalent at %s = %.6g m/s: c_eq = %.6g N s/m (slope at v = 0: "
                     "%.6g N s/m)",
                     ds_equiv_kind_name(kind), kind == DS_EQUIV_HARMONIC ? "V" : "sigma", level, c_eq[0],
                     at_zero.c_mount[0]);
        }
        print_table(&c, &modes, equiv_given || nonlinear ? &z2 : NULL, equiv_given ? note : NULL);
        if (!equiv_given && nonlinear) {
            printf("\nzeta_eq: the pole pair of the car with c_eq(V) at the damper velocity amplitude V of the quasi-linear\n"
                   "response at the resonance peak, under a constant-velocity %g m/s sweep (dampspec frf --quasi-linear);\n"
                   "- where that road drives no resonance of the mode; --equivalent harmonic:V or gaussian:SIGMA gives\n"
                   "the modes at a level of your choice\n",
                   DEFAULT_ROAD_VELOCITY);
        }
        json_decref(effective);
    }
    cli_common_free(&c);
    return 0;
}
