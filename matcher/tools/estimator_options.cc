#include <map>
#include <string>

#include "commands.h"

namespace handpose::cli {

void AddSearchOptions(CLI::App* cmd, SearchOptions* s) {
  static const std::map<std::string, SearchMethod> kMethods{{"graph", SearchMethod::kGraph},
                                                            {"paper", SearchMethod::kPaper},
                                                            {"exact", SearchMethod::kExact}};
  cmd->add_option("--search", s->method,
                  "graph (the database's cell index: the nearest entries on both cameras' "
                  "cells), paper (the two-stage rule of section 3.3) or exact (every entry)")
      ->transform(CLI::CheckedTransformer(kMethods, CLI::ignore_case))
      ->default_str("graph");
  cmd->add_option("--ef", s->ef,
                  "graph: entries kept while walking the graph (raised to --k when smaller)")
      ->capture_default_str();
  cmd->add_option("--k", s->k, "entries blended")->capture_default_str();
}

void AddResultOptions(CLI::App* cmd, EstimatorOptions* o) {
  cmd->add_option("--regression", o->regression.neighbors,
                  "nearest entries the local regression of the angles on the cells is fitted "
                  "on (0: off, a blend of the --k best)")
      ->capture_default_str();
  cmd->add_option("--regression-ridge", o->regression.ridge,
                  "the regression's ridge, squared cell units: larger stays nearer the "
                  "neighbours' mean")
      ->capture_default_str();
  cmd->add_option("--regression-proportions", o->regression.proportion_weight,
                  "the regression's weight of the views' proportions beside the cells (0: the "
                  "cells alone)")
      ->capture_default_str();
}

void AddTimeOptions(CLI::App* cmd, EstimatorOptions* o) {
  cmd->add_option("--prior-weight", o->prior_weight,
                  "re-rank candidates towards the previous pose (0: off)")
      ->capture_default_str();
  cmd->add_option("--min-cutoff", o->filter.min_cutoff_hz, "One Euro filter cut-off at rest, Hz")
      ->capture_default_str();
  cmd->add_option("--beta", o->filter.beta, "One Euro filter speed coefficient")
      ->capture_default_str();
}

void AddRefineOptions(CLI::App* cmd, RefineOptions* r) {
  cmd->add_flag("--refine", r->enabled,
                "fit the model to both views after the lookup (slower: docs/matcher.md)");
  cmd->add_option("--refine-grid", r->grid, "refine: fine cells per side of the cutout")
      ->capture_default_str();
  cmd->add_option("--refine-steps", r->steps_deg, "refine: step sizes in degrees, largest first")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--refine-sweeps", r->sweeps, "refine: sweeps over the DOFs per step")
      ->capture_default_str();
  cmd->add_option("--refine-finger-search", r->finger_search_deg,
                  "refine: each finger's MCP and PIP searched this far either way first (0: off)")
      ->capture_default_str();
  cmd->add_option("--refine-finger-search-step", r->finger_search_step_deg,
                  "refine: the finger search's step in degrees")
      ->capture_default_str();
  cmd->add_option("--refine-prior", r->prior_weight, "refine: pull towards the lookup's pose")
      ->capture_default_str();
  cmd->add_option("--refine-prior-neighbours", r->prior_neighbours,
                  "refine: the pull's unit per angle is its spread over this many nearest entries")
      ->capture_default_str();
  cmd->add_option("--refine-scale", r->scale,
                  "refine: render resolution, a fraction of the database's (0.25 to 1)")
      ->capture_default_str();
}

}  // namespace handpose::cli
