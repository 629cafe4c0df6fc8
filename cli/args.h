/* args.h: the flags every dampspec subcommand shares (MODEL, DAMPER, INPUT, simulation and output
 * options), parsed in one place so every command names a bad flag, its value and the accepted range
 * the same way ("dampspec: error: --ks = -5: must be a number > 0 (N/m)", exit status 2).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_CLI_ARGS_H
#define DAMPSPEC_CLI_ARGS_H

#include <stddef.h>
#include <stdio.h>

#include <jansson.h>

#include <dampspec/dampspec.h>
#include <dampspec/json.h>
#include <dampspec/json_doc.h>

typedef struct cli_common {
    ds_vehicle vehicle;                 /* model + parameters (defaults: thesis reference car) */
    ds_model model;                     /* built by cli_common_finish */
    ds_damper damper;                   /* the base damper (default: linear c_s = 2113.62 N s/m) */
    int damper_given;                   /* 1 if --cs/--rebound/--compression/--damper-table given */
    ds_damper dampers[DS_MAX_MOUNTS];   /* the damper at each mount: the base one unless --mount-damper */
    int mount_given[DS_MAX_MOUNTS];     /* 1 where --mount-damper set the mount's curve */
    int any_mount_given;                /* 1 if any --mount-damper was given */
    int excitation_given;               /* --excitation given (c->model's sign/delay set by it) */
    int excitation;                     /* its ds_excitation, also in c->road.excitation */
    size_t excite_wheel;                /* its wheel (DS_EXCITE_WHEEL) */
    ds_road road; int road_given;       /* --step / --sweep / --profile */
    double *profile_t, *profile_y;      /* owned storage for --profile */
    ds_sim_options sim;                 /* --duration --rate (defaults 5 s, 1000 Hz) */
    double max_memory;                  /* --max-memory BYTES: the budget of every estimate (budget.h);
                                           0 = DS_BUDGET_DEFAULT_BYTES */
    int json;                           /* --json */
    const char *csv_path;               /* --csv FILE or NULL */
    /* Random roads, bumps and potholes, and the car's limits (cli/args_road.c). */
    ds_road_lines *road_lines;          /* owned storage for --road */
    struct cli_road_pending {
        const char *road, *bump, *pothole, *band, *tracks, *seed, *length, *lines, *fade;
        const char *bump_stop, *rebound_stop;
        int gravity, lift_off;
        double speed; int speed_given;  /* --speed (m/s): road speed; half-pitch also its wheelbase delay */
    } roadp;
    /* Private to args.c: flags remembered until cli_common_finish, so their order does not matter
       (--ms before --model works). Commands never read these. */
    struct cli_pending {
        ds_model_kind kind; int kind_given;
        size_t n_params;
        struct { const char *name; double value; } params[48];
        const char *mount_text[16]; size_t n_mount;   /* --mount-damper MOUNT=SPEC, in the order given */
        const char *excitation;                       /* --excitation NAME */
        const char *cs_text, *rebound_text, *compression_text, *table_path;
        double cs;
        const char *input_flag;          /* first of --step/--sweep/--profile given */
        double step, ramp; int ramp_given;
        double f0, f1, sweep_time; int law_given; ds_sweep_law law;
        double amplitude, velocity; int amplitude_given, velocity_given;
        int phase_given, anti_phase;
        const char *profile_path;
        size_t n_seen;                   /* valued flags given so far, to refuse one given twice */
        struct { const char *name, *value; } seen[80];
    } pending;
} cli_common;

/* cli/args_road.c: --road --speed --length --seed --band --tracks --lines --fade --bump --pothole and
   --gravity --lift-off --bump-stop --rebound-stop. cli_take_road: 1 consumed (*i advanced), 0 not one of
   them, -1 bad (message printed). cli_finish_road_extra: after the model is built; builds the road (when one
   of these inputs was given) and sets the car's limits in c->sim; 0 or 2. cli_road_uses_speed: 1 when --speed
   belongs to the road (a road input that needs it was given). */
int  cli_take_road(cli_common *c, const char *name, const char *flag, const char *value, int inline_value, int *i);
int  cli_finish_road_extra(cli_common *c);
int  cli_road_uses_speed(const cli_common *c);
void cli_help_road(FILE *out);

