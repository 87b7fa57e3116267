#pragma once
/// \file Parameters.hpp
/// JSON-free declarations of a model's own parameters and the values a scene gives them.
///
/// A model (collision law, integrator, rheology, solver, body shape) declares each parameter
/// once, beside its code: key, type, unit, default, allowed range and meaning (ParameterSpec).
/// The scene reader (io/) walks these declarations to validate the input, to fill defaults
/// into the resolved scene and to generate docs/config.md; the model reads the values back from
/// a Parameters bag. Nothing here knows JSON.

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace dlm::core {

/// A parameter value: number, integer, boolean, text (or a choice's name) or a list of numbers.
using ParameterValue = std::variant<double, long, bool, std::string, std::vector<double>>;

/// One declared parameter.
struct ParameterSpec {
  enum class Type { number, integer, boolean, text, choice, number_list };
  std::string key;
  Type type = Type::number;
  std::string unit;  ///< CGS unit ("cm", "g/(cm s)"; "" dimensionless)
  ParameterValue default_value = 0.0;
  /// number, integer and each list entry: the allowed interval.
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  std::size_t min_size = 0;  ///< number_list: fewest entries
  /// choice: the admissible names with one-line meanings.
  std::vector<std::pair<std::string, std::string>> choices;
  std::string doc;  ///< meaning, one sentence
  /// True: a scene must give it (a body's size); default_value is then only a placeholder.
  bool required = false;

  /// True if `x` lies in [lo, hi] with the open ends excluded.
  bool in_range(double x) const {
    return std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  /// The interval in words, e.g. "> 0 and <= 1".
  std::string range_text() const {
    const auto num = [](double v) {
      std::string t = std::to_string(v);
      t.erase(t.find_last_not_of('0') + 1);
      if (!t.empty() && t.back() == '.') t.pop_back();
      return t;
    };
    std::string s;
    if (std::isfinite(lo)) s += std::string(lo_open ? "> " : ">= ") + num(lo);
    if (std::isfinite(hi))
      s += (s.empty() ? "" : " and ") + std::string(hi_open ? "< " : "<= ") + num(hi);
    return s.empty() ? "finite" : s;
  }
};

/// Declaration helpers (the spec list of a model reads like its documentation).
inline ParameterSpec number(std::string key, double def, double lo, double hi, std::string unit,
                            std::string doc, bool lo_open = false, bool hi_open = false) {
  ParameterSpec s;
  s.key = std::move(key);
  s.type = ParameterSpec::Type::number;
  s.default_value = def;
  s.lo = lo;
  s.hi = hi;
  s.lo_open = lo_open;
  s.hi_open = hi_open;
  s.unit = std::move(unit);
  s.doc = std::move(doc);
  return s;
}
/// A number > lo (open lower end).
inline ParameterSpec positive(std::string key, double def, double hi, std::string unit,
                              std::string doc) {
  return number(std::move(key), def, 0.0, hi, std::move(unit), std::move(doc), true, false);
}
inline ParameterSpec integer(std::string key, long def, long lo, long hi, std::string doc) {
  ParameterSpec s;
  s.key = std::move(key);
  s.type = ParameterSpec::Type::integer;
  s.default_value = def;
  s.lo = static_cast<double>(lo);
  s.hi = static_cast<double>(hi);
  s.doc = std::move(doc);
  return s;
}
inline ParameterSpec boolean(std::string key, bool def, std::string doc) {
  ParameterSpec s;
  s.key = std::move(key);
  s.type = ParameterSpec::Type::boolean;
  s.default_value = def;
  s.doc = std::move(doc);
  return s;
}
inline ParameterSpec choice(std::string key, std::string def,
                            std::vector<std::pair<std::string, std::string>> choices,
                            std::string doc) {
  ParameterSpec s;
  s.key = std::move(key);
  s.type = ParameterSpec::Type::choice;
  s.default_value = std::move(def);
  s.choices = std::move(choices);
  s.doc = std::move(doc);
  return s;
}
/// `spec` marked as one a scene must give.
inline ParameterSpec required(ParameterSpec spec) {
  spec.required = true;
  return spec;
}
/// A list of at least `min_size` numbers, each in [lo, hi].
inline ParameterSpec number_list(std::string key, std::size_t min_size, double lo, double hi,
                                 std::string unit, std::string doc) {
  ParameterSpec s = number(std::move(key), 0.0, lo, hi, std::move(unit), std::move(doc));
  s.type = ParameterSpec::Type::number_list;
  s.default_value = std::vector<double>{};
  s.min_size = min_size;
  return s;
}

/// The values of one model's parameters, by key. A model reads them with the typed getters,
/// which throw std::invalid_argument naming the key if it is missing or of another type (a
/// programming error: the reader fills every declared key, with its default if absent).
class Parameters {
 public:
  Parameters() = default;

  /// Sets (or replaces) a value. An int is stored as long, a C string as std::string.
  template <class T>
  Parameters& set(const std::string& key, T&& value) {
    using V = std::decay_t<T>;
    if constexpr (std::is_same_v<V, int>)
      values_[key] = static_cast<long>(value);
    else if constexpr (std::is_same_v<V, const char*> || std::is_same_v<V, char*>)
      values_[key] = std::string(value);
    else
      values_[key] = ParameterValue(std::forward<T>(value));
    return *this;
  }
  bool has(const std::string& key) const { return values_.count(key) != 0; }

  double number(const std::string& key) const {
    const auto& v = at(key);
    if (const auto* d = std::get_if<double>(&v)) return *d;
    if (const auto* i = std::get_if<long>(&v)) return static_cast<double>(*i);
    throw std::invalid_argument("parameter '" + key + "' is not a number");
  }
  long integer(const std::string& key) const { return get<long>(key, "an integer"); }
  bool boolean(const std::string& key) const { return get<bool>(key, "a boolean"); }
  const std::string& text(const std::string& key) const { return get<std::string>(key, "a text"); }
  const std::vector<double>& list(const std::string& key) const {
    return get<std::vector<double>>(key, "a list of numbers");
  }
  const std::map<std::string, ParameterValue>& values() const { return values_; }

  /// The declared defaults of `specs`, overridden by the values of `given` that are declared.
  static Parameters with_defaults(const std::vector<ParameterSpec>& specs,
                                  const Parameters& given = {}) {
    Parameters p;
    for (const auto& s : specs) p.set(s.key, given.has(s.key) ? given.at(s.key) : s.default_value);
    return p;
  }

  bool operator==(const Parameters& other) const { return values_ == other.values_; }

 private:
  const ParameterValue& at(const std::string& key) const {
    const auto it = values_.find(key);
    if (it == values_.end()) throw std::invalid_argument("parameter '" + key + "' is not set");
    return it->second;
  }
  template <class T>
  const T& get(const std::string& key, const char* what) const {
    const auto* v = std::get_if<T>(&at(key));
    if (!v) throw std::invalid_argument("parameter '" + key + "' is not " + what);
    return *v;
  }

  std::map<std::string, ParameterValue> values_;
};

/// Checks `given` against `specs`: every key declared, of the declared type (an integer is a
/// valid number), numbers within range, a choice among its names, a list long enough with each
/// entry in range. Throws std::invalid_argument "<prefix><key> ..." naming the rule broken.
inline void validate(const std::vector<ParameterSpec>& specs, const Parameters& given,
                     const std::string& prefix) {
  using Type = ParameterSpec::Type;
  for (const auto& [key, value] : given.values()) {
    const ParameterSpec* spec = nullptr;
    for (const auto& s : specs)
      if (s.key == key) spec = &s;
    const std::string name = prefix + key;
    if (!spec) throw std::invalid_argument(name + " is not a parameter of this model");
    auto bad = [&](const std::string& rule) { throw std::invalid_argument(name + " " + rule); };
    switch (spec->type) {
      case Type::number:
      case Type::integer: {
        const bool integral = std::holds_alternative<long>(value);
        if (!integral && (spec->type == Type::integer || !std::holds_alternative<double>(value)))
          bad(spec->type == Type::integer ? "must be an integer" : "must be a number");
        const double x =
            integral ? static_cast<double>(std::get<long>(value)) : std::get<double>(value);
        if (!spec->in_range(x)) bad("= " + std::to_string(x) + " must be " + spec->range_text());
        break;
      }
      case Type::boolean:
        if (!std::holds_alternative<bool>(value)) bad("must be true or false");
        break;
      case Type::text:
        if (!std::holds_alternative<std::string>(value)) bad("must be a text");
        break;
      case Type::choice: {
        const auto* t = std::get_if<std::string>(&value);
        bool ok = false;
        for (const auto& c : spec->choices) ok = ok || (t && c.first == *t);
        if (!ok) bad("is not one of its choices");
        break;
      }
      case Type::number_list: {
        const auto* v = std::get_if<std::vector<double>>(&value);
        if (!v) bad("must be a list of numbers");
        if (v->size() < spec->min_size)
          bad("needs at least " + std::to_string(spec->min_size) + " numbers");
        for (double x : *v)
          if (!spec->in_range(x))
            bad("has an entry " + std::to_string(x) + "; each must be " + spec->range_text());
        break;
      }
    }
  }
}

/// A model chosen by name with its parameter values (e.g. a scene's `particles.collision`).
struct ModelChoice {
  std::string name;
  Parameters parameters;
};

}  // namespace dlm::core
