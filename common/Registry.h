// One table of named components of one kind (termination policies, planners, samplers,
// connection strategies): the single place a component is registered, from which listings,
// parameter ranges, tests, benchmarks and the documentation tables are derived
// (docs/EXTENDING.md).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "common/Error.h"
#include "common/Text.h"

namespace btit {

/// An ordered table of entries, each with a unique `std::string name` member. The built-in
/// entries come first, in the order given; add() appends one (a program that extends btit
/// calls it before it builds any planner; the table is not synchronised for threads).
template <typename Entry>
class Registry {
 public:
  /// kind names an entry in messages ("termination policy"); field is the option or field a
  /// user sets the name through ("termination", "--planner").
  Registry(std::string kind, std::string field, std::vector<Entry> builtIn)
      : kind_(std::move(kind)), field_(std::move(field)) {
    for (Entry& entry : builtIn) add(std::move(entry));
  }

  /// Every entry, in listing order.
  const std::vector<Entry>& entries() const { return entries_; }

  /// The names of the entries, in listing order.
  std::vector<std::string> names() const {
    std::vector<std::string> list;
    list.reserve(entries_.size());
    for (const Entry& entry : entries_) list.push_back(entry.name);
    return list;
  }

  /// The entry called name, or nullptr.
  const Entry* lookup(const std::string& name) const {
    for (const Entry& entry : entries_) {
      if (entry.name == name) return &entry;
    }
    return nullptr;
  }

  /// The entry called name; an InputError naming the field, the value and the known names
  /// otherwise.
  const Entry& find(const std::string& name) const {
    if (const Entry* entry = lookup(name)) return *entry;
    throw InputError(describeInput(
        field_, "", "unknown " + kind_ + " '" + name + "' (known: " + joined(names()) + ")"));
  }

  /// Whether entry could be added: an InputError when its name is empty, contains a comma or
  /// a space (names are listed comma-separated in parameter ranges) or is taken.
  void checkName(const Entry& entry) const {
    if (entry.name.empty() || entry.name.find_first_of(", \t\n") != std::string::npos) {
      throw InputError(describeInput(
          field_, "",
          "cannot register " + kind_ + " '" + entry.name + "': a name is one word without commas"));
    }
    if (lookup(entry.name) != nullptr) {
      throw InputError(describeInput(
          field_, "", "cannot register " + kind_ + " '" + entry.name + "': the name is taken"));
    }
  }

  /// Appends entry after checkName.
  void add(Entry entry) {
    checkName(entry);
    entries_.push_back(std::move(entry));
  }

 private:
  std::string kind_;
  std::string field_;
  std::vector<Entry> entries_;
};

}  // namespace btit