/* Defaults: quarter2 reference car (thesis Table 3.2), linear c_s = 2113.62 N s/m, no road,
 * ds_sim_options_default (5 s, 1000 Hz), no --json, no --csv. */
void cli_common_init(cli_common *c);
/* Try argv[*i] as a model/damper/input/sim/output flag; on success advance *i past its value.
   Returns 1 consumed, 0 not a common flag, -1 bad value (message already printed to stderr). */
int  cli_take_common(cli_common *c, int argc, char **argv, int *i);
/* After all flags: validate, build c->model. Returns 0 or an exit status (2 bad input). */
int  cli_common_finish(cli_common *c);
/* Print the plausibility warnings cli_common_finish found ("dampspec: warning: ..." on stderr) unless
   the command ended with exit status 2 (bad input: its one error line stands alone); then forget them. */
void cli_flush_warnings(int exit_status);
void cli_common_free(cli_common *c);
int  cli_parse_double(const char *flag, const char *text, double *out);   /* 0 ok, else prints, returns 2 */
int  cli_parse_size(const char *flag, const char *text, size_t *out);
int  cli_error(const ds_error *err, int exit_status);  /* prints "dampspec: error: <msg>", returns exit_status */
int  cli_unknown_flag(const char *cmd, const char *flag); /* prints message naming the flag + hint, returns 2 */
void cli_help_common(FILE *out, int with_input);       /* the MODEL / DAMPER / INPUT help text with units */
/* Beyond the agreed interface, for commands that take only some of the common flags:
   1 if arg is "--name" or "--name=..." for one of the NULL-terminated names ("step", "csv", ...). */
int  cli_flag_in(const char *arg, const char *const names[]);
/* Prints "dampspec: error: --step does not apply to 'dampspec modes'" (+ hint), returns 2. */
int  cli_not_applicable(const char *cmd, const char *arg);
/* For the commands whose help lists --json and --csv FILE as alternatives: 0 when at most one is given,
 * otherwise prints the one message and returns 2. */
int  cli_json_or_csv(const cli_common *c);
/* The road-input and simulation flag names (NULL-terminated), for commands without a time run. */
extern const char *const cli_input_flags[];
/* Writes text to path atomically (path.tmp then rename); 0 or exit status 1 with a message. */
int  cli_write_file(const char *path, const char *text);

/* A named load case given as --load NAME=SPEC (dampspec compare), SPEC one of
 *   step:A[,ramp=T]                                        step of A m (!= 0), ramp T s >= 0
 *   sweep:F0:F1:T,amplitude=A|velocity=V[,law=log|linear]
 *   profile:FILE                                           CSV time,height (FILE without commas)
 * each followed by [,phase=in|anti] (half cars), [,duration=S] (s) and [,rate=HZ] (recording rate).
 * NAME: letters, digits, '_', '-' (ds_compare_case_name_ok). The road means exactly what the flags
 * --step/--ramp, --sweep/--amplitude/--velocity/--sweep-law/--phase, --profile mean. */
typedef struct cli_load {
    char name[DS_COMPARE_NAME_MAX];
    ds_road road;
    ds_sim_options sim;             /* the command's --rate/--substeps/--input-order/--duration, with
                                       this case's duration=S and rate=HZ where given */
    int duration_given;             /* 1 if duration=S was given */
    double *profile_t, *profile_y;  /* owned storage for profile: */
} cli_load;
/* Parse text (the value of --load) for the finished c (its model and sim options). 0, or 2 after one
   "dampspec: error: --load TEXT: ..." line. l is zeroed first; free with cli_load_free. */
int  cli_parse_load(const cli_common *c, const char *text, cli_load *l);
void cli_load_free(cli_load *l);
/* The --load grammar for --help. */
void cli_help_load(FILE *out);

/* Try argv[*i] as a common flag for command cmd: 0 when consumed (*i advanced), else 2 after the message
   (a bad value, or "unknown option ... for 'dampspec CMD'"). */
