/* report.c: the report's entry point: checks the output folder, runs the study's sections in the thesis's
 * order (chapters 3-5, Fig. 5.1 last) into a temporary folder, writes report.html and results.json and
 * renames the folder into place. The sections live in report_<section>.c, the shared helpers in
 * report_context.c (run context), report_html.c (HTML text), report_tables.c (CSV tables and table cells)
 * and report_figures.c (PLplot charts); report_impl.h declares them.
 * SPDX-License-Identifier: MIT */
#include <dampspec/report.h>

#include "report_impl.h"

/* ---- folder handling ------------------------------------------------------------------------------------ */

/* Remove a flat folder we made (files only, no recursion). */
static void remove_flat(const char *dir)
{
    DIR *d = opendir(dir);
    if (d != NULL) {
        struct dirent *e;
        while ((e = readdir(d)) != NULL) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) {
                continue;
            }
            char p[4400];
            snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
            remove(p);
        }
        closedir(d);
    }
    rmdir(dir);
}

/* May an existing dir be replaced? Only an empty folder or one holding results.json. */
static ds_status check_target(const char *dir, int *exists, ds_error *err)
{
    struct stat sb;
    *exists = 0;
    if (stat(dir, &sb) != 0) {
        return DS_OK;
    }
    if (!S_ISDIR(sb.st_mode)) {
        return ds_error_set(err, DS_EINVAL, "output", NAN, "output '%s' exists and is not a folder", dir);
    }
    *exists = 1;
    char p[4200];
    snprintf(p, sizeof p, "%s/results.json", dir);
    if (stat(p, &sb) == 0) {
        return DS_OK;
    }
    DIR *d = opendir(dir);
    int empty = 1;
    if (d != NULL) {
        struct dirent *e;
        while ((e = readdir(d)) != NULL) {
            if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) {
                empty = 0;
            }
        }
        closedir(d);
    }
    if (!empty) {
        return ds_error_set(err, DS_EINVAL, "output", NAN,
                            "output folder '%s' exists and is not a dampspec output (no results.json): choose "
                            "another folder with -o, or empty it",
                            dir);
    }
    return DS_OK;
}

static json_t *cases_json(const ds_study *s)
{
    json_t *o = json_object();
    for (size_t i = 0; i < s->n_cases; i++) {
        const ds_study_case *lc = &s->cases[i];
        const ds_road *r = &lc->road;
        json_t *e = json_object();
        if (r->kind == DS_ROAD_STEP) {
            json_object_set_new(e, "kind", json_string("step"));
            json_object_set_new(e, "amplitude", ds_json_number(r->amplitude));
            json_object_set_new(e, "ramp", ds_json_number(r->ramp));
        } else if (r->kind == DS_ROAD_SWEEP) {
            json_object_set_new(e, "kind", json_string("sweep"));
            json_object_set_new(e, "f0_hz", ds_json_number(r->f0_hz));
            json_object_set_new(e, "f1_hz", ds_json_number(r->f1_hz));
            json_object_set_new(e, "sweep_time", ds_json_number(r->sweep_time));
            json_object_set_new(e, "law", json_string(r->law == DS_SWEEP_LOG ? "log" : "linear"));
            if (r->amplitude_law == DS_AMPLITUDE_VELOCITY) {
                json_object_set_new(e, "velocity", ds_json_number(r->velocity));
            } else {
                json_object_set_new(e, "amplitude", ds_json_number(r->amplitude));
            }
        } else {
            json_object_set_new(e, "kind", json_string("profile"));
            json_object_set_new(e, "file", json_string(lc->profile_path));
            json_object_set_new(e, "points", json_integer((json_int_t)r->n));
        }
        json_object_set_new(e, "anti_phase", json_boolean(r->anti_phase));
        if (r->excitation != 0) {
            ds_model m;
            if (ds_model_build(&m, &s->vehicle, NULL) == DS_OK) {
                json_object_set_new(e, "excitation",
                                    json_string(ds_excitation_name(&m, (ds_excitation)r->excitation, r->excite_wheel)));
            }
        }
        json_object_set_new(e, "duration", ds_json_number(lc->sim.duration));
        json_object_set_new(e, "rate", ds_json_number(lc->sim.rate));
        json_object_set_new(o, lc->name, e);
    }
    return o;
}

