// The operations (AIP-151) of every sequence the server has run: kept in memory and, when a
// data directory is given, one small JSON record per operation (the Operation message in
// protobuf's JSON mapping) under DIR/operations/, rewritten atomically on every change, so
// a finished sequence's record survives a restart. Thread-safe.
#pragma once

#include <google/longrunning/operations.pb.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace kurmet::server {

class OperationStore {
 public:
  /// data_dir empty: memory only. Otherwise loads DIR/operations/*.json; a record that was
  /// not done (the server stopped in the middle of its sequence) is closed as ABORTED /
  /// SERVER_RESTARTED. Throws std::runtime_error if the directory cannot be created.
  explicit OperationStore(std::filesystem::path data_dir);

  /// A fresh name, "operations/<kind>-<n>", n counting on from the records on disk.
  std::string NewName(const std::string& kind);
  /// Creates or replaces the record (and its file).
  void Put(const google::longrunning::Operation& operation);
  std::optional<google::longrunning::Operation> Get(const std::string& name) const;
  /// Every record, oldest first.
  std::vector<google::longrunning::Operation> List() const;
  /// Removes a record. False if there is none.
  bool Delete(const std::string& name);
  /// The record once it is done, or as it is at the deadline; nullopt if there is none.
  std::optional<google::longrunning::Operation> Wait(
      const std::string& name, std::chrono::system_clock::time_point deadline) const;

  /// Files that could not be read at start-up (logged by the server), one message each.
  const std::vector<std::string>& load_problems() const { return load_problems_; }
  const std::filesystem::path& directory() const { return directory_; }

 private:
  void Persist(const google::longrunning::Operation& operation);
  std::filesystem::path FileFor(const std::string& name) const;

  std::filesystem::path directory_;  // DIR/operations, or empty
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<std::string, google::longrunning::Operation> operations_;
  std::map<std::string, long> order_;  // name -> creation order
  long next_number_ = 1;
  std::vector<std::string> load_problems_;
};

}  // namespace kurmet::server
