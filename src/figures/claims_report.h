// The paper's claims, measured (README "The paper's claims"): the claims stages of
// `qscope reproduce` (model error, sensitivity), and the tables, figures and results.md
// sections made from a profile's runs. GL-free: figures come out as Figure data for
// figure_render.h.
//
// Claims and what each reads (DIR = reproduce's output directory):
//  robustness   DIR/runs/{nfq,bsf,bsf-paper,bsf-delta64-reward,bsf-real}/seed_SSSS, their
//               model/model.json (one-step errors) and DIR/claims/model_error (K-step errors)
//  correlation  the retrain stage's fits (real-dyn seed 0, retrain/)
//  sensitivity  DIR/claims/sensitivity/<setting>/NNNN/seed_JJJJ.json
//  real-dyn     every real-dyn seed
#pragma once

#include <string>
#include <vector>

#include "experiment/claims_tasks.h"
#include "experiment/job.h"
#include "figures/figure_render.h"
#include "figures/paper_figures.h"
#include "figures/reproduce.h"

namespace qscope::figures {

// The studies of the robustness table, in the table's order.
struct ClaimsStudy {
  Algorithm algorithm;
  ModelVariant model;
  std::string title;  // "BSF-NFQ (paper model)"
  StudyVariant variant = StudyVariant::kDefault;
};
std::vector<ClaimsStudy> ClaimsStudies();
// Claim 4's checks: real-dyn studies varying a choice the paper leaves open.
std::vector<ClaimsStudy> RealDynChecks();

// ---- the stages ----

// K-step model errors of every BSF-NFQ study's runs (every model_error_every-th iteration)
// into DIR/claims/model_error/<study>/seed_SSSS.json; resumes. A task is one run (studies x
// seeds, ModelErrorTasks); only `shard`'s tasks, each writing its own file, so parts can share DIR.
int ModelErrorTasks(const Profile& p);
void ModelErrorStage(const Profile& p, const std::string& out_dir,
                     const experiment::JobControl& control, const experiment::Shard& shard = {});
// The sensitivity stage's iterations of a real-dyn run: the Fig. 3 pair (a successful
// iteration and the collapse after it), then iterations at a third and two thirds of the run.
std::vector<int> SensitivityIterations(const Profile& p, const IterationSeries& real);
// The sensitivity request of `p` (settings: patience x caps) for real-dyn seed 0.
experiment::SensitivityRequest ProfileSensitivityRequest(const Profile& p,
                                                         const std::string& out_dir);
// Retrains real-dyn seed 0 under every stopping setting (only `shard`'s tasks: each writes its
// own record files, so parts can share DIR); resumes.
void SensitivityStage(const Profile& p, const std::string& out_dir,
                      const experiment::JobControl& control, const experiment::Shard& shard = {});

// ---- the report ----

// Every number the claims' sections and figures show, read from DIR.
struct ClaimsReport {
  std::string markdown;         // the results.md sections
  std::vector<Figure> figures;  // claims_robustness, claims_correlation, claims_sensitivity
};
// Throws StoreError when a study or stage output is missing.
ClaimsReport BuildClaimsReport(const Profile& p, const std::string& out_dir);

}  // namespace qscope::figures
