#include "plant/parameter_access.hpp"

#include <stdexcept>

namespace kurmet::plant {
namespace {

struct ScalarFinder {
  const std::string& key;
  ScalarParameter found{nullptr, {0, 0}, nullptr};
  bool other_kind = false;  // the key names an integer or a vector
  void Scalar(const std::string& k, double& out, Range range, const char* doc) {
    if (k == key) found = {&out, range, doc};
  }
  void Integer(const std::string& k, int&, Range, const char*) { other_kind |= k == key; }
  void Vector(const std::string& k, Vec3Param&, Range, const char*) { other_kind |= k == key; }
};

struct KeyLister {
  std::vector<std::string> keys;
  void Scalar(const std::string& k, double&, Range, const char*) { keys.push_back(k); }
  void Integer(const std::string&, int&, Range, const char*) {}
  void Vector(const std::string&, Vec3Param&, Range, const char*) {}
};

}  // namespace

ScalarParameter FindScalarParameter(PlantParameters& parameters, const std::string& key) {
  ScalarFinder finder{key};
  VisitParameters(parameters, finder);
  if (finder.found.value != nullptr) return finder.found;
  const std::string shown = key.size() <= 80 ? key : key.substr(0, 80) + "...";
  throw std::invalid_argument(
      finder.other_kind
          ? "plant key '" + shown + "' is not a real number (an integer or a vector)"
          : "plant key '" + shown + "' is not a parameter of the plant configuration");
}

std::vector<std::string> ScalarParameterKeys() {
  PlantParameters p;
  KeyLister lister;
  VisitParameters(p, lister);
  return lister.keys;
}

}  // namespace kurmet::plant
