#include "io/JsonReader.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include "io/ConfigError.hpp"

namespace dlm::io {

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  if (lo_open ? !(x > lo) : !(x >= lo)) return false;
  if (hi_open ? !(x < hi) : !(x <= hi)) return false;
  return true;
}

std::string Range::describe() const {
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi && !lo_open && !hi_open && lo > -1e11)
    return "in [" + format_number(lo) + ", " + format_number(hi) + "]";
  std::string s;
  if (has_lo) s += std::string(lo_open ? "> " : ">= ") + format_number(lo);
  if (has_hi)
    s += std::string(s.empty() ? "" : " and ") + (hi_open ? "< " : "<= ") + format_number(hi);
  return s.empty() ? "any finite number" : s;
}

std::string format_number(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const std::size_t sub = diag + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1);
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, sub});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// The quoted names of a list of Choice or ModelEntry.
template <class Named>
std::string choice_names(const std::vector<Named>& choices) {
  std::vector<std::string> names;
  for (const auto& c : choices) names.push_back("'" + c.name + "'");
  return join(names);
}

std::string json_type(const Json& j) {
  return j.type_name();
}

/// A key's default and rule as its KeyDoc shows them (JsonReader::find).
std::pair<std::string, std::string> docs(std::string default_value, std::string rule) {
  return {std::move(default_value), std::move(rule)};
}

}  // namespace