void ds_report_options_default(ds_report_options *opt)
{
    memset(opt, 0, sizeof *opt);
}

static ds_status run_all(rctx *c)
{
    const ds_study_analyses *a = &c->s->analyses;
    ds_status st = ds_model_build(&c->model, &c->s->vehicle, c->err);
    rp_page_head(c);
    if (st == DS_OK) {
        st = rp_vehicle(c);
    }
    if (st == DS_OK) {
        st = rp_dampers(c);
        rp_progress(c, 1, "dampers");
    }
    if (st == DS_OK) {
        st = rp_warnings(c);
    }
    json_object_set_new(c->root, "load_cases", cases_json(c->s));
    /* Thesis order: modes (and their parameter study), frequency response, step comparison (and the full
     * metric comparison), sectors, DoE, matching, requirement chart. */
    if (st == DS_OK && a->modes) {
        st = rp_modes(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "modes");
        }
    }
    if (st == DS_OK && a->vary) {
        st = rp_vary(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "vary");
        }
    }
    if (st == DS_OK && a->frf) {
        st = rp_frf(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "frf");
        }
    }
    if (st == DS_OK && a->step) {
        st = rp_step(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "step");
        }
    }
    if (st == DS_OK && a->compare) {
        st = rp_compare(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "compare");
        }
    }
    if (st == DS_OK && a->sweep) {
        st = rp_sweep(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "sweep");
        }
    }
    if (st == DS_OK && a->ride) {
        st = rp_ride(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "ride");
        }
    }
    if (st == DS_OK && c->model.kind == DS_MODEL_FULL) {
        st = rp_fullcar(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "full car");
        }
    }
    if (st == DS_OK && a->doe) {
        st = rp_doe(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "doe");
        }
    }
    if (st == DS_OK && a->match) {
        st = rp_match(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "match");
        }
    }
    if (st == DS_OK && a->design) {
        st = rp_design(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "design");
        }
    }
    if (st == DS_OK && a->doe) {
        st = rp_requirement(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "requirement");
        }
    }
    if (st == DS_OK) {
        st = rp_fv_figure(c);
    }
    ds_strbuf_printf(&c->html,
                     "<footer class=\"meta\"><p>Files in this folder: results.json (every number), CSV tables "
                     "and time series, PNG/SVG plots. Made by dampspec.</p></footer>\n</body></html>\n");
    if (st == DS_OK && c->html.failed) {
        st = rp_oom(c, "report");
    }
    return st;
}

static double total_units(const ds_study *s)
{
    const ds_study_analyses *a = &s->analyses;
    double t = 2;
    t += a->modes ? 1 : 0;
    t += a->vary ? 1 : 0;
    t += a->frf ? 1 : 0;
    t += a->step ? (double)s->n_dampers : 0;
    t += a->sweep ? (double)s->n_dampers : 0;
    t += a->ride ? (double)s->n_dampers : 0;
    t += a->compare ? 1 : 0;
    t += a->doe ? 9 : 0;
    t += a->match ? (double)a->n_ratios : 0;
    return t + 1;
}

