#include "core/io/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/io/input_file.hpp"
#include "core/resource_limits.hpp"

namespace gmaponet::core::io {

JsonField JsonField::at(const std::string& key) const {
  const std::string sub = path_.empty() ? key : path_ + "." + key;
  if (!value_->is_object()) fail("expected an object, got " + typeName());
  const auto it = value_->find(key);
  if (it == value_->end()) throw InputError(source_, sub, "missing field");
  return JsonField(*it, source_, sub);
}

JsonField JsonField::at(std::size_t i) const {
  if (!value_->is_array()) fail("expected an array, got " + typeName());
  const std::string sub = path_ + "[" + std::to_string(i) + "]";
  if (i >= value_->size()) throw InputError(source_, sub, "missing element");
  return JsonField((*value_)[i], source_, sub);
}

std::size_t JsonField::size() const {
  if (!value_->is_array()) fail("expected an array, got " + typeName());
  return value_->size();
}

double JsonField::number() const {
  if (!value_->is_number()) fail("expected a number, got " + typeName());
  // Integers beyond 2^53 lose precision as doubles but stay finite; they are judged by the field.
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail("expected a finite number");
  return v;
}

double JsonField::positive() const {
  const double v = number();
  if (!(v > 0.0)) fail("must be > 0, got " + excerpt(value_->dump()));
  return v;
}

int JsonField::integer() const {
  if (!value_->is_number_integer()) fail("expected an integer, got " + typeName() + " " + excerpt(value_->dump()));
  // Unsigned values above INT64_MAX would wrap if read as signed.
  if (value_->is_number_unsigned() &&
      value_->get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
    fail("integer out of range, got " + excerpt(value_->dump()));
  }
  const auto v = value_->get<std::int64_t>();
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    fail("integer out of range, got " + excerpt(value_->dump()));
  }
  return static_cast<int>(v);
}

double JsonField::numberIn(double lo, double hi) const {
  const double v = number();
  if (v < lo || v > hi)
    fail("must lie in [" + excerpt(nlohmann::json(lo).dump()) + ", " + excerpt(nlohmann::json(hi).dump()) + "], got " +
         excerpt(value_->dump()));
  return v;
}

bool JsonField::boolean() const {
  if (!value_->is_boolean()) fail("expected true or false, got " + typeName());
  return value_->get<bool>();
}

std::string JsonField::string() const {
  if (!value_->is_string()) fail("expected a string, got " + typeName());
  return value_->get<std::string>();
}

std::vector<double> JsonField::numbers() const {
  std::vector<double> out;
  for (std::size_t i = 0; i < size(); ++i) out.push_back(at(i).number());
  return out;
}

std::vector<int> JsonField::integers() const {
  std::vector<int> out;
  for (std::size_t i = 0; i < size(); ++i) out.push_back(at(i).integer());
  return out;
}

void JsonField::allowOnly(const std::vector<std::string>& allowed) const {
  if (!value_->is_object()) fail("expected an object, got " + typeName());
  for (const auto& [key, value] : value_->items()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      throw InputError(source_, path_.empty() ? key : path_ + "." + key, "unknown field");
    }
  }
}

std::string JsonField::typeName() const {
  return value_->type_name();
}

namespace {

// Thrown from the parser callback to stop at the first value nested too deep.
struct TooDeep {
  std::size_t depth;
};

}  // namespace

nlohmann::json parseJson(const std::string& text, const std::string& source) {
  using nlohmann::json;
  // The callback sees every value start; refusing deep ones bounds the parser's and the destructor's
  // work (a document of a million '[' would otherwise be built, then torn down recursively).
  const json::parser_callback_t limit_depth = [](int depth, json::parse_event_t event, json&) {
    if ((event == json::parse_event_t::object_start || event == json::parse_event_t::array_start) &&
        depth >= kMaxJsonDepth) {
      throw TooDeep{static_cast<std::size_t>(depth)};
    }
    return true;
  };
  try {
    return json::parse(text, limit_depth);
  } catch (const TooDeep&) {
    throw InputError(source, "", "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  } catch (const json::parse_error& e) {
    throw InputError(source, "byte " + std::to_string(e.byte), std::string("malformed JSON: ") + e.what());
  } catch (const json::out_of_range& e) {
    // A number too large for a double ("1e999").
    throw InputError(source, "", std::string("number out of range: ") + e.what());
  } catch (const json::exception& e) {
    throw InputError(source, "", std::string("malformed JSON: ") + e.what());
  }
}

nlohmann::json readJsonFile(const std::string& path) {
  return parseJson(readInputFile(path, kJsonBytesPerTextByte), path);
}

}  // namespace gmaponet::core::io
