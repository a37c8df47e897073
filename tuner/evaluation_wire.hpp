// The bytes the tuner and its OpenMPI workers exchange (tuner/mpi_evaluator.hpp,
// kurmet-worker): a request (index, seed, x) and its evaluation, doubles as their bytes so
// that a result read back is the one evaluated, bit for bit. Both ends are the same build
// on the same kind of machine (an MPI job), so the host's byte order is used.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tuner/optimiser.hpp"

namespace kurmet::tuner::wire {

/// One request: index, seed, x.
std::string EncodeRequest(const EvaluationRecord& r);
EvaluationRecord DecodeRequest(const std::string& bytes);

/// One result: index, the evaluation, duration.
std::string EncodeResult(const EvaluationRecord& r);
/// Throws std::runtime_error on a truncated or malformed message.
EvaluationRecord DecodeResult(const std::string& bytes);

/// A length-prefixed frame on a file descriptor (the pipes to and from the relay).
void WriteFrame(int fd, const std::string& bytes);
/// false at end of file before a frame began; throws std::runtime_error on a short frame.
bool ReadFrame(int fd, std::string& bytes);

}  // namespace kurmet::tuner::wire
