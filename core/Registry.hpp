#pragma once
/// \file Registry.hpp
/// The one registry of swappable models (DESIGN.md section 1; STYLE.md points 3 and 16).
///
/// A Registry<Interface, Info, Args...> lists entries. Each entry holds its name (the scene's
/// string), a one-line description, the declaration of its own parameters (Parameters.hpp), a
/// factory `make(parameters, args...)`, and an `Info` of capability answers other modules need
/// without building the model (e.g. the fields a rheology stores). Adding a model is one new
/// file that defines its entry plus one line in the family's registry list. An unknown name
/// is an error that lists the valid ones.

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/Parameters.hpp"

namespace dlm::core {

/// No capability answers.
struct NoInfo {};

template <class Interface, class Info = NoInfo, class... Args>
class Registry {
 public:
  struct Entry {
    std::string name;
    std::string description;
    std::vector<ParameterSpec> parameters;
    std::function<std::unique_ptr<Interface>(const Parameters&, Args...)> make;
    Info info{};
  };

  /// `what`: the family in messages ("collision model"); `key`: the scene key ("collision.model").
  Registry(std::string what, std::string key, std::vector<Entry> entries)
      : what_(std::move(what)), key_(std::move(key)), entries_(std::move(entries)) {
    for (std::size_t i = 0; i < entries_.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (entries_[i].name == entries_[j].name)
          throw std::logic_error(what_ + " registry: '" + entries_[i].name + "' twice");
  }

  const std::vector<Entry>& entries() const { return entries_; }
  const std::string& what() const { return what_; }
  const std::string& key() const { return key_; }
  const Entry* find(const std::string& name) const {
    for (const auto& e : entries_)
      if (e.name == name) return &e;
    return nullptr;
  }
  /// The entry `name`; throws std::invalid_argument "<key> = "x" is unknown; valid <what>s:
  /// "a", "b"" otherwise.
  const Entry& at(const std::string& name) const {
    if (const Entry* e = find(name)) return *e;
    throw std::invalid_argument(key_ + " = \"" + name + "\" is unknown; valid " + what_ +
                                "s: " + names());
  }
  /// The valid names, quoted and comma-separated.
  std::string names() const {
    std::string out;
    for (const auto& e : entries_) out += (out.empty() ? "\"" : ", \"") + e.name + "\"";
    return out;
  }
  /// Builds `name` from `given` (missing keys take their declared defaults). Keys that only
  /// other entries declare are ignored (as the scene reader does, with a warning there). Throws
  /// std::invalid_argument for an unknown name, a key no entry declares, or a given value that
  /// breaks its declaration.
  std::unique_ptr<Interface> make(const std::string& name, const Parameters& given,
                                  Args... args) const {
    const Entry& e = at(name);
    validate(e.parameters, declared_here(e, given), key_prefix());
    return e.make(Parameters::with_defaults(e.parameters, given), std::forward<Args>(args)...);
  }
  std::unique_ptr<Interface> make(const ModelChoice& choice, Args... args) const {
    return make(choice.name, choice.parameters, std::forward<Args>(args)...);
  }

 private:
  /// The values of `given` that `e` declares; throws for a key that no entry declares.
  Parameters declared_here(const Entry& e, const Parameters& given) const {
    Parameters out;
    for (const auto& [k, v] : given.values()) {
      const auto declares = [&](const Entry& x) {
        for (const auto& s : x.parameters)
          if (s.key == k) return true;
        return false;
      };
      bool anywhere = false;
      for (const auto& x : entries_) anywhere = anywhere || declares(x);
      if (!anywhere)
        throw std::invalid_argument(key_prefix() + k + " is not a parameter of any " + what_);
      if (declares(e)) out.set(k, v);
    }
    return out;
  }
  /// "particles.collision." for the key "particles.collision.model": where the values live.
  std::string key_prefix() const {
    const auto dot = key_.rfind('.');
    return dot == std::string::npos ? std::string() : key_.substr(0, dot + 1);
  }
  std::string what_;
  std::string key_;
  std::vector<Entry> entries_;
};

}  // namespace dlm::core
