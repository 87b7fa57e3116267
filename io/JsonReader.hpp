#pragma once
/// \file JsonReader.hpp
/// Private to io/: a schema-driven walker over one JSON object. Each call names a key with its
/// type, unit, default (the current value of the bound variable), allowed range and meaning;
/// the same calls validate input, fill defaults into the resolved scene, and, in document mode,
/// produce the key reference. Nothing outside io/ includes this header (or nlohmann/json).

#include <array>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/Parameters.hpp"

namespace dlm::io {

using Json = nlohmann::ordered_json;

/// Parses `text` (the contents of `file`) as a JSON object. Throws ConfigError (exit 2) for
/// invalid JSON, a key that appears twice in one object (nlohmann-json would silently keep one
/// of the values) or a document that is not an object ("<what> must be a JSON object").
Json parse_json_object(const std::string& text, const std::string& file, const std::string& what);

/// Allowed interval of a number.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Range positive(double hi = 1e12) { return {0.0, hi, true, false}; }
  static Range non_negative(double hi = 1e12) { return {0.0, hi, false, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }
  static Range any(double bound = 1e12) { return {-bound, bound, false, false}; }
  bool contains(double x) const;
  std::string describe() const;  ///< e.g. "> 0 and <= 1e+06", "in [0, 1]"
};

/// One admissible value of a string key, with its one-line meaning.
struct Choice {
  std::string name;
  std::string description;
};

/// One line of the key reference.
struct KeyDoc {
  std::string path;  ///< e.g. /particles/list/*/radius
  std::string type;
  std::string unit;
  std::string default_value;
  std::string rule;
  std::string doc;
};

/// Shared state of one read.
struct ReadContext {
  std::string file;
  bool document = false;  ///< walk every key once with defaults and record KeyDoc
  std::vector<KeyDoc> docs;
  std::vector<std::string> warnings;  ///< advice found while reading (e.g. ignored keys)
};

/// What the reader needs of one registry entry (core/Registry.hpp): its name, meaning and the
/// declaration of its parameters.
struct ModelEntry {
  std::string name;
  std::string description;
  const std::vector<core::ParameterSpec>* parameters = nullptr;
};

/// The entries of a core::Registry, for JsonReader::model.
template <class Registry>
std::vector<ModelEntry> model_entries(const Registry& registry) {
  std::vector<ModelEntry> out;
  for (const auto& e : registry.entries()) out.push_back({e.name, e.description, &e.parameters});
  return out;
}
/// The names and meanings of a registry's entries, for JsonReader::choice.
template <class Registry>
std::vector<Choice> registry_choices(const Registry& registry) {
  std::vector<Choice> out;
  for (const auto& e : registry.entries()) out.push_back({e.name, e.description});
  return out;
}

/// Reads the keys of one JSON object `node` (null: absent, all defaults) at `path`, writing the
/// resolved values into `resolved` (an object). Call finish() after the last key: any key of the
/// input that no call named is rejected, with the closest valid name suggested.
class JsonReader {
 public:
  JsonReader(ReadContext& ctx, const Json* node, std::string path, Json* resolved);

  void number(const char* key, double& value, const Range& range, const char* unit,
              const char* doc);
  void integer(const char* key, int& value, int lo, int hi, const char* doc);
  void text(const char* key, std::string& value, const char* doc);
  void boolean(const char* key, bool& value, const char* doc);
  void choice(const char* key, std::string& value, const std::vector<Choice>& choices,
              const char* doc);
  void choice_list(const char* key, std::vector<std::string>& value,
                   const std::vector<Choice>& choices, const char* doc);
  void vec2(const char* key, std::array<double, 2>& value, const Range& range, const char* unit,
            const char* doc);
  /// An array of at least `min_size` numbers, each in `range`.
  void number_list(const char* key, std::vector<double>& value, std::size_t min_size,
                   const Range& range, const char* unit, const char* doc);

  /// A model chosen by name at `key` among `entries`, and the parameters its entry declares,
  /// read from this same object with their types, units, defaults and ranges (choice.parameters
  /// gets every declared key; values already in it act as defaults). A key that only another
  /// entry declares is accepted with a warning (it has no effect). Document mode lists the keys
  /// of every entry, each meaning prefixed with its entry's name.
  void model(const char* key, core::ModelChoice& choice, const std::vector<ModelEntry>& entries,
             const char* doc);
  /// One declared parameter: read into `values` (default: its value there, else the spec's).
  /// `doc` is its meaning in the key reference (document mode only).
  void parameter(const core::ParameterSpec& spec, core::Parameters& values, const std::string& doc);

  /// A nested object; an absent one reads as {} (all defaults).
  JsonReader object(const char* key, const char* doc);
  /// True if the input has `key` (document mode: always true, so optional sections are listed).
  bool has(const char* key) const;
  /// Length of the array at `key` (0 if absent), checking that it is an array.
  std::size_t array_size(const char* key);
  /// Reader for element i of the array at `key`; document mode: a template element `*`.
  JsonReader element(const char* key, std::size_t i, const char* doc);

  void finish();
  [[noreturn]] void fail(const std::string& key, const std::string& rule) const;
  std::string path_of(const std::string& key) const;
  const std::string& path() const { return path_; }
  ReadContext& context() { return ctx_; }

 private:
  /// choice() among any named list (Choice, ModelEntry): no copy of the names per call.
  template <class Named>
  void choose(const char* key, std::string& value, const std::vector<Named>& choices,
              const char* doc);
  /// Entry i of the array `array` at `key`: a number in `range`, else fail() at key/i.
  double list_entry(const char* key, const Json& array, std::size_t i, const Range& range) const;
  /// The node of `key` (nullptr if absent), now a known key. Document mode records its KeyDoc,
  /// its default and rule from `default_and_rule()` (a pair of strings), called only then: a
  /// read builds no documentation (a body file reads each of its rows through these calls).
  template <class DefaultAndRule>
  const Json* find(const char* key, const char* type, const char* unit,
                   DefaultAndRule&& default_and_rule, const char* doc);

  ReadContext& ctx_;
  const Json* node_;
  std::string path_;
  Json* resolved_;
  std::vector<std::string> known_;
  std::string model_name_;  ///< the model whose parameters are being read (messages)
};

/// Shortest round-trip decimal form of a double ("0.1", "1e-05").
std::string format_number(double x);
/// The name in `candidates` closest to `word` by edit distance, or "" if none is close.
std::string closest_name(const std::string& word, const std::vector<std::string>& candidates);
/// The rule broken by a key that no reader call names (JsonReader::finish; a body file's
/// column): "unknown key; did you mean '<closest>'?", else the list of the valid keys.
std::string unknown_key_rule(const std::string& key, const std::vector<std::string>& known);

}  // namespace dlm::io
