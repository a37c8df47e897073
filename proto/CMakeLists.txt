# proto: the kurmet.v1 gRPC contract (issue 3). Generated code will be linked by server/ and
# clients/ only.
add_library(kurmet_proto INTERFACE)
