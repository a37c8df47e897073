// google.longrunning.Operations over the OperationStore: Get, List, Wait, Delete, and
// Cancel (which ends a running sequence like Stop: motors holding, operation CANCELLED).
#pragma once

#include <google/longrunning/operations.grpc.pb.h>

#include "server/operations.hpp"
#include "server/robot_owner.hpp"

namespace kurmet::server {

class OperationsServiceImpl final : public google::longrunning::Operations::Service {
 public:
  OperationsServiceImpl(OperationStore& operations, RobotOwner& owner)
      : operations_(operations), owner_(owner) {}

  grpc::Status ListOperations(grpc::ServerContext* context,
                              const google::longrunning::ListOperationsRequest* request,
                              google::longrunning::ListOperationsResponse* response) override;
  grpc::Status GetOperation(grpc::ServerContext* context,
                            const google::longrunning::GetOperationRequest* request,
                            google::longrunning::Operation* response) override;
  grpc::Status DeleteOperation(grpc::ServerContext* context,
                               const google::longrunning::DeleteOperationRequest* request,
                               google::protobuf::Empty* response) override;
  grpc::Status CancelOperation(grpc::ServerContext* context,
                               const google::longrunning::CancelOperationRequest* request,
                               google::protobuf::Empty* response) override;
  grpc::Status WaitOperation(grpc::ServerContext* context,
                             const google::longrunning::WaitOperationRequest* request,
                             google::longrunning::Operation* response) override;

 private:
  OperationStore& operations_;
  RobotOwner& owner_;
};

}  // namespace kurmet::server
