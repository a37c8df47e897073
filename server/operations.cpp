#include "server/operations.hpp"

#include <google/protobuf/util/json_util.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "server/status_details.hpp"

namespace kurmet::server {
namespace {

constexpr char kNamePrefix[] = "operations/";

// The number after the last '-' of "operations/<kind>-<n>"; 0 if there is none.
long NameNumber(const std::string& name) {
  const auto dash = name.rfind('-');
  if (dash == std::string::npos) return 0;
  try {
    return std::stol(name.substr(dash + 1));
  } catch (const std::exception&) {
    return 0;
  }
}

}  // namespace

OperationStore::OperationStore(std::filesystem::path data_dir) {
  if (data_dir.empty()) return;
  directory_ = data_dir / "operations";
  std::error_code ec;
  std::filesystem::create_directories(directory_, ec);
  if (ec) {
    throw std::runtime_error("cannot create the data directory " + directory_.string() + ": " +
                             ec.message());
  }
  std::vector<google::longrunning::Operation> loaded;
  for (const auto& entry : std::filesystem::directory_iterator(directory_)) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    google::longrunning::Operation operation;
    const auto status = google::protobuf::util::JsonStringToMessage(text.str(), &operation);
    if (!status.ok() || operation.name().rfind(kNamePrefix, 0) != 0) {
      load_problems_.push_back(entry.path().string() + ": not an operation record (" +
                               std::string(status.message()) + "); ignored");
      continue;
    }
    loaded.push_back(std::move(operation));
  }
  std::sort(loaded.begin(), loaded.end(), [](const auto& a, const auto& b) {
    return NameNumber(a.name()) < NameNumber(b.name());
  });
  for (auto& operation : loaded) {
    if (!operation.done()) {
      // Nothing can still be running after a restart: close the record so that nobody
      // waits on it forever.
      ServiceError error{grpc::StatusCode::ABORTED,
                         reason::kServerRestarted,
                         "the server stopped before the sequence finished; the robot was left "
                         "holding or powered down",
                         {{"operation", operation.name()}}};
      operation.set_done(true);
      *operation.mutable_error() = ToRpcStatus(error);
      Persist(operation);
    }
    next_number_ = std::max(next_number_, NameNumber(operation.name()) + 1);
    order_[operation.name()] = NameNumber(operation.name());
    operations_[operation.name()] = std::move(operation);
  }
}

std::string OperationStore::NewName(const std::string& kind) {
  std::lock_guard lock(mutex_);
  std::ostringstream name;
  name << kNamePrefix << kind << "-" << next_number_++;
  return name.str();
}

std::filesystem::path OperationStore::FileFor(const std::string& name) const {
  return directory_ / (name.substr(sizeof(kNamePrefix) - 1) + ".json");
}

void OperationStore::Persist(const google::longrunning::Operation& operation) {
  if (directory_.empty()) return;
  std::string json;
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.preserve_proto_field_names = true;
  if (!google::protobuf::util::MessageToJsonString(operation, &json, options).ok()) return;
  // Write then rename: a crash leaves either the old record or the new one, never half.
  const std::filesystem::path path = FileFor(operation.name());
  const std::filesystem::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    out << json;
    if (!out) return;
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
}

void OperationStore::Put(const google::longrunning::Operation& operation) {
  {
    std::lock_guard lock(mutex_);
    if (!order_.count(operation.name())) order_[operation.name()] = NameNumber(operation.name());
    operations_[operation.name()] = operation;
    Persist(operation);
  }
  changed_.notify_all();
}

std::optional<google::longrunning::Operation> OperationStore::Get(const std::string& name) const {
  std::lock_guard lock(mutex_);
  const auto it = operations_.find(name);
  if (it == operations_.end()) return std::nullopt;
  return it->second;
}

std::vector<google::longrunning::Operation> OperationStore::List() const {
  std::lock_guard lock(mutex_);
  std::vector<std::pair<long, const google::longrunning::Operation*>> sorted;
  for (const auto& [name, operation] : operations_)
    sorted.emplace_back(order_.at(name), &operation);
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<google::longrunning::Operation> list;
  for (const auto& entry : sorted) list.push_back(*entry.second);
  return list;
}

bool OperationStore::Delete(const std::string& name) {
  std::lock_guard lock(mutex_);
  if (!operations_.erase(name)) return false;
  order_.erase(name);
  if (!directory_.empty()) {
    std::error_code ec;
    std::filesystem::remove(FileFor(name), ec);
  }
  return true;
}

std::optional<google::longrunning::Operation> OperationStore::Wait(
    const std::string& name, std::chrono::system_clock::time_point deadline) const {
  std::unique_lock lock(mutex_);
  changed_.wait_until(lock, deadline, [&] {
    const auto it = operations_.find(name);
    return it == operations_.end() || it->second.done();
  });
  const auto it = operations_.find(name);
  if (it == operations_.end()) return std::nullopt;
  return it->second;
}

}  // namespace kurmet::server