int  cli_take_common_or_fail(cli_common *c, const char *cmd, int argc, char **argv, int *i);
/* --threads N: 0 (every core) to 256. 0, or 2 after the message. */
int  cli_parse_threads(const char *text, size_t *out);
/* Every band metric of m[0..n) must end at or below the Nyquist frequency rate / 2: 0, or 2 after
   "--response NAME: band edge ... above the Nyquist frequency" for the first that does not. */
int  cli_check_nyquist(const ds_metric m[], size_t n, double rate);

/* A command's own single-valued flags (NULL-terminated "--name" list): 0, or 2 after "--name given
   twice (A, then B): give each option once" for the first given twice ("--name V" or "--name=V"). */
int  cli_refuse_repeats(int argc, char **argv, const char *const once[]);

/* Output shared by the commands (cli/output.c). */
/* x as the shortest text that reads back exactly (%.15g if it round-trips, else %.17g); non_finite
   for NaN and Inf ("nan", or "" for an empty CSV cell). */
void cli_format_number(char *buf, size_t len, double x, const char *non_finite);
/* The load case as JSON: {"kind", step: "amplitude", "ramp" | sweep: "f0_hz", "f1_hz", "sweep_time",
   "law", "velocity" or "amplitude" | profile: "points"; "duration", "rate"}. With a model (a recorded
   run) also "anti_phase" (half cars, before "duration") and "samples" (last); NULL model: neither.
   New reference, NULL when out of memory. */
json_t *cli_input_json(const ds_model *model, const ds_road *r, const ds_sim_options *sim, size_t samples);
/* The load case in words on stdout, no newline: "step 0.05 m ramped over 0.01 s", "log sweep 0.5 -> 15 Hz
   over 60 s, constant velocity 0.1 m/s", "profile of 812 points". */
void cli_print_input(const ds_road *r);
/* "model quarter2, damper linear 2113.62\ninput <cli_print_input>[, wheels in (anti-)phase]; 5 s
   recorded at 1000 Hz (5001 samples)\n" for c's model, damper, road and sim options. */
void cli_print_run_header(const cli_common *c, size_t samples);
/* root as one indented JSON document and a newline on stdout: 0, or 1 after "out of memory writing
   JSON" (also for a NULL root). root stays the caller's. */
int  cli_print_json(const json_t *root);
/* Writes text (malloc'd, taken and freed; NULL means it could not be made: "out of memory writing
   PATH") to path with cli_write_file. 0 or 1. */
int  cli_write_text(const char *path, char *text);
/* The "modes" array of ds_json_modes for model and modes (a new reference), NULL when out of memory. */
json_t *cli_modes_array(const ds_model *model, const ds_modes *modes);
/* text (e.g. a damper SPEC from ds_damper_spec_format, which keeps every digit so it reads back exactly)
   with each number rewritten to 10 significant digits (%.10g) for a person to read: "2536.3439999999996"
   becomes "2536.344". Words and separators are kept; JSON and CSV keep the full text. */
void cli_display_numbers(const char *text, char *out, size_t len);
/* Once at start (main): remember any failed jansson allocation (cli/json_memory.c); then
   cli_json_out_of_memory() is 1 and no JSON built since may be printed or written as complete. */
void cli_json_track_memory(void);
int  cli_json_out_of_memory(void);
/* The same damper at every mount. */
void cli_fill_dampers(const ds_damper *d, ds_damper out[DS_MAX_MOUNTS]);
/* The dampers of c at its model's mounts (c->dampers: the base curve, with --mount-damper's). */
void cli_mount_dampers(const cli_common *c, ds_damper out[DS_MAX_MOUNTS]);
/* For commands whose analysis puts one curve at every mount (compare's candidates, match, vary): 0, or 2
   after "dampspec: error: --mount-damper does not apply to 'dampspec CMD' ..." when one was given. */
int cli_refuse_mount_dampers(const cli_common *c, const char *cmd, const char *why);
/* {"fl": SPEC, ...} of every mount when --mount-damper was given (added to root as "mount_dampers"),
   nothing otherwise. */
void cli_add_mount_dampers_json(const cli_common *c, json_t *root);
/* "linear 2113.62" for one curve at every mount, else "fl linear 2500, fr ..." per mount, into buf. */
void cli_dampers_text(const cli_common *c, char *buf, size_t len);

#endif
