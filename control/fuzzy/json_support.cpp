#include "control/fuzzy/json_support.hpp"

#include <algorithm>
#include <cmath>

namespace kurmet::control::fuzzy::detail {

void Problems::ThrowIfAny() const {
  if (problems_.empty()) return;
  if (problems_.size() == 1) throw std::runtime_error(source_ + ": " + problems_.front());
  constexpr std::size_t kShown = 20;
  std::string text = source_ + ": " + std::to_string(problems_.size()) + " problems:";
  for (std::size_t i = 0; i < std::min(kShown, problems_.size()); ++i) {
    text += "\n  " + problems_[i];
  }
  if (problems_.size() > kShown) {
    text += "\n  ... and " + std::to_string(problems_.size() - kShown) + " more";
  }
  throw std::runtime_error(text);
}

void Problems::Throw(std::string problem) {
  Add(std::move(problem));
  ThrowIfAny();
  throw std::logic_error("unreachable");
}

namespace {

// The index of the rule object around byte offset `at`, if the text there is inside one (or
// inside an object nested in one, like its training record).
std::string RuleAround(std::string_view text, std::size_t at) {
  std::size_t end = std::min(at, text.size());
  for (int level = 0; level < 3 && end > 0; ++level) {
    const std::size_t open = text.rfind('{', end - 1);
    if (open == std::string_view::npos || open == 0) return {};
    const std::size_t close = text.find('}', open);
    if (level > 0 && close < end) return {};  // closed before the inner object: not around it
    const std::string_view object =
        text.substr(open, close == std::string_view::npos ? std::string_view::npos : close - open);
    const std::size_t key = object.find("\"index\"");
    if (key != std::string_view::npos) {
      const std::size_t quote = object.find('"', object.find(':', key));
      if (quote == std::string_view::npos) return {};
      const std::size_t last = object.find('"', quote + 1);
      if (last == std::string_view::npos || last - quote > 16) return {};
      return std::string(object.substr(quote + 1, last - quote - 1));
    }
    end = open;
  }
  return {};
}

std::pair<std::size_t, std::size_t> LineColumn(std::string_view text, std::size_t at) {
  at = std::min(at, text.size());
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i + 1 < at; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

}  // namespace

Json ParseDocument(std::string_view text, const std::string& source) {
  try {
    return Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    const auto [line, column] = LineColumn(text, e.byte);
    std::string where = "line " + std::to_string(line) + ", column " + std::to_string(column);
    if (const std::string rule = RuleAround(text, e.byte); !rule.empty()) {
      where += " (in rule " + rule + ")";
    }
    // nlohmann's message repeats its own position; keep the part after "error: ".
    std::string what = e.what();
    if (const std::size_t p = what.find("error: "); p != std::string::npos) {
      what = what.substr(p + 7);
    }
    throw std::runtime_error(source + ": not valid JSON at " + where + ": " + what);
  } catch (const Json::exception& e) {
    // Valid syntax the reader cannot hold, such as a number beyond a double (1e400).
    std::string what = e.what();
    if (const std::size_t p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
    throw std::runtime_error(source + ": not valid JSON: " + what);
  }
}

void CheckKeys(const Json& object, const std::string& pointer,
               std::initializer_list<std::string_view> allowed, Problems& problems) {
  for (const auto& item : object.items()) {
    if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end()) {
      problems.Add((pointer.empty() ? std::string("top level") : pointer) + ": unknown key " +
                   Quoted(item.key()));
    }
  }
}

void CheckHeader(const Json& doc, std::string_view format,
                 std::initializer_list<std::string_view> allowed_keys, Problems& problems) {
  if (!doc.is_object()) problems.Throw("the document is not a JSON object");
  const auto f = doc.find("format");
  if (f == doc.end() || !f->is_string() || f->get<std::string>() != format) {
    problems.Throw("\"format\" must be " + Quoted(format) + ", found " +
                   (f == doc.end() ? std::string("none") : f->dump()));
  }
  const auto v = doc.find("version");
  if (v == doc.end() || !v->is_number_integer() || v->get<long long>() != 1) {
    problems.Throw("\"version\" " + (v == doc.end() ? std::string("is missing") : v->dump()) +
                   " is not supported: this program reads version 1");
  }
  CheckKeys(doc, "", allowed_keys, problems);
}

MembershipCentres ParseCentres(const Json& doc, Problems& problems) {
  const auto c = doc.find("centres");
  if (c == doc.end() || !c->is_object()) {
    problems.Throw("\"centres\" must be an object with the arrays h_o, v_o, dh_d, dv_d");
  }
  CheckKeys(*c, "/centres", {"h_o", "v_o", "dh_d", "dv_d"}, problems);
  MembershipCentres centres;
  for (int i = 0; i < kNumInputs; ++i) {
    const std::string pointer = std::string("/centres/") + InputName(i);
    const auto a = c->find(InputName(i));
    centres.centres[i].clear();
    if (a == c->end() || !a->is_array()) {
      problems.Add(pointer + ": missing, or not an array of numbers");
      continue;
    }
    for (std::size_t k = 0; k < a->size(); ++k) {
      if (!(*a)[k].is_number()) {
        problems.Add(pointer + "/" + std::to_string(k) + ": " + (*a)[k].dump() +
                     " is not a number");
        continue;
      }
      centres.centres[i].push_back((*a)[k].get<double>());
    }
  }
  problems.ThrowIfAny();
  for (const std::string& p : CheckCentres(centres)) problems.Add("centres: " + p);
  problems.ThrowIfAny();
  return centres;
}

std::optional<double> FiniteNumber(const Json& object, const char* key, const std::string& where,
                                   Problems& problems) {
  const auto v = object.find(key);
  if (v == object.end()) {
    problems.Add(where + ": " + Quoted(key) + " is missing");
    return std::nullopt;
  }
  if (!v->is_number() || !std::isfinite(v->get<double>())) {
    problems.Add(where + ": " + Quoted(key) + " is " + v->dump() + ", not a finite number");
    return std::nullopt;
  }
  return v->get<double>();
}

std::string RuleWhere(std::size_t position, const std::string& index_text) {
  std::string where = "/rules/" + std::to_string(position);
  if (!index_text.empty()) where += " (rule " + index_text + ")";
  return where;
}

std::string Number(double x) {
  return Json(x).dump();  // nlohmann writes the shortest round-trip form; non-finite as null
}

std::string CentresText(const MembershipCentres& m) {
  std::string text = "  \"centres\": {\n";
  for (int i = 0; i < kNumInputs; ++i) {
    text += "    " + Quoted(InputName(i)) + ": [";
    for (std::size_t k = 0; k < m.centres[i].size(); ++k) {
      text += (k ? ", " : "") + Number(m.centres[i][k]);
    }
    text += i + 1 < kNumInputs ? "],\n" : "]\n";
  }
  return text + "  }";
}

std::string Quoted(std::string_view text) {
  return Json(std::string(text)).dump();
}

std::vector<int> ForEachRule(
    const Json& doc, const Rulebase& grid, std::string_view rules_what,
    std::initializer_list<std::string_view> allowed, Problems& problems,
    const std::function<void(const Json& entry, int flat, const std::string& where)>& visit) {
  const auto rules = doc.find("rules");
  if (rules == doc.end() || !rules->is_array()) {
    problems.Throw("\"rules\" must be an array " + std::string(rules_what));
  }
  std::vector<int> seen_at(static_cast<std::size_t>(grid.size()), -1);
  for (std::size_t p = 0; p < rules->size(); ++p) {
    const Json& r = (*rules)[p];
    if (!r.is_object()) {
      problems.Add(RuleWhere(p, "") + ": a rule must be an object");
      continue;
    }
    const auto index_value = r.find("index");
    const std::string index_text =
        index_value != r.end() && index_value->is_string() ? index_value->get<std::string>() : "";
    const std::string where = RuleWhere(p, index_text);
    CheckKeys(r, where, allowed, problems);
    const std::optional<RuleIndex> index = ParseRuleIndex(index_text, grid.centres());
    if (!index) {
      problems.Add(where + ": \"index\" " +
                   (index_value == r.end() ? std::string("is missing") : index_value->dump()) +
                   " is not a rule of this grid (one digit per input: h_o 1.." +
                   std::to_string(grid.count(0)) + ", v_o 1.." + std::to_string(grid.count(1)) +
                   ", dh_d 1.." + std::to_string(grid.count(2)) + ", dv_d 1.." +
                   std::to_string(grid.count(3)) + ")");
      continue;
    }
    const int flat = grid.Flat(*index);
    if (seen_at[flat] >= 0) {
      problems.Add(where + ": rule " + index_text + " appears twice (first at /rules/" +
                   std::to_string(seen_at[flat]) + ")");
      continue;
    }
    seen_at[flat] = static_cast<int>(p);
    visit(r, flat, where);
  }
  return seen_at;
}

}  // namespace kurmet::control::fuzzy::detail
