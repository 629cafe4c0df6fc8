/* design_io.h: what a design writes: its JSON document, the supplier's spec.csv (read back by
 * --damper-table), the F-v chart of the curve with its tolerance band, and the Pareto chart.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_DESIGN_IO_H
#define DAMPSPEC_DESIGN_IO_H

#include <jansson.h>

#include <dampspec/design.h>
#include <dampspec/export.h>
#include <dampspec/metric.h>
#include <dampspec/plot.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The design as JSON (a new reference, NULL when out of memory):
 * {"free":[{"name","unit","low","high","value"}],
 *  "targets":[{"metric","unit","op","value","tolerance_rel" (`=`),"achieved","margin" (at the nominal),
 *              "binding" (at the optimum),"achieved_optimum"}],
 *  "objective":{"goal","metric","value"} (the nominal's; FEASIBLE: {"goal":"feasible","eq_residual"}),
 *  "damper":{"spec","kind"} (the nominal), "vehicle":{name: value of each free vehicle variable},
 *  "spec":[{"velocity","knee","rebound":{"force","min","max"},"compression":{...}}],
 *  "band":{"rebound_softer_rel","rebound_harder_rel","compression_softer_rel","compression_harder_rel"
 *          (about the nominal),"limited","limited_by":{"rebound_softer": metric | "cap" | "unknown", ...}},
 *  "nominal":{"rebound_scale","compression_scale" (its forces over the optimum's),"objective_loss_rel",
 *             "max_objective_loss_rel"},
 *  "optimum":{"free":{name: value},"damper":{"spec","kind"},"achieved":[...],"objective"},
 *  "pareto":[{"free":{name: value},"objectives":[m1, m2],"damper":SPEC,"feasible"}],
 *  "solver":{"evaluations","band_evaluations","wall_s","algorithm","seed","budget","threads"},
 *  "verification":{"exact":true,"feasible","corners":[{"rebound","compression","feasible","achieved":[...]}]},
 *  "infeasible" (only when no design meets the targets):{"violations":[{"metric","violation"}],
 *               "conflicts":[[metric, metric]], "unmet_alone":[metric]}}
 * NaN is written as null. */
DS_API json_t *ds_design_json(const ds_design_problem *p, const ds_design_result *r);

/* What limits side k (DS_DESIGN_BAND_*) of the band: the target's metric name, "cap" or "unknown". */
DS_API const char *ds_design_band_limit_text(const ds_design_problem *p, const ds_design_result *r, int side);

/* spec.csv as text (malloc'd; NULL when out of memory): '#' comment lines (what it is and how to read
 * it back), the header "velocity [m/s],force [N],force_min [N],force_max [N]", and one row per signed
 * velocity: compression rows (-v) first, 0, then rebound rows, so `--damper-table spec.csv` gives the
 * nominal curve and spec.csv:force_min / spec.csv:force_max the band's lower and upper curves in the
 * F-v plane. */
DS_API char *ds_design_spec_csv(const ds_design_problem *p, const ds_design_result *r);

/* The F-v chart: the designed curve, the band (shaded between its lower and upper curves) and the spec
 * rows as markers. DS_EIO / DS_EINVAL from ds_plot_write. */
DS_API ds_status ds_design_plot_band(const ds_design_result *r, const char *path, ds_plot_format format,
                                     ds_error *err);

/* The Pareto front: objective 1 against objective 2, each point a design. */
DS_API ds_status ds_design_plot_pareto(const ds_design_problem *p, const ds_design_result *r, const char *path,
                                       ds_plot_format format, ds_error *err);

/* A target from its text "METRIC OP VALUE [+- X%]": OP one of <=, >=, = ('=' holds within
 * DS_DESIGN_EQ_TOL_DEFAULT unless "+- X%" with 0 < X < 100 follows), METRIC read with
 * ds_metric_grammar_parse in ctx. what names the text in messages ("--target"; "target[2]"):
 * DS_EINVAL / DS_EPARSE with msg "<what> '<text>': ..." and param what. *t undefined on failure. */
DS_API ds_status ds_design_target_parse(const char *what, const char *text, const ds_metric_context *ctx,
                                        ds_design_target *t, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
