#include "server/sequence_job.hpp"

namespace kurmet::server {

google::protobuf::Any SequenceJob::Metadata(v1::MotionState state, double t_s,
                                            const google::protobuf::Timestamp& start_time,
                                            const google::protobuf::Timestamp* end_time) const {
  v1::SequenceMetadata metadata;
  *metadata.mutable_request() = request;
  metadata.set_state(state);
  metadata.set_t_s(t_s);
  *metadata.mutable_start_time() = start_time;
  if (end_time) *metadata.mutable_end_time() = *end_time;
  metadata.set_backend(backend);
  google::protobuf::Any any;
  any.PackFrom(metadata);
  return any;
}

}  // namespace kurmet::server