ds_status ds_report_run(const ds_study *study, const char *dir, const ds_report_options *opt, ds_error *err)
{
    if (study == NULL) {
        return ds_error_set(err, DS_EINVAL, "study", NAN, "report: no study given");
    }
    if (dir == NULL || dir[0] == '\0') {
        dir = study->output_folder;
    }
    if (strlen(dir) > 3000) {
        return ds_error_set(err, DS_EINVAL, "output", NAN, "output folder name of %zu characters is too long",
                            strlen(dir));
    }
    /* "out/" names the folder out: without the slash, so the temporary is its sibling, not its child. */
    char name[3001];
    snprintf(name, sizeof name, "%s", dir);
    for (size_t n = strlen(name); n > 1 && name[n - 1] == '/'; n--) {
        name[n - 1] = '\0';
    }
    dir = name;
    if (strcmp(dir, "/") == 0 || strcmp(dir, ".") == 0 || strcmp(dir, "..") == 0) {
        return ds_error_set(err, DS_EINVAL, "output", NAN, "output folder '%s': choose a folder of its own", dir);
    }
    int exists = 0;
    ds_status st = check_target(dir, &exists, err);
    if (st != DS_OK) {
        return st;
    }
    rctx *c = calloc(1, sizeof *c);
    if (c == NULL) {
        return ds_error_set(err, DS_ENOMEM, "report", NAN, "report: out of memory");
    }
    c->s = study;
    c->opt = opt;
    c->err = err;
    c->total = total_units(study);
    /* The temporary folder is a sibling of dir, so the final rename stays on one file system. */
    snprintf(c->dir, sizeof c->dir, "%s.tmp-XXXXXX", dir);
    if (mkdtemp(c->dir) == NULL) {
        int e = errno;
        free(c);
        return ds_error_set(err, DS_EIO, "output", NAN, "cannot create a temporary folder beside '%s': %s", dir,
                            ds_strerror(e, (char[128]){0}, 128));
    }
    chmod(c->dir, 0755); /* mkdtemp makes it private; the output is an ordinary folder */
    c->root = json_object();
    c->files = json_array();
    json_t *meta = json_object();
    json_object_set_new(meta, "title", json_string(study->title));
    json_object_set_new(meta, "description", json_string(study->description));
    json_object_set_new(meta, "source", json_string(study->source));
    json_object_set_new(c->root, "study", meta);
    st = run_all(c);
    if (st == DS_OK) {
        char p[4200];
        rp_path_of(c, "report.html", p, sizeof p);
        FILE *f = fopen(p, "w");
        if (f == NULL || fwrite(c->html.s, 1, c->html.len, f) != c->html.len) {
            st = ds_error_set(err, DS_EIO, "output", NAN, "cannot write '%s'", p);
        }
        if (f != NULL && fclose(f) != 0 && st == DS_OK) {
            st = ds_error_set(err, DS_EIO, "output", NAN, "cannot write '%s'", p);
        }
        rp_note_file(c, "report.html");
    }
    if (st == DS_OK) {
        rp_note_file(c, "results.json");
        json_object_set_new(c->root, "files", c->files);
        c->files = NULL;
        char p[4200];
        rp_path_of(c, "results.json", p, sizeof p);
        st = ds_json_dump_file(p, c->root, err);
    }
    if (st == DS_OK && c->opt != NULL && c->opt->incomplete != NULL && c->opt->incomplete(c->opt->incomplete_user)) {
        st = ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory while the results were built: nothing written");
    }
    if (st == DS_OK) {
        /* Swap: an old output moves aside (rename onto a fresh empty folder), the new one takes its name,
         * then the old one is removed. */
        char old[4200] = "";
        if (exists) {
            snprintf(old, sizeof old, "%s.old-XXXXXX", dir);
            if (mkdtemp(old) == NULL || rename(dir, old) != 0) {
                st = ds_error_set(err, DS_EIO, "output", NAN, "cannot move the old '%s' aside: %s", dir,
                                  ds_strerror(errno, (char[128]){0}, 128));
                if (old[0] != '\0') {
                    rmdir(old);
                }
            }
        }
        if (st == DS_OK && rename(c->dir, dir) != 0) {
            st = ds_error_set(err, DS_EIO, "output", NAN, "cannot rename '%s' to '%s': %s", c->dir, dir,
                              ds_strerror(errno, (char[128]){0}, 128));
            if (exists) {
                rename(old, dir);
            }
        } else if (st == DS_OK && exists) {
            remove_flat(old);
        }
    }
    if (st != DS_OK) {
        remove_flat(c->dir);
    }
    c->done = c->total; /* finished (or given up): the bar ends full either way */
    rp_progress(c, 0, "done");
    json_decref(c->root);
    json_decref(c->files);
    free(c->html.s);
    ds_doe_result_free(c->doe);
    free(c);
    return st;
}
