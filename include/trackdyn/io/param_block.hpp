#pragma once
// schema::ParamBlock for any schema'd struct T: lets a registry hold parameter structs of different
// types behind one handle while every archive (YAML, validation, --set, docs, JSON) still walks T's
// own visit(). The YAML and JSON members are defined in param_block_impl.hpp, which only the .cpp files
// that make blocks include (so yaml-cpp and nlohmann stay out of this header).
#include <memory>

#include "trackdyn/core/error.hpp"
#include "trackdyn/core/schema.hpp"

namespace trackdyn::io {

template <class T>
class Block final : public schema::ParamBlock {
 public:
  T value{};
  Block() = default;
  explicit Block(T v) : value(std::move(v)) {}
  std::unique_ptr<schema::ParamBlock> clone() const override { return std::make_unique<Block>(value); }
  void accept(schema::Validator& a) override { value.visit(a); }
  void accept(schema::Setter& a) override { value.visit(a); }
  void accept(schema::Describer& a) override { value.visit(a); }
  void accept(YamlReader& a) override;
  void accept(JsonWriter& a) override;
  void accept(schema::KeyWriter& a) override { value.visit(a); }
  void accept(schema::RequirementChecker& a) override { value.visit(a); }
  void check() const override {
    if constexpr (schema::HasCheck<T>) value.check(schema::Context({}));
  }
};

// The T inside a block made by make_block<T>() (ConfigError on a type mismatch: API misuse).
template <class T>
const T& block_value(const schema::ParamBlock& b) {
  const auto* p = dynamic_cast<const Block<T>*>(&b);
  if (!p) throw ConfigError({}, "params", "parameter block of another type");
  return p->value;
}

}  // namespace trackdyn::io
