#include "core/io/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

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
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail("expected a finite number");
  return v;
}

double JsonField::positive() const {
  const double v = number();
  if (!(v > 0.0)) fail("must be > 0, got " + value_->dump());
  return v;
}

int JsonField::integer() const {
  if (!value_->is_number_integer()) fail("expected an integer, got " + typeName() + " " + value_->dump());
  const auto v = value_->get<long long>();
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) fail("integer out of range");
  return static_cast<int>(v);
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

std::string JsonField::typeName() const { return value_->type_name(); }

nlohmann::json readJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  try {
    return nlohmann::json::parse(buffer.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, "byte " + std::to_string(e.byte), std::string("malformed JSON: ") + e.what());
  }
}

}  // namespace gmaponet::core::io
