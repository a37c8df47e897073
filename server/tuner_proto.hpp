// The tuner's jobs in kurmet.v1 terms: a submitted JobSpec as the tuner's, and a job as
// the google.longrunning.Operation every TunerService (and Operations) call returns.
#pragma once

#include <google/longrunning/operations.pb.h>

#include "kurmet/v1/tuner_service.pb.h"
#include "server/status_details.hpp"
#include "tuner/job_manager.hpp"

namespace kurmet::server {

/// The spec with its defaults filled in (algorithm cobyla, 300 evaluations, seed 1), or
/// the INVALID_ARGUMENT naming the request field ("spec.jump", ...).
tuner::JobSpec JobSpecFromProto(const v1::JobSpec& spec);
v1::JobSpec JobSpecToProto(const tuner::JobSpec& spec);

/// The request field an InvalidJob's spec field is, in the requested kind:
/// "spec.max_evaluations", "spec.jump.params_yaml", "spec.calibrate.log_csv", ...
std::string RequestFieldOf(const tuner::InvalidJob& error, const v1::JobSpec& requested);

/// done once the job is finished: response a TuningResult when it succeeded, error
/// CANCELLED / JOB_CANCELLED or INTERNAL / JOB_FAILED otherwise; metadata a TuningMetadata.
google::longrunning::Operation JobToOperation(const tuner::JobSnapshot& job);

v1::JobState JobStateToProto(tuner::JobState state);

}  // namespace kurmet::server
