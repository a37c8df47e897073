// TunerService in process: a job watched to its end streams growing progress and ends with
// the result GetJob and Operations report; a job runs while the robot runs a drop; bad
// specs are INVALID_ARGUMENT naming the request field; a full queue is RESOURCE_EXHAUSTED;
// a retried request_id is the same job; cancel through either service; a 20 kB name is
// NOT_FOUND with the name cut short, not a trailer overflow.
#include <google/longrunning/operations.grpc.pb.h>
#include <gtest/gtest.h>

#include "tests/release_only.hpp"

#include "tests/server/in_process_server.hpp"
#include "tests/server/job_support.hpp"

namespace kurmet::testing {
namespace {

class TunerServiceTest : public InProcessServerTest {
 protected:
  std::unique_ptr<v1::TunerService::Stub> tuner_ =
      v1::TunerService::NewStub(runtime_.InProcessChannel());
  std::unique_ptr<google::longrunning::Operations::Stub> operations_ =
      google::longrunning::Operations::NewStub(runtime_.InProcessChannel());

  std::string Submit(const v1::SubmitJobRequest& request) {
    google::longrunning::Operation op;
    const grpc::Status s = SubmitJob(*tuner_, request, op);
    EXPECT_TRUE(s.ok()) << s.error_message();
    EXPECT_FALSE(op.done());
    return op.name();
  }
  std::string Refused(const v1::SubmitJobRequest& request, grpc::StatusCode code) {
    google::longrunning::Operation op;
    const grpc::Status s = SubmitJob(*tuner_, request, op);
    EXPECT_EQ(s.error_code(), code) << s.error_message();
    return ErrorInfoOf(s).metadata["field"];
  }
};

TEST_F(TunerServiceTest, AWatchedJobStreamsItsProgressAndEndsWithTheResultEveryoneReports) {
  const std::string name = Submit(JumpJobRequest(10, "cobyla"));
  grpc::ClientContext context;
  SetDeadline(context, std::chrono::seconds(300));
  v1::WatchJobRequest request;
  request.set_name(name);
  request.set_min_interval_s(0.001);
  auto reader = tuner_->WatchJob(&context, request);
  google::longrunning::Operation op;
  std::vector<google::longrunning::Operation> updates;
  while (reader->Read(&op)) updates.push_back(op);
  ASSERT_TRUE(reader->Finish().ok());
  ASSERT_GE(updates.size(), 2u);
  int done = -1;
  for (const auto& u : updates) {
    const int now = MetadataOf(u).evaluations_done();
    EXPECT_GE(now, done);
    done = now;
  }
  const auto& last = updates.back();
  ASSERT_TRUE(last.done());
  EXPECT_EQ(MetadataOf(last).state(), v1::JOB_STATE_SUCCEEDED);
  const v1::TuningResult r = ResultOf(last);
  EXPECT_EQ(r.evaluations(), 10);
  EXPECT_EQ(r.best_params_size(), 16);
  // COBYLA starts at Table 5.1: its baseline is 0.835 m (CONTROL.md §5), and the best is no
  // lower.
  EXPECT_NEAR(r.baseline_primary_height_m(), 0.835, 0.005);
  EXPECT_GE(r.primary_height_m(), r.baseline_primary_height_m() - 1e-12);

  grpc::ClientContext list_context;
  google::longrunning::ListOperationsResponse listed;
  ASSERT_TRUE(
      operations_
          ->ListOperations(&list_context, google::longrunning::ListOperationsRequest(), &listed)
          .ok());
  bool found = false;
  for (const auto& o : listed.operations()) found = found || (o.name() == name && o.done());
  EXPECT_TRUE(found) << name << " is not in ListOperations, done";
  grpc::ClientContext evaluations_context;
  v1::ListEvaluationsRequest er;
  er.set_name(name);
  v1::ListEvaluationsResponse table;
  er.set_page_size(6);  // two pages
  ASSERT_TRUE(tuner_->ListEvaluations(&evaluations_context, er, &table).ok());
  ASSERT_EQ(table.evaluations_size(), 6);
  EXPECT_EQ(table.parameter_names_size(), 16);
  ASSERT_FALSE(table.next_page_token().empty());
  grpc::ClientContext second_context;
  er.set_page_token(table.next_page_token());
  v1::ListEvaluationsResponse rest;
  ASSERT_TRUE(tuner_->ListEvaluations(&second_context, er, &rest).ok());
  ASSERT_EQ(rest.evaluations_size(), 4);
  EXPECT_TRUE(rest.next_page_token().empty());
  EXPECT_EQ(rest.evaluations(0).index(), 7);
  // The stored table (not the result's own copy) has the best where the result says, and
  // no evaluation below it.
  double least = 1e9;
  for (const auto* t : {&table, &rest}) {
    for (const auto& row : t->evaluations()) {
      if (row.index() == r.best_index()) {
        EXPECT_EQ(row.objective(), r.best_objective());
      }
      bool safe = row.ok();
      for (double c : row.constraints()) safe = safe && c <= 0;
      if (safe) least = std::min(least, row.objective());
    }
  }
  if (r.constraints_ok()) {
    EXPECT_EQ(least, r.best_objective());
  }
}

TEST_F(TunerServiceTest, AJobRunsWhileTheRobotRunsADrop) {
  const std::string name = Submit(JumpJobRequest(100000, "cobyla"));
  PollJob(*tuner_, name, [](const v1::TuningMetadata& m) { return m.evaluations_done() > 0; });
  const SequenceCall drop = CallSequence(*robot_, DropRequest(0.3));
  EXPECT_TRUE(drop.status.ok()) << drop.status.error_message();
  EXPECT_TRUE(drop.has_result);
  grpc::ClientContext context;
  google::longrunning::CancelOperationRequest cancel;
  cancel.set_name(name);
  google::protobuf::Empty empty;
  ASSERT_TRUE(operations_->CancelOperation(&context, cancel, &empty).ok());
  const auto op = WaitJobDone(*tuner_, name);
  ASSERT_TRUE(op.done());
  EXPECT_EQ(MetadataOf(op).state(), v1::JOB_STATE_CANCELLED);
  EXPECT_EQ(ErrorInfoOf(op.error()).reason, "JOB_CANCELLED");
}

TEST_F(TunerServiceTest, BadSpecsAreInvalidArgumentNamingTheRequestField) {
  auto r = JumpJobRequest(-1, "cobyla");
  EXPECT_EQ(Refused(r, grpc::StatusCode::INVALID_ARGUMENT), "spec.max_evaluations");
  r = JumpJobRequest(5, "simplex");
  EXPECT_EQ(Refused(r, grpc::StatusCode::INVALID_ARGUMENT), "spec.algorithm");
  r = JumpJobRequest(5, "cobyla");
  r.mutable_spec()->clear_jump();
  EXPECT_EQ(Refused(r, grpc::StatusCode::INVALID_ARGUMENT), "spec.jump");
  r = JumpJobRequest(5, "cobyla");
  r.mutable_spec()->mutable_jump()->set_params_yaml("primary: {thrust_time_s: .nan}");
  EXPECT_EQ(Refused(r, grpc::StatusCode::INVALID_ARGUMENT), "spec.jump.params_yaml");
  r = JumpJobRequest(5, "cobyla");
  r.mutable_spec()->mutable_jump()->add_plant_set("ground.stiffness=banana");
  EXPECT_EQ(Refused(r, grpc::StatusCode::INVALID_ARGUMENT), "spec.jump.plant_set");
  r = JumpJobRequest(5, "cobyla");
  r.set_request_id(std::string(200, 'x'));
  EXPECT_EQ(Refused(r, grpc::StatusCode::INVALID_ARGUMENT), "request_id");
  grpc::ClientContext context;
  v1::ListJobsResponse jobs;
  ASSERT_TRUE(tuner_->ListJobs(&context, v1::ListJobsRequest(), &jobs).ok());
  EXPECT_EQ(jobs.jobs_size(), 0);
}

TEST_F(TunerServiceTest, HugeNamesAreNotFoundWithTheNameCutShort) {
  const std::string huge = "operations/tune-" + std::string(20000, '9');
  const std::string traversal = "operations/../../etc/" + std::string(20000, 'a');
  for (const std::string& name : {huge, traversal}) {
    google::longrunning::Operation op;
    const grpc::Status got = GetJob(*tuner_, name, op);
    EXPECT_EQ(got.error_code(), grpc::StatusCode::NOT_FOUND);
    EXPECT_LT(got.error_message().size(), 200u);
    grpc::ClientContext c1, c2, c3;
    google::longrunning::GetOperationRequest get;
    get.set_name(name);
    const grpc::Status s1 = operations_->GetOperation(&c1, get, &op);
    EXPECT_EQ(s1.error_code(), grpc::StatusCode::NOT_FOUND);
    EXPECT_LT(s1.error_message().size(), 200u);
    google::longrunning::WaitOperationRequest wait;
    wait.set_name(name);
    const grpc::Status s2 = operations_->WaitOperation(&c2, wait, &op);
    EXPECT_EQ(s2.error_code(), grpc::StatusCode::NOT_FOUND);
    v1::CancelJobRequest cancel;
    cancel.set_name(name);
    const grpc::Status s3 = tuner_->CancelJob(&c3, cancel, &op);
    EXPECT_EQ(s3.error_code(), grpc::StatusCode::NOT_FOUND);
  }
}

TEST_F(TunerServiceTest, AFullQueueIsResourceExhaustedAndARetriedRequestIdIsTheSameJob) {
  server::ServerOptions options = InProcessServerTest::Options();
  options.max_queued_jobs = 1;
  server::ServerRuntime small(options);
  auto tuner = v1::TunerService::NewStub(small.InProcessChannel());
  google::longrunning::Operation running, queued, op;
  ASSERT_TRUE(SubmitJob(*tuner, JumpJobRequest(100000, "cobyla"), running).ok());
  PollJob(*tuner, running.name(),
          [](const v1::TuningMetadata& m) { return m.state() == v1::JOB_STATE_RUNNING; });
  auto tagged = JumpJobRequest(5, "cobyla");
  tagged.set_request_id("lab-retry-1");
  ASSERT_TRUE(SubmitJob(*tuner, tagged, queued).ok());
  const grpc::Status full = SubmitJob(*tuner, JumpJobRequest(5, "cobyla"), op);
  EXPECT_EQ(full.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << full.error_message();
  EXPECT_EQ(ErrorInfoOf(full).reason, "QUEUE_FULL");
  // The retry is the same job, even with the queue full.
  const grpc::Status retried = SubmitJob(*tuner, tagged, op);
  ASSERT_TRUE(retried.ok()) << retried.error_message();
  EXPECT_EQ(op.name(), queued.name());
  for (const auto* name : {&queued.name(), &running.name()}) {
    grpc::ClientContext context;
    v1::CancelJobRequest cancel;
    cancel.set_name(*name);
    ASSERT_TRUE(tuner->CancelJob(&context, cancel, &op).ok());
  }
  EXPECT_EQ(MetadataOf(WaitJobDone(*tuner, queued.name())).state(), v1::JOB_STATE_CANCELLED);
  EXPECT_EQ(MetadataOf(WaitJobDone(*tuner, running.name())).state(), v1::JOB_STATE_CANCELLED);
}

TEST_F(TunerServiceTest, AJobOnMpiWorkersEndsAsTheSameJobOnThreads) {
  KURMET_RELEASE_ONLY("tuner.MpiEvaluator.ASearchOnMpiWorkersEqualsTheThreadPoolsBitForBit");
  server::ServerOptions options = InProcessServerTest::Options();
  options.mpi_launcher = {"mpirun", "--allow-run-as-root", "--oversubscribe"};
  options.worker_path = KURMET_WORKER_PATH;
  server::ServerRuntime mpi_server(options);
  auto tuner = v1::TunerService::NewStub(mpi_server.InProcessChannel());
  std::vector<v1::TuningResult> results;
  for (const char* backend : {"mpi", "threads"}) {
    SCOPED_TRACE(backend);
    auto request = JumpJobRequest(24, "pso_gen", 4);  // 3 batches of 8
    request.mutable_spec()->set_backend(backend);
    request.mutable_spec()->set_workers(2);
    request.mutable_spec()->set_population(8);
    google::longrunning::Operation op;
    ASSERT_TRUE(SubmitJob(*tuner, request, op).ok());
    op = WaitJobDone(*tuner, op.name());
    ASSERT_EQ(MetadataOf(op).state(), v1::JOB_STATE_SUCCEEDED) << op.error().message();
    EXPECT_EQ(MetadataOf(op).spec().backend(), backend);
    results.push_back(ResultOf(op));
  }
  EXPECT_EQ(results[0].evaluations(), 24);
  EXPECT_EQ(results[0].best_index(), results[1].best_index());
  EXPECT_EQ(results[0].best_objective(), results[1].best_objective());
  ASSERT_EQ(results[0].best_params_size(), results[1].best_params_size());
  for (int i = 0; i < results[0].best_params_size(); ++i) {
    EXPECT_EQ(results[0].best_params(i).value(), results[1].best_params(i).value());
  }
  // mpi for an algorithm that evaluates one at a time is refused, naming the field.
  auto cobyla = JumpJobRequest(10, "cobyla");
  cobyla.mutable_spec()->set_backend("mpi");
  google::longrunning::Operation op;
  const grpc::Status refused = SubmitJob(*tuner, cobyla, op);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(ErrorInfoOf(refused).metadata["field"], "spec.backend");
}

}  // namespace
}  // namespace kurmet::testing