std::string closest_name(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

JsonReader::JsonReader(ReadContext& ctx, const Json* node, std::string path, Json* resolved)
    : ctx_(ctx), node_(node), path_(std::move(path)), resolved_(resolved) {
  known_.reserve(16);  // the keys of one object: one allocation (a body file reads per row)
  if (node_ && !node_->is_object())
    throw ConfigError(ctx_.file, path_, "must be an object, got " + json_type(*node_));
}

std::string JsonReader::path_of(const std::string& key) const {
  return path_ + "/" + key;
}

void JsonReader::fail(const std::string& key, const std::string& rule) const {
  throw ConfigError(ctx_.file, key.empty() ? path_ : path_of(key), rule);
}

template <class DefaultAndRule>
const Json* JsonReader::find(const char* key, const char* type, const char* unit,
                             DefaultAndRule&& default_and_rule, const char* doc) {
  known_.emplace_back(key);
  if (ctx_.document) {
    auto [default_value, rule] = default_and_rule();
    ctx_.docs.push_back({path_of(key), type, unit, std::move(default_value), std::move(rule), doc});
  }
  if (!node_) return nullptr;
  const auto it = node_->find(key);
  return it == node_->end() ? nullptr : &*it;
}

void JsonReader::number(const char* key, double& value, const Range& range, const char* unit,
                        const char* doc) {
  const auto defaults = [&] { return docs(format_number(value), range.describe()); };
  if (const Json* j = find(key, "number", unit, defaults, doc)) {
    if (!j->is_number()) fail(key, "must be a number, got " + json_type(*j));
    const double x = j->get<double>();
    if (!range.contains(x))
      fail(key, "must be " + range.describe() + " (got " + format_number(x) + ")");
    value = x;
  }
  (*resolved_)[key] = value;
}

void JsonReader::integer(const char* key, int& value, int lo, int hi, const char* doc) {
  const std::string rule = "integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  const auto defaults = [&] { return docs(std::to_string(value), rule); };
  if (const Json* j = find(key, "integer", "", defaults, doc)) {
    if (!j->is_number_integer())
      fail(key, "must be an integer, got " + json_type(*j) + " " + j->dump());
    const auto x = j->get<long long>();
    if (x < lo || x > hi) fail(key, "must be an " + rule + " (got " + std::to_string(x) + ")");
    value = static_cast<int>(x);
  }
  (*resolved_)[key] = value;
}

void JsonReader::text(const char* key, std::string& value, const char* doc) {
  const auto defaults = [&] { return docs("\"" + value + "\"", ""); };
  if (const Json* j = find(key, "string", "", defaults, doc)) {
    if (!j->is_string()) fail(key, "must be a string, got " + json_type(*j));
    value = j->get<std::string>();
  }
  (*resolved_)[key] = value;
}

void JsonReader::boolean(const char* key, bool& value, const char* doc) {
  const auto defaults = [&] { return docs(value ? "true" : "false", "true or false"); };
  if (const Json* j = find(key, "boolean", "", defaults, doc)) {
    if (!j->is_boolean()) fail(key, "must be true or false, got " + json_type(*j));
    value = j->get<bool>();
  }
  (*resolved_)[key] = value;
}

void JsonReader::choice(const char* key, std::string& value, const std::vector<Choice>& choices,
                        const char* doc) {
  choose(key, value, choices, doc);
}

template <class Named>
void JsonReader::choose(const char* key, std::string& value, const std::vector<Named>& choices,
                        const char* doc) {
  const auto defaults = [&] {
    return docs("\"" + value + "\"", "one of " + choice_names(choices));
  };
  if (const Json* j = find(key, "string", "", defaults, doc)) {
    if (!j->is_string()) fail(key, "must be a string, got " + json_type(*j));
    const auto& s = j->get_ref<const std::string&>();
    const bool ok =
        std::any_of(choices.begin(), choices.end(), [&](const Named& c) { return c.name == s; });
    if (!ok) fail(key, "unknown value '" + s + "'; valid: " + choice_names(choices));
    value = s;
  }
  (*resolved_)[key] = value;
}

void JsonReader::choice_list(const char* key, std::vector<std::string>& value,
                             const std::vector<Choice>& choices, const char* doc) {
  const auto defaults = [&] {
    std::string def;
    for (const auto& v : value) def += (def.empty() ? "" : ", ") + ("\"" + v + "\"");
    return docs("[" + def + "]", "each one of " + choice_names(choices));
  };
  if (const Json* j = find(key, "array of strings", "", defaults, doc)) {
    if (!j->is_array()) fail(key, "must be an array of strings, got " + json_type(*j));
    std::vector<std::string> out;
    for (std::size_t i = 0; i < j->size(); ++i) {
      const Json& e = (*j)[i];
      const std::string p = std::string(key) + "/" + std::to_string(i);
      if (!e.is_string()) fail(p, "must be a string, got " + json_type(e));
      const auto s = e.get<std::string>();
      if (std::none_of(choices.begin(), choices.end(),
                       [&](const Choice& c) { return c.name == s; }))
        fail(p, "unknown value '" + s + "'; valid: " + choice_names(choices));
      if (std::find(out.begin(), out.end(), s) != out.end()) fail(p, "'" + s + "' is listed twice");
      out.push_back(s);
    }
    value = out;
  }
  (*resolved_)[key] = value;
}

double JsonReader::list_entry(const char* key, const Json& array, std::size_t i,
                              const Range& range) const {
  const Json& e = array[i];
  const std::string p = std::string(key) + "/" + std::to_string(i);
  if (!e.is_number()) fail(p, "must be a number, got " + json_type(e));
  const double x = e.get<double>();
  if (!range.contains(x))
    fail(p, "must be " + range.describe() + " (got " + format_number(x) + ")");
  return x;
}

void JsonReader::vec2(const char* key, std::array<double, 2>& value, const Range& range,
                      const char* unit, const char* doc) {
  const auto defaults = [&] {
    return docs("[" + format_number(value[0]) + ", " + format_number(value[1]) + "]",
                "each " + range.describe());
  };
  if (const Json* j = find(key, "[number, number]", unit, defaults, doc)) {
    if (!j->is_array() || j->size() != 2)
      fail(key, "must be an array of two numbers, got " + j->dump());
    for (std::size_t i = 0; i < 2; ++i) value[i] = list_entry(key, *j, i, range);
  }
  (*resolved_)[key] = value;
}

void JsonReader::number_list(const char* key, std::vector<double>& value, std::size_t min_size,
                             const Range& range, const char* unit, const char* doc) {
  const auto rule = [&] {
    return "at least " + std::to_string(min_size) + " numbers, each " + range.describe();
  };
  const auto defaults = [&] {
    std::string def;
    for (double x : value) def += (def.empty() ? "" : ", ") + format_number(x);
    return docs("[" + def + "]", rule());
  };
  if (const Json* j = find(key, "array of numbers", unit, defaults, doc)) {
    if (!j->is_array()) fail(key, "must be an array of numbers, got " + json_type(*j));
    if (j->size() < min_size)
      fail(key, "needs " + rule() + " (got " + std::to_string(j->size()) + ")");
    std::vector<double> out;
    for (std::size_t i = 0; i < j->size(); ++i) out.push_back(list_entry(key, *j, i, range));
    value = out;
  }
  (*resolved_)[key] = value;
}

void JsonReader::parameter(const core::ParameterSpec& spec, core::Parameters& values,
                           const std::string& doc) {
  using Type = core::ParameterSpec::Type;
  const core::ParameterValue def =
      values.has(spec.key) ? values.values().at(spec.key) : spec.default_value;
  const char* key = spec.key.c_str();
  const Range range{spec.lo, spec.hi, spec.lo_open, spec.hi_open};
  if (spec.required && !ctx_.document && !values.has(spec.key) &&
      !(node_ && node_->contains(spec.key))) {
    const std::string& m = model_name_;
    const bool vowel = !m.empty() && std::string("aeiou").find(m[0]) != std::string::npos;
    fail("", std::string(vowel ? "an " : "a ") + m + " needs " + spec.key +
                 (spec.type == core::ParameterSpec::Type::number ? " " + range.describe() : ""));
  }
  switch (spec.type) {
    case Type::number: {
      double v = std::holds_alternative<long>(def) ? static_cast<double>(std::get<long>(def))
                                                   : std::get<double>(def);
      number(key, v, range, spec.unit.c_str(), doc.c_str());
      values.set(spec.key, v);
      break;
    }
    case Type::integer: {
      int v = static_cast<int>(std::get<long>(def));
      const auto bound = [](double x) {
        return static_cast<int>(std::clamp(x, -2147483647.0, 2147483647.0));
      };
      integer(key, v, bound(spec.lo), bound(spec.hi), doc.c_str());
      values.set(spec.key, v);
      break;
    }
    case Type::boolean: {
      bool v = std::get<bool>(def);
      boolean(key, v, doc.c_str());
      values.set(spec.key, v);
      break;
    }
    case Type::text: {
      std::string v = std::get<std::string>(def);
      text(key, v, doc.c_str());
      values.set(spec.key, v);
      break;
    }
    case Type::choice: {
      std::string v = std::get<std::string>(def);
      std::vector<Choice> choices;
      for (const auto& [name, meaning] : spec.choices) choices.push_back({name, meaning});
      choice(key, v, choices, doc.c_str());
      values.set(spec.key, v);
      break;
    }
    case Type::number_list: {
      std::vector<double> v = std::get<std::vector<double>>(def);
      number_list(key, v, spec.min_size, range, spec.unit.c_str(), doc.c_str());
      values.set(spec.key, v);
      break;
    }
  }
}

void JsonReader::model(const char* key, core::ModelChoice& choice_value,
                       const std::vector<ModelEntry>& entries, const char* doc) {
  choose(key, choice_value.name, entries, doc);
  const ModelEntry* chosen = nullptr;
  for (const auto& e : entries)
    if (e.name == choice_value.name) chosen = &e;
  if (!chosen) fail(key, "unknown value '" + choice_value.name + "'");  // a bad default
  core::Parameters read;
  model_name_ = chosen->name;
  const auto declared_by = [](const ModelEntry& e, const std::string& k) {
    for (const auto& s : *e.parameters)
      if (s.key == k) return true;
    return false;
  };
  // Document mode: each key once, with the names of every entry that declares it.
  const auto declared_by_names = [&](const std::string& k) {
    std::string names;
    for (const auto& e : entries)
      for (const auto& s : *e.parameters)
        if (s.key == k) names += (names.empty() ? "`" : ", `") + e.name + "`";
    return names;
  };
  for (const auto& s : *chosen->parameters) {
    if (choice_value.parameters.has(s.key))
      read.set(s.key, choice_value.parameters.values().at(s.key));
    parameter(s, read, ctx_.document ? declared_by_names(s.key) + ": " + s.doc : std::string());
  }
  choice_value.parameters = std::move(read);
  std::vector<std::string> seen;
  for (const auto& e : entries) {
    if (&e == chosen) continue;
    for (const auto& s : *e.parameters) {
      if (declared_by(*chosen, s.key)) continue;
      if (std::find(seen.begin(), seen.end(), s.key) != seen.end()) continue;
      seen.push_back(s.key);
      if (ctx_.document) {  // listed once, with every entry that declares it
        core::Parameters scratch;
        parameter(s, scratch, declared_by_names(s.key) + ": " + s.doc);
        continue;
      }
      known_.push_back(s.key);
      if (node_ && node_->contains(s.key))
        ctx_.warnings.push_back(path_of(s.key) + " belongs to " + path_of(key) + " \"" + e.name +
                                "\", not to the chosen \"" + choice_value.name +
                                "\": it has no effect");
    }
  }
}

JsonReader JsonReader::object(const char* key, const char* doc) {
  const Json* j = find(
      key, "object", "", [] { return docs("", ""); }, doc);
  if (j && !j->is_object()) fail(key, "must be an object, got " + json_type(*j));
  (*resolved_)[key] = Json::object();
  return JsonReader(ctx_, j, path_of(key), &(*resolved_)[key]);
}

bool JsonReader::has(const char* key) const {
  if (ctx_.document) return true;
  return node_ && node_->contains(key);
}

std::size_t JsonReader::array_size(const char* key) {
  if (ctx_.document || !node_) return ctx_.document ? 1 : 0;
  const auto it = node_->find(key);
  if (it == node_->end()) return 0;
  if (!it->is_array()) fail(key, "must be an array, got " + json_type(*it));
  return it->size();
}

JsonReader JsonReader::element(const char* key, std::size_t i, const char* doc) {
  if (i == 0) {
    known_.emplace_back(key);
    if (ctx_.document) ctx_.docs.push_back({path_of(key), "array of objects", "", "[]", "", doc});
    (*resolved_)[key] = Json::array();
  }
  Json& out = (*resolved_)[key];
  out.push_back(Json::object());
  if (ctx_.document) return JsonReader(ctx_, nullptr, path_of(key) + "/*", &out.back());
  const Json& e = node_->at(key)[i];
  const std::string p = path_of(key) + "/" + std::to_string(i);
  if (!e.is_object()) throw ConfigError(ctx_.file, p, "must be an object, got " + json_type(e));
  return JsonReader(ctx_, &e, p, &out.back());
}

void JsonReader::finish() {
  if (!node_) return;
  for (const auto& item : node_->items()) {
    if (std::find(known_.begin(), known_.end(), item.key()) != known_.end()) continue;
    fail(item.key(), unknown_key_rule(item.key(), known_));
  }
}

std::string unknown_key_rule(const std::string& key, const std::vector<std::string>& known) {
  const std::string near = closest_name(key, known);
  return "unknown key" +
         (near.empty() ? "; valid keys here: " + join(known) : "; did you mean '" + near + "'?");
}

Json parse_json_object(const std::string& text, const std::string& file, const std::string& what) {
  // Reject duplicate keys, which nlohmann-json would silently merge.
  std::vector<std::vector<std::string>> keys;
  std::string duplicate;
  auto cb = [&](int, Json::parse_event_t ev, Json& parsed) {
    if (ev == Json::parse_event_t::object_start) keys.emplace_back();
    if (ev == Json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
    if (ev == Json::parse_event_t::key && !keys.empty()) {
      const auto k = parsed.get<std::string>();
      if (std::find(keys.back().begin(), keys.back().end(), k) != keys.back().end() &&
          duplicate.empty())
        duplicate = k;
      keys.back().push_back(k);
    }
    return true;
  };
  Json root;
  try {
    root = Json::parse(text, cb);
  } catch (const Json::exception& e) {
    std::string msg = e.what();
    const auto cut = msg.find("] ");
    if (cut != std::string::npos) msg = msg.substr(cut + 2);
    throw ConfigError(file, "", "not valid JSON: " + msg);
  }
  if (!duplicate.empty())
    throw ConfigError(file, "", "key '" + duplicate + "' appears twice in one object");
  if (!root.is_object()) throw ConfigError(file, "", what + " must be a JSON object");
  return root;
}

}  // namespace dlm::io
