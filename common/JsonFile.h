// Reading JSON input (problem, world, experiment descriptor, results files) so that every way it
// can be bad is an InputError naming the file: missing, not a regular file, unreadable, larger
// than btit reads, malformed, a number beyond the range of a double, nested too deeply, or an
// object with a key written twice (JSON leaves duplicates undefined; nlohmann keeps the last,
// which would silently drop the first). The parse is linear in the text.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/Error.h"
#include "common/Files.h"

namespace btit {

/// A JSON value as an error message shows it: its text, cut to limit characters (a wrong-length
/// array in a large file would otherwise make a message of megabytes).
inline std::string shown(const nlohmann::json& value, std::size_t limit = 80) {
  // Invalid UTF-8 (bytes a program wrote) is shown replaced, not thrown about.
  std::string text = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (text.size() <= limit) {
    return text;
  }
  text.resize(limit - 3);
  text += "...";
  return text;
}

/// Deepest nesting accepted in an input file. btit's formats nest a few levels; a bound keeps
/// a hostile file from exhausting the stack where a value is printed (nlohmann's dump()
/// recurses).
inline constexpr int kMaxJsonDepth = 64;

namespace detail {

/// nlohmann's SAX events built into a document, as its own DOM parser does (linear: its
/// callback parser, the other way to bound the depth, rescans an array at the end of each of
/// its objects, quadratic in a list of obstacles), with the depth bounded and duplicate keys
/// refused. Errors name the field path ("obstacles[2].size").
class StrictDomBuilder {
 public:
  using json = nlohmann::json;

  StrictDomBuilder(json& root, const std::string& source, const std::string& malformed)
      : root_(root), source_(source), malformed_(malformed) {}

  bool null() { return add(nullptr); }
  bool boolean(bool value) { return add(value); }
  bool number_integer(json::number_integer_t value) { return add(value); }
  bool number_unsigned(json::number_unsigned_t value) { return add(value); }
  bool number_float(json::number_float_t value, const json::string_t&) { return add(value); }
  bool string(json::string_t& value) { return add(std::move(value)); }
  bool binary(json::binary_t& value) { return add(json::binary(std::move(value))); }

  bool start_object(std::size_t) { return open(json::value_t::object); }
  bool start_array(std::size_t) { return open(json::value_t::array); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(json::string_t& key) {
    auto& object = stack_.back()->get_ref<json::object_t&>();
    keys_.back() = key;
    const auto [where, inserted] = object.emplace(key, nullptr);
    if (!inserted) {
      fail(fieldPath(), "duplicate key \"" + key + "\" (each key may appear once in an object)");
    }
    element_ = &where->second;
    return true;
  }

  template <class Exception>
  bool parse_error(std::size_t, const std::string&, const Exception& error) {
    // nlohmann's text gives line, column and the offending token (or the number that
    // overflows); its "[json.exception.parse_error.101] " prefix says nothing to a user.
    std::string what = error.what();
    if (const auto prefixEnd = what.find("] "); prefixEnd != std::string::npos) {
      what = what.substr(prefixEnd + 2);
    }
    fail("", what);
  }

 private:
  template <class Value>
  bool add(Value&& value) {
    place(json(std::forward<Value>(value)));
    return true;
  }

  json* place(json&& value) {
    if (stack_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    json& parent = *stack_.back();
    if (parent.is_array()) {
      auto& array = parent.get_ref<json::array_t&>();
      array.push_back(std::move(value));
      return &array.back();
    }
    *element_ = std::move(value);
    return element_;
  }

  bool open(json::value_t type) {
    if (stack_.size() >= static_cast<std::size_t>(kMaxJsonDepth)) {
      fail("", "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    }
    stack_.push_back(place(json(type)));
    keys_.emplace_back();
    return true;
  }

  bool close() {
    stack_.pop_back();
    keys_.pop_back();
    return true;
  }

  // "a.b[3].c": the key or index of each open container down to the current key.
  std::string fieldPath() const {
    std::string path;
    for (std::size_t level = 0; level < stack_.size(); ++level) {
      if (stack_[level]->is_array()) {
        path += "[" + std::to_string(stack_[level]->size() - 1) + "]";
      } else {
        path += (path.empty() ? "" : ".") + keys_[level];
      }
    }
    return path;
  }

  [[noreturn]] void fail(const std::string& field, const std::string& complaint) const {
    throw InputError(describeInput(source_, field, malformed_ + ": " + complaint));
  }

  json& root_;
  const std::string& source_;
  const std::string& malformed_;
  std::vector<json*> stack_;
  std::vector<std::string> keys_;
  json* element_ = nullptr;
};

}  // namespace detail

/// Parses text as strict JSON: at most kMaxJsonDepth levels, no key twice in an object.
/// Throws InputError "SOURCE[: FIELD]: MALFORMED: what is wrong".
inline nlohmann::json parseJsonText(const std::string& text, const std::string& source,
                                    const std::string& malformed = "malformed JSON") {
  nlohmann::json root;
  detail::StrictDomBuilder builder(root, source, malformed);
  nlohmann::json::sax_parse(text, &builder);
  return root;
}

/// Parses the JSON file at path, a regular file (common/Files.h). cannotOpen is the complaint
/// for a file that cannot be read ("cannot open file"), malformed the prefix of every other
/// complaint ("invalid JSON"); both follow "PATH: ". Throws InputError, never another
/// exception, for bad content.
inline nlohmann::json readJsonFile(const std::string& path, const std::string& cannotOpen,
                                   const std::string& malformed) {
  return parseJsonText(readRegularFile(path, cannotOpen), path, malformed);
}

/// Refuses (InputError naming source and field.key) a key of object that allowed does not
/// list: a typo must not silently fall back to a default. allowed is any range of strings.
template <class Keys>
void rejectUnknownKeys(const nlohmann::json& object, const Keys& allowed, const std::string& source,
                       const std::string& field, const std::string& complaint = "unknown key") {
  for (const auto& item : object.items()) {
    bool known = false;
    std::string list;
    for (const auto& name : allowed) {
      known = known || item.key() == name;
      list += (list.empty() ? "" : ", ") + std::string(name);
    }
    if (!known) {
      throw InputError(describeInput(source, field.empty() ? item.key() : field + "." + item.key(),
                                     complaint + " (allowed: " + list + ")"));
    }
  }
}

}  // namespace btit
